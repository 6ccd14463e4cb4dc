#pragma once
// Procedural, tileable material maps, generated deterministically from a seed.
//
// Normal maps are tangent-space unit vectors stored as 3-channel images "X","Y","Z" in the
// OpenGL convention: +X along +u (image right), +Y along +v (image *up*), +Z out of the surface.
#include <cstdint>

#include <inkmat/core/image.h>

namespace inkmat {

/// Tileable fractal value noise in [0,1]: `octaves` octaves starting at `base_frequency`
/// cells across the image, each octave twice the frequency and `gain` times the amplitude.
Image fbm_noise(int size, int base_frequency, int octaves, double gain, std::uint64_t seed);

/// Tileable "bumps": `count` smooth round domes of radius `radius_px` at random places, heights in [0,1].
Image dome_bumps(int size, int count, double radius_px, std::uint64_t seed);

/// Tileable anisotropic "grain" (wood grain, bark): about `ridges` long, wavy ridges across the
/// map, running along `angle_deg` (degrees counter-clockwise from image right, image up = 90:
/// the orientation convention of abstraction/texture.h; angles 180 apart give the same map).
/// Heights in [0, 1], deterministic per seed.
///
/// h = ridge profile of the phase k.p + warp(p): k is the integer wave vector (cycles across
/// the map in x and y up, so the map tiles) whose direction is nearest to angle_deg + 90
/// among those of length within 10% of `ridges`: the ridges run within about 1 degree of the
/// request for ridges >= 20. The warp is tileable fbm noise (`octaves` octaves on lattices of
/// 2 and 3 cells) that moves the ridges sideways by `waviness` * size / 24 pixels RMS (that
/// is `waviness` ridge spacings at 24 ridges; the bends' angles do not depend on `ridges`).
/// Along the ridges their crests vary from round to narrow and, in bands that follow them,
/// their height from 0.55 to 1; fine grain lines run between them, plus a little speckle.
Image grain_height(int size, int ridges, double angle_deg, double waviness, int octaves, std::uint64_t seed);

/// Tileable plain-weave cloth (woven fabric, burlap): `threads` warp threads (running along v,
/// image up) and as many weft threads (along u) per map, passing alternately over and under
/// each other; `threads` is rounded up to an even number (a plain weave repeats every two
/// threads), so the map tiles exactly. Each thread is a rounded ridge filling 1 - `gap` of its
/// pitch (gap in [0, 0.9]) that rises over the threads it crosses and dips under the next.
/// `irregularity` (0..1) jitters each thread's position (up to 0.12 pitch at 1) and thickness
/// (+-30% at 1, varying slowly along the thread), all from the seed; `fuzz` (0..1) adds fine
/// fbm fibre detail of that relative height. Heights in [0, 1], deterministic per seed.
Image weave_height(int size, int threads, double gap, double irregularity, double fuzz, std::uint64_t seed);

/// Tileable brushed metal: `density` fine straight scratches per map, all along `angle_deg`
/// (degrees counter-clockwise from image right, image up = 90; taken modulo 180), each 0.3 to
/// 1 map size long, of random depth (0.3..1) and width (Gaussian groove, sigma 0.45..1 px),
/// tapering at both ends, wrapped around the map's edges; plus very weak fbm. The scratches are
/// the low parts. Heights in [0, 1], deterministic per seed.
Image scratches_height(int size, int density, double angle_deg, std::uint64_t seed);

/// Tangent-space normals of a height field h (in pixels of height per pixel of distance, scaled
/// by `amplitude`), central differences with wrap-around: n = normalize(-dh/dx, -dh/dy_up, 1).
Image normals_from_height(const Image& height, double amplitude);

/// The flat normal map (0,0,1) of the given size.
Image flat_normals(int width, int height);

}  // namespace inkmat

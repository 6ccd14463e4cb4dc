#pragma once
// The warp of paper §5.2: texture marks laid flat over the image are bent by the object's shape,
// each point moved by alpha * w(nx, ny), where
//   alpha = omega_warp (|nz| (1 - |nz|))^2      and      w = (nx, ny) / |(nx, ny)|,
// so points do not move where the surface faces the viewer (|nz| = 1) nor on the silhouette
// (|nz| = 0), and move most in between (|nz| = 1/2, alpha = omega_warp / 16).
//
//   input:  a point in pixels of the view, the view's camera-space normals (x right, y up,
//           z towards the camera) and mask, omega_warp in pixels
//   output: the warped point (pixels, y down: the normal's y is flipped at this boundary)
#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

double warp_alpha(double nz, double omega_warp_px);

/// The point moved by alpha w; unchanged off the object (mask 0 or outside the image).
Vec2 warp_point(const Vec2& p, const Image& normals, const Image& mask, double omega_warp_px);

}  // namespace inkmat

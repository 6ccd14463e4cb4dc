#pragma once
// Environment maps: radiance arriving from every direction, from a lat-long or an angular
// (light-probe) image, or built in (procedural sky and sun; a photographer's studio).
//
// Lat-long convention (OpenEXR's, ImfEnvmap.h): longitude = atan2(d.x, d.z), latitude =
// asin(d.y). The left edge of the image is longitude +pi, the right edge -pi, the top row
// latitude +pi/2 (+y, up). So the image centre looks along +z and a quarter from the left
// edge along +x. Texel centres sit at ((i + 0.5)/W, (j + 0.5)/H).
//
// Angular convention (Debevec's light-probe "angular map"): the image centre is the direction
// -z (in front of a viewer at +z looking at the origin, which is inkmat's default camera), the
// image's +x axis is world +x, its upward axis is world +y, and the rim of the inscribed disc
// is +z; the angle from -z grows linearly with the distance from the centre.
//
// rotation_deg turns the environment about the world +y axis, counter-clockwise seen from
// above. Angular images are resampled to lat-long once at load; all lookups then go through a
// lat-long mip-map pyramid (box-filtered 2x2 per level).
#include <memory>
#include <string>
#include <vector>

#include <inkmat/core/image.h>

namespace inkmat {

enum class EnvMapping { latlong, angular };

/// Lat-long image coordinates (s right, t down, both in [0,1]) of a unit direction, and back.
void latlong_coords(const Vec3& dir, double& s, double& t);
Vec3 latlong_direction(double s, double t);
/// Angular-map coordinates of a unit direction (s right, t down, in [0,1]), and back;
/// angular_direction returns false outside the disc.
void angular_coords(const Vec3& dir, double& s, double& t);
bool angular_direction(double s, double t, Vec3& dir);

class EnvironmentMap {
 public:
  /// `image`: 3-channel linear radiance in the given mapping. Throws std::invalid_argument
  /// when it is empty or has non-finite/negative values (the scene reader names the file).
  EnvironmentMap(const Image& image, EnvMapping mapping, double rotation_deg = 0, double intensity = 1);
  /// A map from the lookup pyramid another one made (pyramid()), as the cache keeps it.
  /// Throws std::invalid_argument unless it is a chain of 3-channel levels, each no larger than
  /// the one before, ending at 1 x 1.
  EnvironmentMap(std::vector<Image> pyramid, double rotation_deg);
  const std::vector<Image>& pyramid() const { return pyramid_; }

  /// Bilinear radiance at level 0 for a unit world direction.
  Vec3 radiance(const Vec3& dir) const;
  /// The level-0 texel that contains the direction (piecewise-constant: used by references).
  Vec3 radiance_nearest(const Vec3& dir) const;
  /// Radiance averaged over about `solid_angle` sr around dir (trilinear in the pyramid).
  Vec3 radiance_filtered(const Vec3& dir, double solid_angle) const;

  int levels() const { return static_cast<int>(pyramid_.size()); }
  const Image& level(int i) const { return pyramid_[static_cast<std::size_t>(i)]; }
  double rotation_deg() const { return rotation_deg_; }
  /// World direction of the map's own direction (applies the rotation), and its inverse.
  Vec3 to_world(const Vec3& map_dir) const;
  Vec3 to_map(const Vec3& world_dir) const;
  /// Mean radiance over the sphere (luminance), for exposure guesses and tests.
  double mean_luminance() const;

 private:
  std::vector<Image> pyramid_;
  double rotation_deg_ = 0, cos_r_ = 1, sin_r_ = 0;
};

struct SkyParams {
  Vec3 to_sun = normalize(Vec3{-0.45, 0.6, 0.66});  // world direction towards the sun
  double sun_radius_deg = 2.5;    // larger than the real sun so that a 512-wide map resolves it
  double sun_radiance = 300;      // sun disc radiance, sky is ~0.6..1.2
  int width = 512;                // lat-long size (height = width/2)
};
/// A lat-long sky: blue-white gradient above the horizon, a darker warm ground below, a
/// soft-edged sun disc. Deterministic.
Image make_sky_image(const SkyParams& params = {});

/// A photographer's studio: two rectangular soft boxes in a dim neutral room. A box is the set
/// of directions d (with dot(d, centre) > 0) whose angles from the centre, measured in the
/// box's own frame, lie within the half-width and half-height: horizontal angle
/// atan2(d.r, d.c) and vertical angle atan2(d.u, d.c), where c is the centre direction,
/// r = normalize(cross(c, +y)) (the box's horizontal axis, level with the floor) and
/// u = cross(r, c) (its upward axis; a box straight up or down uses r = +x). The boxes are rectangles in the tangent plane at c, so
/// they keep straight edges and their shape wherever they hang. Each edge fades over
/// edge_softness_deg with a smoothstep (centred on the nominal edge), so a box is exactly
/// its radiance inside (half-size - softness/2) and exactly background outside
/// (half-size + softness/2). The key box is up-left-front of the default camera (at +z
/// looking at -z: left is -x), the fill/rim box right-back; the key is the larger and
/// brighter. Background: a grey cyclorama (wall_radiance) above the horizon, a darker floor
/// (floor_radiance) below it, blended with a smoothstep over the 8 degrees below the horizon
/// (the cyc's curve). Neutral grey throughout (r = g = b).
struct StudioParams {
  Vec3 key_direction = normalize(Vec3{-0.6, 0.45, 0.65});   // world direction to the key box centre
  double key_half_width_deg = 20, key_half_height_deg = 14;
  double key_radiance = 10;
  Vec3 fill_direction = normalize(Vec3{0.75, 0.3, -0.6});   // world direction to the fill/rim box centre
  double fill_half_width_deg = 8, fill_half_height_deg = 18;  // a tall strip
  double fill_radiance = 3;
  double edge_softness_deg = 4;   // width of each edge's smoothstep ramp
  double wall_radiance = 0.10;    // cyclorama above the horizon
  double floor_radiance = 0.06;   // floor below it
  int width = 512;                // lat-long size (height = width/2)
};
/// The studio as a lat-long image, 4x4 supersampled per texel. Deterministic.
Image make_studio_image(const StudioParams& params = {});
/// The studio's radiance (grey, one channel) in an exact direction, without supersampling:
/// what make_studio_image averages, for tests and references.
double studio_radiance(const StudioParams& params, const Vec3& dir);

}  // namespace inkmat

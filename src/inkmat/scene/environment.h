#pragma once
// Environment maps: radiance arriving from every direction, from a lat-long or an angular
// (light-probe) image, or built in (procedural sky and sun).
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
  Vec3 bilinear(const Image& img, double s, double t) const;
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

}  // namespace inkmat

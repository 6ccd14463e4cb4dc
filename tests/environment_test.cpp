// Environment-map conventions: where a direction lands in a lat-long or angular image.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <inkmat/core/image_io.h>
#include <inkmat/scene/environment.h>

#include "test_support.h"

namespace inkmat {
namespace {

TEST(Environment, LatLongLandsOnOpenExrAxisMarks) {
  // OpenEXR's OrientationLatLong.exr draws its axes as dark red lines that meet at the +x,
  // -x, +z and -z directions; a few degrees away the map is light.
  INKMAT_REQUIRE_SHARED(path, "envmaps/openexr_OrientationLatLong.exr");
  const EnvironmentMap env(read_image(path), EnvMapping::latlong);
  for (const Vec3 axis : {Vec3{1, 0, 0}, Vec3{-1, 0, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}}) {
    const Vec3 on = env.radiance_nearest(axis);
    EXPECT_LT(on.y, 0.1) << "axis " << axis.x << "," << axis.z << " should sit on the dark axis lines";
    EXPECT_GT(on.x, on.y + 0.05) << "the axis lines are red";
    const Vec3 off = env.radiance_nearest(normalize(axis + Vec3{0.03, 0.05, 0.03}));
    EXPECT_GT(off.z, 0.5) << "a few degrees off the axis the map is light";
  }
  // The poles (+y at the top row, -y at the bottom) are dark red too.
  EXPECT_LT(env.radiance_nearest({0, 1, 0}).y, 0.1);
  EXPECT_LT(env.radiance_nearest({0, -1, 0}).y, 0.1);
}

TEST(Environment, LatLongPixelPositionsFollowOpenExr) {
  // ImfEnvmap.h: left edge longitude +pi, right edge -pi, top +pi/2; longitude 0 is +z and
  // pi/2 is +x.
  double s, t;
  latlong_coords({0, 0, 1}, s, t);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
  latlong_coords({1, 0, 0}, s, t);
  EXPECT_NEAR(s, 0.25, 1e-12);
  latlong_coords({-1, 0, 0}, s, t);
  EXPECT_NEAR(s, 0.75, 1e-12);
  latlong_coords({0, 1, 0}, s, t);
  EXPECT_NEAR(t, 0.0, 1e-12);
  latlong_coords({0, -1, 0}, s, t);
  EXPECT_NEAR(t, 1.0, 1e-12);
}

TEST(Environment, MappingsRoundTrip) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 d = normalize(Vec3{g(rng), g(rng), g(rng)});
    double s, t;
    latlong_coords(d, s, t);
    EXPECT_NEAR(dot(latlong_direction(s, t), d), 1.0, 1e-9);
    angular_coords(d, s, t);
    Vec3 back;
    ASSERT_TRUE(angular_direction(s, t, back));
    EXPECT_NEAR(dot(back, d), 1.0, 1e-6);
  }
}

// An angular map whose four quadrant marks sit at known directions: centre (-z), right (+x),
// top (+y), and a ring at 90 degrees from the centre (the equator z = 0).
TEST(Environment, AngularMapLandsOnKnownPixels) {
  const int n = 257;
  Image img = Image::rgb(n, n, 0.0f);
  auto mark = [&](double s, double t, Vec3 c) {
    img.set_rgb(std::clamp(static_cast<int>(s * n), 0, n - 1), std::clamp(static_cast<int>(t * n), 0, n - 1), c);
  };
  mark(0.5, 0.5, {1, 0, 0});    // centre: -z
  mark(0.75, 0.5, {0, 1, 0});   // halfway to the right rim: +x (90 degrees from -z)
  mark(0.5, 0.25, {0, 0, 1});   // halfway to the top rim: +y
  double s, t;
  angular_coords({0, 0, -1}, s, t);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
  angular_coords({1, 0, 0}, s, t);
  EXPECT_NEAR(s, 0.75, 1e-12);
  EXPECT_NEAR(t, 0.5, 1e-12);
  angular_coords({0, 1, 0}, s, t);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(t, 0.25, 1e-12);
  // Through the resampling to lat-long, the marks come back at those directions.
  const EnvironmentMap env(img, EnvMapping::angular);
  EXPECT_GT(env.radiance_nearest({0, 0, -1}).x, 0.1);
  EXPECT_GT(env.radiance_nearest({1, 0, 0}).y, 0.1);
  EXPECT_GT(env.radiance_nearest({0, 1, 0}).z, 0.1);
  EXPECT_LT(env.radiance_nearest({-1, 0, 0}).y, 1e-6);
}

TEST(Environment, RotationTurnsAboutY) {
  // A map lit only around +z, turned by +90 degrees (counter-clockwise seen from above:
  // +z goes to +x), is lit around +x.
  Image img = Image::rgb(64, 32, 0.0f);
  for (int y = 12; y < 20; ++y)
    for (int x = 28; x < 36; ++x) img.set_rgb(x, y, {1, 1, 1});
  const EnvironmentMap turned(img, EnvMapping::latlong, 90.0);
  EXPECT_GT(turned.radiance_nearest({1, 0, 0}).x, 0.5);
  EXPECT_LT(turned.radiance_nearest({0, 0, 1}).x, 1e-6);
  const Vec3 w = turned.to_world({0, 0, 1});
  EXPECT_NEAR(w.x, 1, 1e-12);
}

TEST(Environment, MipLevelsKeepTheMean) {
  const EnvironmentMap env(make_sky_image(), EnvMapping::latlong);
  ASSERT_GT(env.levels(), 5);
  // Each coarser level is a solid-angle-weighted average: the mean radiance stays.
  auto mean = [](const Image& img) {
    double sum = 0, wsum = 0;
    for (int y = 0; y < img.height(); ++y) {
      const double w = std::cos(kPi * ((y + 0.5) / img.height() - 0.5));
      for (int x = 0; x < img.width(); ++x) sum += w * luminance(img.rgb_at(x, y));
      wsum += w * img.width();
    }
    return sum / wsum;
  };
  const double m0 = mean(env.level(0));
  for (int l = 1; l < env.levels() - 1; ++l) EXPECT_NEAR(mean(env.level(l)), m0, 0.02 * m0) << "level " << l;
}

TEST(Environment, SkyHasSunAboveAndGroundBelow) {
  const SkyParams p;
  const EnvironmentMap env(make_sky_image(p), EnvMapping::latlong);
  EXPECT_GT(luminance(env.radiance(p.to_sun)), 100.0);
  EXPECT_GT(luminance(env.radiance({0, 1, 0})), luminance(env.radiance({0, -1, 0})));
}

}  // namespace
}  // namespace inkmat

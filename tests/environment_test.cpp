// Environment-map conventions: where a direction lands in a lat-long or angular image.
#include <cmath>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/scene/environment.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

// Thresholds, each set from a measurement (and its margin) so that the tests can fail:
// - a diffuse sphere in the default studio: the side facing the key gets 6.0 times the
//   irradiance of the side facing away and 4.5 times that of the side facing the fill;
constexpr double kKeyToAwayRatio = 3.0, kKeyToFillSideRatio = 2.0;
// - the real probes' upper-hemisphere mean luminance is 2.0 (Stage) to 9.3 (Uffizi) times
//   the lower one's;
constexpr double kUpperToLowerRatio = 1.5;
// - OrientationLatLong.exr: green on its dark red axis lines <= 0.017, on the light ground
//   beside them >= 0.49 (its green channel, 0..1);
constexpr double kAxisLineDark = 0.1, kAxisLineLight = 0.3;
// - its label glyphs: the "+" has a 12-texel vertical stroke, "-", X and Z at most 6; a Z's
//   two bars are 16 rows apart, the signs' single bar 1 row, X has none.
constexpr int kPlusStroke = 9, kZBarsApart = 10;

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

// ---- the built-in studio --------------------------------------------------------------------

// Cosine-weighted irradiance on a surface facing `n`, summed over the level-0 texels.
double irradiance(const EnvironmentMap& env, const Vec3& n) {
  const Image& img = env.level(0);
  double e = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const Vec3 d = latlong_direction((x + 0.5) / img.width(), (y + 0.5) / img.height());
      const double d_omega = (2 * kPi / img.width()) * (kPi / img.height()) * std::cos(std::asin(d.y));
      e += luminance(img.rgb_at(x, y)) * std::max(0.0, dot(n, d)) * d_omega;
    }
  return e;
}

// The direction at horizontal angle a and vertical angle b (radians) in a box's frame
// (environment.h: r = normalize(cross(c, +y)), u = cross(r, c)).
Vec3 box_direction(const Vec3& centre, double a, double b) {
  const Vec3 c = normalize(centre), r = normalize(cross(c, Vec3{0, 1, 0})), u = cross(r, c);
  return normalize(c + r * std::tan(a) + u * std::tan(b));
}

TEST(Studio, MapIsLatLongFiniteAndNonNegative) {
  const StudioParams p;
  const Image img = make_studio_image(p);
  EXPECT_EQ(img.width(), p.width);
  EXPECT_EQ(img.width(), 2 * img.height());
  for (float v : img.data()) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
  }
  // Deterministic: a second call gives the same texels.
  EXPECT_EQ(make_studio_image(p).data(), img.data());
  // The constructor's own checks accept it.
  EXPECT_NO_THROW((void)EnvironmentMap(img, EnvMapping::latlong));
}

TEST(Studio, BoxCentresCarryTheBoxRadianceWellAboveTheBackground) {
  const StudioParams p;
  const EnvironmentMap env(make_studio_image(p), EnvMapping::latlong);
  const double background = std::max(p.wall_radiance, p.floor_radiance);
  for (const auto& [dir, radiance] : {std::pair{p.key_direction, p.key_radiance}, std::pair{p.fill_direction, p.fill_radiance}}) {
    // Inside (half-size - softness/2) a box is exactly its radiance: the exact function,
    // and the map's bilinear lookup of texels averaged well inside the box.
    EXPECT_DOUBLE_EQ(studio_radiance(p, dir), radiance);
    EXPECT_NEAR(luminance(env.radiance(dir)), radiance, 1e-5 * radiance);
    EXPECT_GT(radiance, 10 * background) << "a soft box stands well above the room";
  }
  EXPECT_GT(p.key_radiance, 2 * p.fill_radiance) << "the key is clearly the brighter box";
  EXPECT_GT(luminance(env.radiance(p.key_direction)), 2 * luminance(env.radiance(p.fill_direction)));
  // The key box is also the larger one (a larger highlight on a glossy sphere).
  EXPECT_GT(p.key_half_width_deg * p.key_half_height_deg, p.fill_half_width_deg * p.fill_half_height_deg);
}

TEST(Studio, BoxesAreSoftEdgedRectangles) {
  const StudioParams p;
  const double deg = kPi / 180, soft = p.edge_softness_deg * deg;
  const double hw = p.key_half_width_deg * deg, hh = p.key_half_height_deg * deg;
  auto at = [&](double a, double b) { return studio_radiance(p, box_direction(p.key_direction, a, b)); };
  // A corner just inside both edges is lit: a rectangle, not a disc or an ellipse.
  EXPECT_DOUBLE_EQ(at(hw - soft, hh - soft), p.key_radiance);
  EXPECT_DOUBLE_EQ(at(-(hw - soft), -(hh - soft)), p.key_radiance);
  // Just outside an edge (beyond the ramp) is the room.
  EXPECT_LT(at(hw + soft, 0), 2 * p.wall_radiance);
  EXPECT_LT(at(0, hh + soft), 2 * p.wall_radiance);
  // On the nominal edge the smoothstep is half way; across the ramp it falls monotonically.
  const double mid = at(hw, 0);
  EXPECT_NEAR(mid, 0.5 * (p.key_radiance + studio_radiance(p, box_direction(p.key_direction, hw + soft, 0))), 0.02 * p.key_radiance);
  double last = at(hw - soft / 2, 0);
  for (int i = 1; i <= 8; ++i) {
    const double v = at(hw - soft / 2 + soft * i / 8, 0);
    EXPECT_LE(v, last + 1e-12) << "step " << i;
    last = v;
  }
}

TEST(Studio, TheTwoBoxesAreSeparateRegions) {
  const StudioParams p;
  const EnvironmentMap env(make_studio_image(p), EnvMapping::latlong);
  // Halfway between the two centres is the bare wall.
  const Vec3 mid = normalize(p.key_direction + p.fill_direction);
  EXPECT_NEAR(luminance(env.radiance(mid)), p.wall_radiance, 0.05 * p.wall_radiance);
  // Along the great circle from the key to the fill the radiance drops to the background and
  // rises again: lit, dark, lit — two regions.
  const Vec3 k = normalize(p.key_direction), f = normalize(p.fill_direction);
  const double omega = std::acos(dot(k, f));
  int regions = 0;
  bool lit = false;
  for (int i = 0; i <= 200; ++i) {
    const double t = i / 200.0;
    const Vec3 d = normalize(k * std::sin((1 - t) * omega) + f * std::sin(t * omega));
    const bool now = studio_radiance(p, d) > 0.5 * p.fill_radiance;
    if (now && !lit) ++regions;
    lit = now;
  }
  EXPECT_EQ(regions, 2);
}

TEST(Studio, FloorIsDarkerThanTheWallAndTheKeyLightsItsSide) {
  const StudioParams p;
  const EnvironmentMap env(make_studio_image(p), EnvMapping::latlong);
  // Straight down is floor, straight up is wall (no box there).
  EXPECT_NEAR(luminance(env.radiance({0, -1, 0})), p.floor_radiance, 1e-6);
  EXPECT_NEAR(luminance(env.radiance({0, 1, 0})), p.wall_radiance, 1e-6);
  EXPECT_LT(p.floor_radiance, p.wall_radiance);
  // A diffuse sphere: the side facing the key gets several times the irradiance of the side
  // facing away from it, and more than the side facing the fill.
  const Vec3 key = normalize(p.key_direction), fill = normalize(p.fill_direction);
  const double e_key = irradiance(env, key), e_away = irradiance(env, -key), e_fill = irradiance(env, fill);
  EXPECT_GT(e_key, kKeyToAwayRatio * e_away) << "key side " << e_key << ", far side " << e_away;
  EXPECT_GT(e_key, kKeyToFillSideRatio * e_fill) << "key side " << e_key << ", fill side " << e_fill;
}

// A small scene around one environment light.
std::string env_scene(const std::string& light) {
  return R"({"camera": {"projection": "orthographic", "extent": 2.4, "resolution": [32, 32]},
             "object": {"sphere": {"radius": 1}},
             "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.5}},
             "lights": [)" + light + "]}";
}

TEST(Studio, SceneKeyLoadsTheStudio) {
  const Scene s = load_scene_json(env_scene(R"({"type": "environment", "builtin": "studio", "rotation_deg": 90, "intensity": 2})"),
                                  "studio.json", "");
  ASSERT_EQ(s.lights.size(), 1u);
  const auto& e = std::get<EnvironmentLight>(s.lights[0]);
  EXPECT_EQ(e.source, "builtin:studio");
  ASSERT_TRUE(e.map);
  const StudioParams p;
  // Turned by 90 degrees and doubled: the key box's centre lands at the turned direction.
  const Vec3 key_world = e.map->to_world(p.key_direction);
  EXPECT_NEAR(luminance(e.map->radiance(key_world)), 2 * p.key_radiance, 1e-4 * p.key_radiance);
}

TEST(Studio, SceneRejectsUnknownBuiltinsAndSkyKeys) {
  testing::expect_scene_input_error(env_scene(R"({"type": "environment", "builtin": "studoi"})"), "studio.json",
                                    "lights[0].builtin", {"expected one of \"sky\", \"studio\"", "did you mean \"studio\"?"});
  testing::expect_scene_input_error(env_scene(R"({"type": "environment", "builtin": "moon"})"), "studio.json",
                                    "lights[0].builtin", {"expected one of \"sky\", \"studio\"", "got \"moon\""});
  testing::expect_scene_input_error(env_scene(R"({"type": "environment", "builtin": "studio", "to_sun": [0, 1, 0]})"),
                                    "studio.json", "lights[0].to_sun", {"'to_sun' applies only to the built-in sky"});
  testing::expect_scene_input_error(env_scene(R"({"type": "environment", "file": "x.hdr", "to_sun": [0, 1, 0]})"),
                                    "studio.json", "lights[0].to_sun", {"'to_sun' applies only to the built-in sky"});
  testing::expect_scene_input_error(env_scene(R"({"type": "environment", "builtin": "studio", "mapping": "angular"})"),
                                    "studio.json", "lights[0].mapping", {"built-in environments are lat-long"});
}

// ---- the real light probes in ../shared/data/envmaps ----------------------------------------

struct Probe {
  const char* file;
  bool sky_above;  // the upper hemisphere is brighter (sky, windows, lamps above the horizon)
};
const Probe kProbes[] = {
    {"probulator_ennis.hdr", true},          {"probulator_grace.hdr", true},
    {"probulator_pisa.hdr", true},           {"probulator_uffizi.hdr", true},
    {"probulator_wells.hdr", true},          {"openexr_KernerEnvLatLong.exr", true},
    {"openexr_StageEnvLatLong.exr", true},   {"openexr_OrientationLatLong.exr", false},
};

// Solid-angle-weighted mean luminance of the rows above (upper) and below (lower) the equator.
void hemisphere_means(const Image& img, double& upper, double& lower) {
  double su = 0, wu = 0, sl = 0, wl = 0;
  for (int y = 0; y < img.height(); ++y) {
    const double w = std::cos(kPi * ((y + 0.5) / img.height() - 0.5));
    double row = 0;
    for (int x = 0; x < img.width(); ++x) row += luminance(img.rgb_at(x, y));
    if (2 * y < img.height()) su += w * row, wu += w * img.width();
    else sl += w * row, wl += w * img.width();
  }
  upper = su / wu;
  lower = sl / wl;
}

TEST(Probe, EveryProbeLoadsAsLatLongWithTheSkyAbove) {
  INKMAT_REQUIRE_SHARED(dir, "envmaps");
  for (const Probe& probe : kProbes) {
    const std::string path = dir + "/" + probe.file;
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << path << " is missing from ../shared/data/envmaps";
      continue;
    }
    const Image img = read_image(path);
    EXPECT_GE(img.channels(), 3) << probe.file;
    EXPECT_EQ(img.width(), 2 * img.height()) << probe.file << " is " << img.width() << "x" << img.height();
    EXPECT_GE(img.width(), 256) << probe.file;
    bool finite = true;
    for (float v : img.data()) finite = finite && std::isfinite(v) && v >= 0;
    EXPECT_TRUE(finite) << probe.file << " has negative or non-finite values";
    EXPECT_NO_THROW((void)EnvironmentMap(img, EnvMapping::latlong)) << probe.file;
    double upper = 0, lower = 0;
    hemisphere_means(img, upper, lower);
    if (probe.sky_above) {
      EXPECT_GT(upper, kUpperToLowerRatio * lower) << probe.file << ": upper " << upper << ", lower " << lower;
    }
  }
}

TEST(Probe, OpenExrMapsReadTheWayTheirPreviewsShowThem) {
  // Each OpenEXR map comes with the JPEG preview its authors made. Our reading correlates
  // with the preview as it is, far better than with the preview mirrored left-right, flipped
  // upside down or turned half-way round: the reader neither flips nor shifts.
  INKMAT_REQUIRE_SHARED(dir, "envmaps");
  for (const char* name : {"openexr_KernerEnvLatLong", "openexr_StageEnvLatLong", "openexr_OrientationLatLong"}) {
    const Image exr = read_image(dir + "/" + name + ".exr");
    const Image jpg = read_image(dir + "/" + name + ".preview.jpg");
    ASSERT_EQ(exr.width(), jpg.width()) << name;
    ASSERT_EQ(exr.height(), jpg.height()) << name;
    const int w = exr.width(), h = exr.height();
    std::vector<double> a, direct, mirrored, flipped, turned;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        a.push_back(std::log(1e-3 + luminance(exr.rgb_at(x, y))));
        direct.push_back(luminance(jpg.rgb_at(x, y)));
        mirrored.push_back(luminance(jpg.rgb_at(w - 1 - x, y)));
        flipped.push_back(luminance(jpg.rgb_at(x, h - 1 - y)));
        turned.push_back(luminance(jpg.rgb_at((x + w / 2) % w, y)));
      }
    auto corr = [&](const std::vector<double>& b) {
      double ma = 0, mb = 0;
      for (std::size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
      ma /= static_cast<double>(a.size());
      mb /= static_cast<double>(b.size());
      double sab = 0, saa = 0, sbb = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
      }
      return sab / std::sqrt(saa * sbb);
    };
    const double c0 = corr(direct);
    EXPECT_GT(c0, 0.85) << name;
    for (const auto* other : {&mirrored, &flipped, &turned}) EXPECT_LT(corr(*other), c0 - 0.3) << name;
  }
}

// Darkest green over a short arc (+-0.8 degrees) through `d`, turning about `axis` (choose it
// so that the arc crosses the line: Y for a vertical line, a horizontal axis for a level one):
// the axis lines of OrientationLatLong.exr are 1-2 texels wide, so a single texel may miss them.
double darkest_across(const EnvironmentMap& env, const Vec3& d, const Vec3& axis) {
  double m = 1e9;
  for (int k = -4; k <= 4; ++k) {
    const double a = k * 0.2 * kPi / 180;
    const Vec3 n = normalize(axis);
    const Vec3 q = d * std::cos(a) + cross(n, d) * std::sin(a) + n * (dot(n, d) * (1 - std::cos(a)));
    m = std::min(m, env.radiance_nearest(q).y);
  }
  return m;
}

TEST(Probe, OrientationMapAxesPointWhereTheirLabelsSay) {
  // OrientationLatLong.exr draws, at each of +x, -x, +z and -z on the equator, a small frame:
  // a dark red line up towards +y (labelled Y) and one along the equator towards the positive
  // end of the other horizontal axis (labelled X or Z); at the poles, lines run down the
  // meridians of +x and +z. Under environment.h's convention each line must leave its axis
  // point in the labelled direction: a mirrored or turned reading would point them elsewhere.
  INKMAT_REQUIRE_SHARED(path, "envmaps/openexr_OrientationLatLong.exr");
  const EnvironmentMap env(read_image(path), EnvMapping::latlong);
  const Vec3 X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
  struct Frame {
    const char* name;
    Vec3 axis, other;  // other: the horizontal axis whose positive end the equator line points to
  };
  const double dark = kAxisLineDark, light = kAxisLineLight;
  for (const Frame& f : {Frame{"+x", X, Z}, Frame{"-x", -X, Z}, Frame{"+z", Z, X}, Frame{"-z", -Z, X}}) {
    for (double deg : {2.0, 10.0, 20.0}) {
      const double a = deg * kPi / 180;
      const Vec3 towards = normalize(f.axis * std::cos(a) + f.other * std::sin(a));
      const Vec3 away = normalize(f.axis * std::cos(a) - f.other * std::sin(a));
      const Vec3 up = normalize(f.axis * std::cos(a) + Y * std::sin(a));
      EXPECT_LT(darkest_across(env, towards, f.other), dark) << f.name << ": the line towards +other, " << deg << " deg";
      EXPECT_GT(darkest_across(env, away, f.other), light) << f.name << ": nothing towards -other, " << deg << " deg";
      EXPECT_LT(darkest_across(env, up, Y), dark) << f.name << ": the Y line, " << deg << " deg";
    }
    for (double deg : {10.0, 20.0}) {  // below the axis point (5 degrees down is the label)
      const double a = deg * kPi / 180;
      const Vec3 down = normalize(f.axis * std::cos(a) - Y * std::sin(a));
      EXPECT_GT(darkest_across(env, down, Y), light) << f.name << ": nothing below, " << deg << " deg";
    }
  }
  // The poles: lines down the +x and +z meridians, none down -x and -z.
  for (double lat : {70.0, 80.0, 85.0})
    for (double sign : {1.0, -1.0}) {
      const double a = lat * kPi / 180;
      auto meridian = [&](const Vec3& h) { return normalize(h * std::cos(a) + Y * (sign * std::sin(a))); };
      EXPECT_LT(darkest_across(env, meridian(X), Y), dark) << "pole " << sign << ", +x meridian, lat " << lat;
      EXPECT_LT(darkest_across(env, meridian(Z), Y), dark) << "pole " << sign << ", +z meridian, lat " << lat;
      EXPECT_GT(darkest_across(env, meridian(-X), Y), light) << "pole " << sign << ", -x meridian, lat " << lat;
      EXPECT_GT(darkest_across(env, meridian(-Z), Y), light) << "pole " << sign << ", -z meridian, lat " << lat;
    }
}

TEST(Probe, OrientationMapLabelsReadPlusXMinusXPlusZMinusZ) {
  // Beside each equator axis point the file prints its name: "+X", "-X", "+Z", "-Z" in black,
  // 14-36 texels below the equator (at 1024x512), left or right of the point. Read two glyph
  // features there: a "+" has a long vertical stroke (a "-", X and Z have none), and a "Z" has
  // two horizontal bars far apart (top and bottom; the signs' bars are one stroke, X has none).
  INKMAT_REQUIRE_SHARED(path, "envmaps/openexr_OrientationLatLong.exr");
  const Image img = read_image(path);
  ASSERT_EQ(img.width(), 1024);
  ASSERT_EQ(img.height(), 512);
  const int w = img.width();
  auto dark = [&](int x, int y) { return img.rgb_at(((x % w) + w) % w, y).y < 0.1; };
  struct Label {
    const char* text;
    Vec3 axis;
    bool plus, z;
  };
  for (const Label& l : {Label{"+X", {1, 0, 0}, true, false}, Label{"-X", {-1, 0, 0}, false, false},
                         Label{"+Z", {0, 0, 1}, true, true}, Label{"-Z", {0, 0, -1}, false, true}}) {
    double s, t;
    latlong_coords(l.axis, s, t);
    const int cx = static_cast<int>(std::lround(s * w)), cy = static_cast<int>(std::lround(t * img.height()));
    const int x0 = cx - 50, x1 = cx + 70, y0 = cy + 10, y1 = cy + 36;
    int longest_vertical = 0, first_bar = -1, last_bar = -1;
    for (int x = x0; x <= x1; ++x)
      for (int y = y0, run = 0; y <= y1; ++y) {
        run = dark(x, y) ? run + 1 : 0;
        longest_vertical = std::max(longest_vertical, run);
      }
    for (int y = y0; y <= y1; ++y) {
      int best = 0;
      for (int x = x0, run = 0; x <= x1; ++x) {
        run = dark(x, y) ? run + 1 : 0;
        best = std::max(best, run);
      }
      if (best >= 10) {
        if (first_bar < 0) first_bar = y;
        last_bar = y;
      }
    }
    EXPECT_EQ(longest_vertical >= kPlusStroke, l.plus) << l.text << ": longest vertical stroke " << longest_vertical;
    EXPECT_EQ(first_bar >= 0 && last_bar - first_bar >= kZBarsApart, l.z) << l.text << ": bars at rows " << first_bar << ".." << last_bar;
  }
}

}  // namespace
}  // namespace inkmat

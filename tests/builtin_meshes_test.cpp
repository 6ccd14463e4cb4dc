// Built-in meshes (scene/builtin_meshes.h): closed, outward-facing, the torus's analytic
// volume, tangents and UVs at the sphere's texel density, and the scene key that names them.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <inkmat/scene/builtin_meshes.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {


/// Enclosed volume by the divergence theorem (positive when the winding faces outwards).
double enclosed_volume(const TriangleMesh& m) {
  double v = 0;
  for (std::size_t k = 0; k < m.indices.size(); k += 3)
    v += dot(m.positions[m.indices[k]], cross(m.positions[m.indices[k + 1]], m.positions[m.indices[k + 2]]));
  return v / 6;
}

TEST(BuiltinMeshes, TorusEnclosesItsAnalyticVolume) {
  // 2 pi^2 R r^2 for R = 0.7, r = 0.3; a 192 x 64 tessellation is within 0.5%.
  const TriangleMesh m = make_builtin_mesh("torus");
  const double expected = 2 * kPi * kPi * 0.7 * 0.3 * 0.3;
  EXPECT_NEAR(enclosed_volume(m), expected, 0.005 * expected);
}

TEST(BuiltinMeshes, EveryMeshIsClosedOutwardAndFitsTheUnitBox) {
  for (const std::string& name : builtin_mesh_names()) {
    SCOPED_TRACE(name);
    const TriangleMesh m = make_builtin_mesh(name);
    ASSERT_GT(m.triangle_count(), 1000u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    EXPECT_GT(enclosed_volume(m), 0.05);
    for (const Vec3& p : m.positions) {
      EXPECT_LE(std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}), 1.0);
    }
    // Vertex normals agree with the faces' winding (outward) and tangents are orthonormal to them.
    int agreeing = 0, faces = 0;
    for (std::size_t k = 0; k < m.indices.size(); k += 3) {
      const Vec3 &a = m.positions[m.indices[k]], &b = m.positions[m.indices[k + 1]], &c = m.positions[m.indices[k + 2]];
      const Vec3 w = cross(b - a, c - a);
      if (length(w) < 1e-12) continue;  // the vase's poles
      ++faces;
      if (dot(normalize(w), m.normals[m.indices[k]]) > 0.9) ++agreeing;
    }
    EXPECT_GT(agreeing, 0.99 * faces);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      EXPECT_NEAR(length(m.normals[v]), 1.0, 1e-9);
      EXPECT_NEAR(dot(m.normals[v], m.tangents[v]), 0.0, 1e-9);
    }
  }
}

TEST(BuiltinMeshes, UvsHaveTheSpheresTexelDensity) {
  // The unit sphere's equator spans 2 pi scene units per unit of u (and pi per unit of v). The
  // built-in meshes round to whole repeats on closed directions, so a thin part (the vase's
  // circumference is 2.9) gets one repeat: the density lies between pi / 1.1 and 2 pi * 1.5.
  for (const std::string& name : builtin_mesh_names()) {
    SCOPED_TRACE(name);
    const TriangleMesh m = make_builtin_mesh(name);
    double length_sum = 0, u_sum = 0;
    for (std::size_t k = 0; k < m.indices.size(); k += 3) {
      const auto i = m.indices[k], j = m.indices[k + 1];
      const double du = std::fabs(m.us[j] - m.us[i]);
      if (du == 0) continue;
      length_sum += length(m.positions[j] - m.positions[i]);
      u_sum += du;
    }
    const double per_unit = length_sum / u_sum;
    EXPECT_GT(per_unit, kPi / 1.1);
    EXPECT_LT(per_unit, 2 * kPi * 1.5);
  }
}

TEST(BuiltinMeshes, TheSceneKeyLoadsThemAndAnUnknownNameIsAnError) {
  const Scene s = load_scene_json(
      R"({"camera": {"resolution": [64, 64]}, "object": {"mesh": {"builtin": "vase"}},
          "material": {"preset": "oak"}, "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})",
      "vase.json", ".");
  const auto* mo = std::get_if<MeshObject>(&s.object.shape);
  ASSERT_NE(mo, nullptr);
  EXPECT_EQ(mo->path, "builtin:vase");
  EXPECT_GT(mo->mesh->triangle_count(), 1000u);
  testing::expect_scene_input_error(
      R"({"camera": {}, "object": {"mesh": {"builtin": "teapot"}}, "material": {"preset": "oak"}, "lights": []})", "bad.json",
      "object.mesh.builtin", {"teapot", "torus", "vase", "knot"});
  testing::expect_scene_input_error(R"({"camera": {}, "object": {"mesh": 3}, "material": {"preset": "oak"}, "lights": []})", "bad.json",
                                    "object.mesh", {"model file name"});
}

}  // namespace
}  // namespace inkmat

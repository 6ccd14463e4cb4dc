// OBJ loading (attributes, automatic normals/UVs/tangents, every malformed case) and Embree
// intersection against analytic answers. Every OBJ is written by the test into a TempDir.
#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/error.h>
#include <inkmat/scene/mesh.h>

#include "test_support.h"

namespace inkmat {
namespace {

using testing::TempDir;
using testing::write_text;

void expect_near_vec(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

/// Distance between two u's on the wrapped longitude.
double wrapped_du(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 1.0 - d);
}

TriangleMesh load_text(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  write_text(path, text);
  return load_mesh(path);
}

std::shared_ptr<const TriangleMesh> shared_text(const TempDir& dir, const std::string& name, const std::string& text) {
  return std::make_shared<const TriangleMesh>(load_text(dir, name, text));
}

/// The unit cube [-0.5, 0.5]^3 as six quads with one normal per face and a 0..1 UV square on
/// each face (u along the first listed edge).
std::string cube_obj(bool normals, bool uvs) {
  std::ostringstream os;
  os << "# unit cube\n";
  for (int i = 0; i < 8; ++i) {
    os << "v " << ((i & 1) ? 0.5 : -0.5) << " " << ((i & 2) ? 0.5 : -0.5) << " " << ((i & 4) ? 0.5 : -0.5) << "\n";
  }
  os << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  os << "vn 1 0 0\nvn -1 0 0\nvn 0 1 0\nvn 0 -1 0\nvn 0 0 1\nvn 0 0 -1\n";
  // Vertex i has x = bit 0, y = bit 1, z = bit 2 (1-based in the file). Counter-clockwise
  // seen from outside.
  const int faces[6][4] = {{2, 4, 8, 6}, {1, 5, 7, 3}, {3, 7, 8, 4}, {1, 2, 6, 5}, {5, 6, 8, 7}, {1, 3, 4, 2}};
  for (int f = 0; f < 6; ++f) {
    os << "f";
    for (int k = 0; k < 4; ++k) {
      os << " " << faces[f][k];
      if (uvs && normals) os << "/" << (k + 1) << "/" << (f + 1);
      else if (uvs) os << "/" << (k + 1);
      else if (normals) os << "//" << (f + 1);
    }
    os << "\n";
  }
  return os.str();
}

struct UvSphere {
  Vec3 center{0, 0, 0};
  double radius = 1;
  int n_lat = 32, n_lon = 64;
  bool normals = false;
};

/// A latitude–longitude sphere with its vertices on the exact sphere: quads between the
/// rings, triangle fans at the poles, counter-clockwise from outside.
std::string uv_sphere_obj(const UvSphere& s) {
  std::ostringstream os;
  os.precision(17);
  const auto emit = [&](double theta, double phi) {
    const Vec3 d{std::sin(phi) * std::cos(theta), std::sin(theta), std::cos(phi) * std::cos(theta)};
    const Vec3 p = s.center + d * s.radius;
    os << "v " << p.x << " " << p.y << " " << p.z << "\n";
    if (s.normals) os << "vn " << d.x << " " << d.y << " " << d.z << "\n";
  };
  emit(-kPi / 2, 0);  // vertex 1: south pole
  for (int k = 1; k < s.n_lat; ++k)
    for (int j = 0; j < s.n_lon; ++j) emit(-kPi / 2 + kPi * k / s.n_lat, 2 * kPi * j / s.n_lon);
  emit(kPi / 2, 0);  // last vertex: north pole
  const int north = 2 + (s.n_lat - 1) * s.n_lon;
  const auto ring = [&](int k, int j) { return 2 + (k - 1) * s.n_lon + (j % s.n_lon); };
  const auto corner = [&](int i) { return s.normals ? std::to_string(i) + "//" + std::to_string(i) : std::to_string(i); };
  for (int j = 0; j < s.n_lon; ++j) {
    os << "f " << corner(1) << " " << corner(ring(1, j + 1)) << " " << corner(ring(1, j)) << "\n";
    for (int k = 1; k + 1 < s.n_lat; ++k) {
      os << "f " << corner(ring(k, j)) << " " << corner(ring(k, j + 1)) << " " << corner(ring(k + 1, j + 1)) << " "
         << corner(ring(k + 1, j)) << "\n";
    }
    os << "f " << corner(ring(s.n_lat - 1, j)) << " " << corner(ring(s.n_lat - 1, j + 1)) << " " << corner(north)
       << "\n";
  }
  return os.str();
}

/// Random rays from outside towards points near the centre of a sphere.
std::vector<Ray> rays_at_sphere(const Sphere& s, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const auto random_unit = [&] {
    for (;;) {
      const Vec3 p{uni(rng), uni(rng), uni(rng)};
      const double l = length(p);
      if (l > 0.1 && l <= 1) return p / l;
    }
  };
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) {
    const Vec3 origin = s.center + random_unit() * (3 * s.radius);
    const Vec3 target = s.center + random_unit() * (0.3 * s.radius);
    rays.push_back({origin, normalize(target - origin)});
  }
  return rays;
}

// ---------------------------------------------------------------------------------------------
// Loading.
// ---------------------------------------------------------------------------------------------

TEST(LoadObj, CubeWithFileNormalsAndUvsIsDeindexed) {
  TempDir dir;
  const TriangleMesh mesh = load_text(dir, "cube.obj", cube_obj(true, true));
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.positions.size(), 24u);  // each corner once per face normal
  EXPECT_FALSE(mesh.automatic_normals);
  EXPECT_FALSE(mesh.automatic_uvs);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
  ASSERT_EQ(mesh.tangent_signs.size(), mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    EXPECT_NEAR(length(mesh.normals[i]), 1.0, 1e-12);
    EXPECT_NEAR(length(mesh.tangents[i]), 1.0, 1e-12);
    EXPECT_NEAR(dot(mesh.tangents[i], mesh.normals[i]), 0.0, 1e-12);
    EXPECT_TRUE(mesh.tangent_signs[i] == 1.0 || mesh.tangent_signs[i] == -1.0);
  }
}

TEST(LoadObj, SharedPositionsStaySharedWithoutFileAttributes) {
  TempDir dir;
  const TriangleMesh mesh = load_text(dir, "cube.obj", cube_obj(false, false));
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.positions.size(), 8u);
  EXPECT_TRUE(mesh.automatic_normals);
  EXPECT_TRUE(mesh.automatic_uvs);
  // A cube corner's smooth normal points out of its octant.
  for (std::size_t i = 0; i < 8; ++i) {
    const Vec3& p = mesh.positions[i];
    const Vec3& n = mesh.normals[i];
    EXPECT_GT(n.x * p.x, 0);
    EXPECT_GT(n.y * p.y, 0);
    EXPECT_GT(n.z * p.z, 0);
  }
}

TEST(LoadObj, SmoothNormalsAreAreaWeighted) {
  // A tent: triangle A (area 0.5, normal +z) and triangle B (area 1, normal -y) share the
  // edge from (0,0,0) to (1,0,0).
  TempDir dir;
  const TriangleMesh mesh = load_text(dir, "tent.obj",
                                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 -2\n"
                                      "f 1 2 3\nf 2 1 4\n");
  ASSERT_TRUE(mesh.automatic_normals);
  ASSERT_EQ(mesh.positions.size(), 4u);
  const Vec3 shared = normalize(Vec3{0, 0, 1} * 0.5 + Vec3{0, -1, 0} * 1.0);
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec3& p = mesh.positions[i];
    if (p == Vec3{0, 0, 0} || p == Vec3{1, 0, 0}) expect_near_vec(mesh.normals[i], shared, 1e-12);
    if (p == Vec3{0, 1, 0}) expect_near_vec(mesh.normals[i], {0, 0, 1}, 1e-12);
    if (p == Vec3{0, 0, -2}) expect_near_vec(mesh.normals[i], {0, -1, 0}, 1e-12);
  }
}

TEST(LoadObj, FileNormalsAreUsedAndNormalised) {
  TempDir dir;
  const TriangleMesh mesh = load_text(dir, "quad.obj",
                                      "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                      "vn 0.6 0 0.8\nvn 0 0 2\n"
                                      "f 1//1 2//1 3//2 4//2\n");
  EXPECT_FALSE(mesh.automatic_normals);
  EXPECT_EQ(mesh.triangle_count(), 2u);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    if (mesh.positions[i].y < 0) expect_near_vec(mesh.normals[i], {0.6, 0, 0.8}, 1e-7);
    else expect_near_vec(mesh.normals[i], {0, 0, 1}, 1e-12);
  }
  // Without them the same quad gets the face normal.
  const TriangleMesh automatic = load_text(dir, "quad2.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
  EXPECT_TRUE(automatic.automatic_normals);
  for (const Vec3& n : automatic.normals) expect_near_vec(n, {0, 0, 1}, 1e-12);
}

TEST(LoadObj, NormalsFromTheFileOnlyWhenEveryCornerHasOne) {
  TempDir dir;
  const TriangleMesh mesh = load_text(dir, "mixed.obj",
                                      "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 1 0 0\nvt 0 0\n"
                                      "f 1//1 2//1 3//1\nf 1/1 3/1 4/1\n");
  EXPECT_TRUE(mesh.automatic_normals);
  EXPECT_TRUE(mesh.automatic_uvs);
  for (const Vec3& n : mesh.normals) expect_near_vec(n, {0, 0, 1}, 1e-12);
}

TEST(LoadObj, AutomaticUvsFollowTheSphereFormulaAboutTheBoundingBoxCentre) {
  TempDir dir;
  const UvSphere spec{{1, 2, 3}, 2, 16, 32, false};
  const TriangleMesh mesh = load_text(dir, "sphere.obj", uv_sphere_obj(spec));
  ASSERT_TRUE(mesh.automatic_uvs);
  ASSERT_TRUE(mesh.automatic_normals);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const Vec3 d = normalize(mesh.positions[i] - spec.center);
    const double u = 0.5 + std::atan2(d.x, d.z) / (2 * kPi);
    const double v = 0.5 + std::asin(d.y) / kPi;
    EXPECT_NEAR(mesh.us[i], u, 1e-6);  // positions pass through float
    EXPECT_NEAR(mesh.vs[i], v, 1e-6);
    // The accumulated tangent is close to the analytic d/du direction (within ~0.03 here: the
    // quads' diagonals make the sums slightly asymmetric); at the seam column only if the
    // seam triangles' u's were unwrapped (else ~0.09).
    if (std::fabs(d.y) < 0.9) {
      const double phi = std::atan2(d.x, d.z);
      EXPECT_LT(length(mesh.tangents[i] - Vec3{std::cos(phi), 0, -std::sin(phi)}), 0.05) << phi;
    }
  }
}

TEST(LoadObj, FileUvsAndTangentsFollowTheUvLayout) {
  TempDir dir;
  // u runs along +x on the first, mirrored (along -x) on the second copy.
  const TriangleMesh mesh = load_text(dir, "tri.obj",
                                      "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                      "vt 0.1 0.2\nvt 0.9 0.3\nvt 0.4 0.8\n"
                                      "f 1/1 2/2 3/3\n");
  ASSERT_FALSE(mesh.automatic_uvs);
  const Vec3 dpdu = normalize(Vec3{0.6, -0.1, 0});  // from the UV deltas, see MeshIntersect below
  for (std::size_t i = 0; i < 3; ++i) {
    expect_near_vec(mesh.tangents[i], dpdu, 1e-7);
    EXPECT_EQ(mesh.tangent_signs[i], 1.0);
  }
  const TriangleMesh mirrored = load_text(dir, "mirror.obj",
                                          "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                          "vt 0.9 0.2\nvt 0.1 0.3\nvt 0.6 0.8\n"
                                          "f 1/1 2/2 3/3\n");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(mirrored.tangent_signs[i], -1.0);
}

TEST(LoadObj, DegenerateUvsStillGiveAnOrthogonalTangent) {
  TempDir dir;
  const TriangleMesh mesh = load_text(dir, "flat_uv.obj",
                                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.5\nf 1/1 2/1 3/1\n");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(all_finite(mesh.tangents[i]));
    EXPECT_NEAR(length(mesh.tangents[i]), 1.0, 1e-12);
    EXPECT_NEAR(dot(mesh.tangents[i], mesh.normals[i]), 0.0, 1e-12);
  }
}

TEST(LoadObj, GroupsPolygonsCommentsAndLineEndings) {
  TempDir dir;
  // Two objects, a pentagon, relative indices, a forward reference, comments, CRLF.
  const TriangleMesh mesh = load_text(dir, "groups.obj",
                                      "# header\r\n"
                                      "o first\r\n"
                                      "v 0 0 0 # origin\r\n"
                                      "v 1 0 0\r\nv 1 1 0\r\n"
                                      "f -3 -2 -1\r\n"
                                      "o second\r\n"
                                      "g pentagon\r\n"
                                      "f 4 5 6 7 8\r\n"
                                      "v 0 0 1\r\nv 1 0 1\r\nv 1.5 1 1\r\nv 0.5 1.5 1\r\nv -0.5 1 1\r\n"
                                      "s 1\r\nusemtl nothing\r\nl 1 2\r\n");
  EXPECT_EQ(mesh.triangle_count(), 1u + 3u);
  const TriangleMesh cr = load_text(dir, "cr.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r");
  EXPECT_EQ(cr.triangle_count(), 1u);
  // Underflow to zero is harmless; w and vertex colours are accepted.
  const TriangleMesh odd = load_text(dir, "odd.obj", "v 1e-400 0 0 1\nv 1 0 0 1 0.5 0.5\nv +.5 1. 0\nf 1 2 3\n");
  EXPECT_EQ(odd.triangle_count(), 1u);
}

// ---------------------------------------------------------------------------------------------
// Malformed files: each an InputError naming the file (and the line where there is one).
// ---------------------------------------------------------------------------------------------

struct BadCase {
  const char* name;
  std::string text;
  std::string where;    // expected InputError::where(); "?" = not checked
  std::string message;  // a fragment of InputError::expected()
};

TEST(LoadObj, EveryMalformedFileIsAnInputError) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::string binary;
  std::mt19937 rng(7);
  for (int i = 0; i < 4096; ++i) binary += static_cast<char>(rng() & 0xFF);
  const std::vector<BadCase> cases = {
      {"empty", "", "", "no triangles"},
      {"garbage", "hello world\nthis is not an OBJ file\n@@@ ### $$$\n", "", "no triangles"},
      {"binary", binary, "?", ""},  // whatever the bytes happen to say
      {"only_vertices", tri + "v 1 1 1\n", "", "no triangles"},
      {"only_lines", tri + "l 1 2 3\np 1\n", "", "no triangles"},
      {"missing_vertex", tri + "f 1 2 4\n", "line 4", "out of range"},
      {"missing_vertex_quad", tri + "f 1 2 3 9\n", "line 4", "out of range"},
      {"relative_out_of_range", tri + "f -1 -2 -4\n", "line 4", "out of range"},
      {"zero_index", tri + "f 0 1 2\n", "line 4", "out of range"},
      {"huge_index", tri + "f 1 2 99999999999999999999\n", "line 4", "out of range"},
      {"most_negative_index", tri + "f 1 2 -9223372036854775808\n", "line 4", "out of range"},
      {"missing_normal", tri + "f 1//1 2//1 3//1\n", "line 4", "normal index"},
      {"missing_texcoord", tri + "f 1/1 2/1 3/1\n", "line 4", "texcoord index"},
      {"letters_in_face", tri + "f a b c\n", "line 4", "integer"},
      {"bad_corner", tri + "f 1/ 2/ 3/\n", "line 4", "corner"},
      {"too_many_slashes", tri + "f 1/1/1/1 2 3\n", "line 4", "corner"},
      {"face_comment", tri + "f 1 2 3 # tinyobj rejects this\n", "line 4", "comment"},
      {"two_vertex_face", tri + "f 1 2\n", "line 4", "at least 3"},
      {"letters_in_vertex", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n", "line 2", "expected a number"},
      {"number_prefix", "v 0 0 0\nv 1.5x 0 0\nv 0 1 0\nf 1 2 3\n", "line 2", "expected a number"},
      {"short_vertex", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "line 2", "3 coordinates"},
      {"letters_in_normal", tri + "vn 0 0 up\nf 1//1 2//1 3//1\n", "line 4", "expected a number"},
      {"letters_in_texcoord", tri + "vt u v\nf 1/1 2/1 3/1\n", "line 4", "expected a number"},
      {"infinite_vertex", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "line 2", "non-finite"},
      {"float_overflow", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n", "line 2", "non-finite"},
      {"nan_vertex", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "line 2", "non-finite"},
      {"inf_vertex", "v 0 0 0\nv 0 0 -inf\nv 0 1 0\nf 1 2 3\n", "line 2", "non-finite"},
      // Beyond Embree's range (found by fuzz_mesh: a ray from such a mesh failed Embree's assertion).
      {"vertex_beyond_the_ray_tracer", "v 8 3333333333333333330 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1", "at most 1e18"},
      {"crlf_line_number", "v 0 0 0\r\nv 1 0 0\r\nf 1 2 3\r\n", "line 3", "out of range"},
      {"collinear", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n", "", "degenerate"},
      {"repeated_vertex", tri + "f 1 1 2\nf 3 3 3\n", "", "degenerate"},
  };
  TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir.file(std::string(c.name) + ".obj");
    write_text(path, c.text);
    try {
      load_mesh(path);
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), path);
      if (c.where != "?") {
        EXPECT_EQ(e.where(), c.where) << e.what();
      }
      EXPECT_NE(e.expected().find(c.message), std::string::npos) << e.what();
      EXPECT_FALSE(e.expected().empty());
    }
  }
}

TEST(LoadObj, RandomlyCorruptedFilesLoadOrThrowInputError) {
  // Byte-level corruptions of a valid file: whatever tinyobj would make of them, the loader
  // either returns a consistent mesh or an InputError (the sanitizer build checks the rest).
  const std::string good = cube_obj(true, true) + uv_sphere_obj({{0, 0, 0}, 1, 4, 6, true});
  const std::string alphabet = "0123456789 -+./\n\r\tfvnte#x\0";
  std::mt19937 rng(2024);
  TempDir dir;
  int loaded = 0, rejected = 0;
  for (int trial = 0; trial < (testing::sanitized() ? 200 : 1000); ++trial) {
    // A new name each time: rewriting one file in place makes ext4 flush on every truncate.
    const std::string path = dir.file("corrupt" + std::to_string(trial) + ".obj");
    std::string text = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(at, 1 + rng() % 8); break;
        default: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    write_text(path, text);
    try {
      const TriangleMesh mesh = load_mesh(path);
      ++loaded;
      ASSERT_GT(mesh.triangle_count(), 0u);
      for (const std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.positions.size());
      for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        ASSERT_TRUE(all_finite(mesh.positions[i]) && all_finite(mesh.tangents[i]));
        ASSERT_NEAR(length(mesh.normals[i]), 1.0, 1e-9);
      }
    } catch (const InputError& e) {
      ++rejected;
      ASSERT_EQ(e.file(), path);
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
}

TEST(LoadObj, MissingFileOrDirectoryIsAnInputError) {
  TempDir dir;
  const std::string missing = dir.file("no_such_mesh.obj");
  try {
    load_mesh(missing);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_mesh.obj"), std::string::npos);
  }
  EXPECT_THROW(load_mesh(dir.path().string()), InputError);
}

// ---------------------------------------------------------------------------------------------
// Intersection.
// ---------------------------------------------------------------------------------------------

TEST(MeshIntersect, CubeFacesGiveExactHits) {
  TempDir dir;
  const MeshIntersector cube(shared_text(dir, "cube.obj", cube_obj(true, true)));
  struct Probe {
    Vec3 origin, direction, position, normal;
  };
  const Probe probes[] = {
      {{0.2, 0.3, 5}, {0, 0, -1}, {0.2, 0.3, 0.5}, {0, 0, 1}},
      {{0.2, 0.3, -5}, {0, 0, 1}, {0.2, 0.3, -0.5}, {0, 0, -1}},
      {{5, -0.1, 0.4}, {-1, 0, 0}, {0.5, -0.1, 0.4}, {1, 0, 0}},
      {{-5, -0.1, 0.4}, {1, 0, 0}, {-0.5, -0.1, 0.4}, {-1, 0, 0}},
      {{0.1, 5, 0.1}, {0, -1, 0}, {0.1, 0.5, 0.1}, {0, 1, 0}},
      {{0.1, -5, 0.1}, {0, 1, 0}, {0.1, -0.5, 0.1}, {0, -1, 0}},
      {{0, 0, 5}, {0, 0, -1}, {0, 0, 0.5}, {0, 0, 1}},  // on the quad's diagonal (watertight)
  };
  for (const Probe& p : probes) {
    const auto hit = cube.intersect({p.origin, p.direction});
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 4.5, 1e-9);
    expect_near_vec(hit->position, p.position, 1e-9);
    expect_near_vec(hit->normal, p.normal, 1e-12);
    EXPECT_NEAR(dot(hit->tangent, hit->normal), 0, 1e-12);
    EXPECT_NEAR(dot(hit->bitangent, hit->normal), 0, 1e-12);
    EXPECT_GE(hit->u, -1e-6);
    EXPECT_LE(hit->u, 1 + 1e-6);
  }
  // +z face: u along +x, v along +y.
  const auto top = cube.intersect({{0.2, 0.3, 5}, {0, 0, -1}});
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->u, 0.7, 1e-6);
  EXPECT_NEAR(top->v, 0.8, 1e-6);
  expect_near_vec(top->tangent, {1, 0, 0}, 1e-9);
  expect_near_vec(top->bitangent, {0, 1, 0}, 1e-9);
  // From inside the normal still faces out; rays that miss miss.
  const auto inside = cube.intersect({{0, 0, 0}, {0, 0, 1}});
  ASSERT_TRUE(inside);
  EXPECT_NEAR(inside->t, 0.5, 1e-9);
  expect_near_vec(inside->normal, {0, 0, 1}, 1e-12);
  EXPECT_FALSE(cube.intersect({{0.7, 0, 5}, {0, 0, -1}}));
  EXPECT_FALSE(cube.intersect({{0, 0, 5}, {0, 0, 1}}));
  // t_min skips the front face.
  const auto back = cube.intersect({{0.2, 0.3, 5}, {0, 0, -1}}, 4.6);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->t, 5.5, 1e-9);
  expect_near_vec(back->normal, {0, 0, -1}, 1e-12);
}

TEST(MeshIntersect, KnownBarycentricsGiveTheInterpolatedUv) {
  TempDir dir;
  const MeshIntersector tri(shared_text(dir, "tri.obj",
                                        "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                        "vt 0.1 0.2\nvt 0.9 0.3\nvt 0.4 0.8\n"
                                        "f 1/1 2/2 3/3\n"));
  // Barycentrics (0.2, 0.3, 0.5) of the three corners.
  const auto hit = tri.intersect({{0.3, 0.5, 1}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.0, 1e-12);
  expect_near_vec(hit->position, {0.3, 0.5, 0}, 1e-12);
  expect_near_vec(hit->normal, {0, 0, 1}, 1e-12);
  EXPECT_NEAR(hit->u, 0.2 * 0.1 + 0.3 * 0.9 + 0.5 * 0.4, 1e-6);
  EXPECT_NEAR(hit->v, 0.2 * 0.2 + 0.3 * 0.3 + 0.5 * 0.8, 1e-6);
  // dP/du and dP/dv from the UV deltas: e1 = x, e2 = y, (du, dv) = (0.8, 0.1), (0.3, 0.6).
  expect_near_vec(hit->tangent, normalize(Vec3{0.6, -0.1, 0}), 1e-7);
  // The bitangent is n x t (orthogonal to t even for this skewed layout), on dP/dv's side.
  expect_near_vec(hit->bitangent, normalize(Vec3{0.1, 0.6, 0}), 1e-7);
  EXPECT_GT(dot(hit->bitangent, Vec3{-0.3, 0.8, 0}), 0);
  // Seen from behind: the normal stays as stored (not flipped towards the ray).
  const auto behind = tri.intersect({{0.3, 0.5, -1}, {0, 0, 1}});
  ASSERT_TRUE(behind);
  expect_near_vec(behind->normal, {0, 0, 1}, 1e-12);
}

TEST(MeshIntersect, InterpolatesFileNormals) {
  TempDir dir;
  const MeshIntersector quad(shared_text(dir, "quad.obj",
                                         "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                         "vn -0.6 0 0.8\nvn 0.6 0 0.8\n"
                                         "f 1//1 2//2 3//2 4//1\n"));
  const auto mid = quad.intersect({{0, 0.2, 3}, {0, 0, -1}});
  ASSERT_TRUE(mid);
  expect_near_vec(mid->normal, {0, 0, 1}, 1e-6);  // halfway between the two tilted normals
  const auto right = quad.intersect({{0.5, -0.3, 3}, {0, 0, -1}});
  ASSERT_TRUE(right);
  expect_near_vec(right->normal, normalize(Vec3{0.75 * 0.6 + 0.25 * -0.6, 0, 0.8}), 1e-6);
}

TEST(MeshIntersect, TessellatedSphereAgreesWithTheAnalyticSphere) {
  TempDir dir;
  for (const bool file_normals : {false, true}) {
    SCOPED_TRACE(file_normals ? "file normals" : "automatic normals");
    const UvSphere spec{{0.5, -1, 2}, 1.5, 32, 64, file_normals};
    const MeshIntersector mesh(shared_text(dir, "sphere.obj", uv_sphere_obj(spec)));
    EXPECT_EQ(mesh.mesh().automatic_normals, !file_normals);
    EXPECT_TRUE(mesh.mesh().automatic_uvs);
    const Sphere sphere{spec.center, spec.radius};
    // Inscribed polyhedron: the surface lies inside the sphere by at most the sagitta of a cell.
    const double cell = std::hypot(kPi / spec.n_lat, 2 * kPi / spec.n_lon);
    const double sag = spec.radius * (1 - std::cos(cell / 2));
    int checked_uv = 0;
    for (const Ray& ray : rays_at_sphere(sphere, 2000, 99)) {
      const auto exact = intersect(sphere, ray);
      const auto hit = mesh.intersect(ray);
      ASSERT_TRUE(exact);
      ASSERT_TRUE(hit);
      const double cos_incidence = -dot(ray.direction, exact->normal);
      EXPECT_GE(hit->t, exact->t - 1e-6);
      EXPECT_LE(hit->t, exact->t + 2 * sag / std::max(cos_incidence, 0.2));
      expect_near_vec(hit->position, ray.origin + ray.direction * hit->t, 1e-9);
      EXPECT_GT(length(hit->position - spec.center), spec.radius - sag - 1e-6);
      EXPECT_LE(length(hit->position - spec.center), spec.radius + 1e-6);
      EXPECT_GT(dot(hit->normal, exact->normal), std::cos(cell));
      EXPECT_NEAR(length(hit->normal), 1, 1e-12);
      EXPECT_NEAR(length(hit->tangent), 1, 1e-12);
      EXPECT_NEAR(dot(hit->tangent, hit->normal), 0, 1e-12);
      EXPECT_NEAR(dot(hit->bitangent, hit->normal), 0, 1e-12);
      // Away from the poles, where the mapping is singular, the automatic UVs and the tangent
      // frame match the analytic sphere's, including across the seam at -z.
      if (std::fabs(exact->normal.y) < 0.9) {
        EXPECT_LT(wrapped_du(hit->u, exact->u), 2e-3) << hit->u << " vs " << exact->u;
        EXPECT_NEAR(hit->v, exact->v, 2e-3);
        EXPECT_GT(dot(hit->tangent, exact->tangent), 0.995);
        EXPECT_GT(dot(hit->bitangent, exact->bitangent), 0.995);
        ++checked_uv;
      }
    }
    EXPECT_GT(checked_uv, 1000);
  }
}

TEST(MeshIntersect, AcrossTheSeamUvsAndTangentsStayContinuous) {
  TempDir dir;
  const UvSphere spec{{0, 0, 0}, 1, 32, 64, false};
  const MeshIntersector mesh(shared_text(dir, "sphere.obj", uv_sphere_obj(spec)));
  const Sphere sphere{};
  // Rays at the back (-z) of the sphere, straddling longitude pi where u wraps.
  for (int i = -20; i <= 20; ++i) {
    const double x = 0.005 * i;
    const Ray ray{{x, 0.1, -5}, {0, 0, 1}};
    const auto exact = intersect(sphere, ray);
    const auto hit = mesh.intersect(ray);
    ASSERT_TRUE(exact && hit);
    EXPECT_GE(hit->u, 0.0);
    EXPECT_LT(hit->u, 1.0);
    EXPECT_LT(wrapped_du(hit->u, exact->u), 1e-3) << x;
    EXPECT_GT(dot(hit->tangent, Vec3{-1, 0, 0}), 0.99) << x;
  }
}

TEST(MeshIntersect, ConcurrentCallsGiveTheSameResults) {
  TempDir dir;
  const UvSphere spec{{0, 0, 0}, 1, 24, 48, false};
  const MeshIntersector mesh(shared_text(dir, "sphere.obj", uv_sphere_obj(spec)));
  const std::vector<Ray> rays = rays_at_sphere(Sphere{}, testing::sanitized() ? 2000 : 20000, 5);
  std::vector<std::optional<SurfaceHit>> serial;
  for (const Ray& r : rays) serial.push_back(mesh.intersect(r));

  std::vector<std::optional<SurfaceHit>> a(rays.size()), b(rays.size());
  std::thread ta([&] {
    for (std::size_t i = 0; i < rays.size(); ++i) a[i] = mesh.intersect(rays[i]);
  });
  std::thread tb([&] {
    for (std::size_t i = rays.size(); i-- > 0;) b[i] = mesh.intersect(rays[i]);
  });
  ta.join();
  tb.join();
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_TRUE(serial[i]);
    for (const auto* other : {&a[i], &b[i]}) {
      ASSERT_TRUE(other->has_value());
      EXPECT_EQ((*other)->t, serial[i]->t);
      EXPECT_EQ((*other)->u, serial[i]->u);
      EXPECT_EQ((*other)->v, serial[i]->v);
      EXPECT_EQ((*other)->normal, serial[i]->normal);
      EXPECT_EQ((*other)->tangent, serial[i]->tangent);
    }
  }
}

TEST(MeshIntersect, RejectsNonFiniteRays) {
  TempDir dir;
  const MeshIntersector cube(shared_text(dir, "cube.obj", cube_obj(false, false)));
  EXPECT_FALSE(cube.intersect({{0, 0, 5}, {0, 0, 0}}));
  EXPECT_FALSE(cube.intersect({{0, 0, std::nan("")}, {0, 0, -1}}));
}

// Embree asserts that a ray's origin and direction lie within ±1.844e18: a camera that far away,
// or a direction that long, is traced from where the ray meets the mesh's box.
TEST(MeshIntersect, FarOriginsAndLongDirectionsHitAsNearOnes) {
  TempDir dir;
  const MeshIntersector cube(shared_text(dir, "cube.obj", cube_obj(true, true)));
  for (const double far : {5.0, 1e10, 1e19, 1e100}) {
    SCOPED_TRACE(far);
    const auto hit = cube.intersect({{0.2, 0.3, far}, {0, 0, -1}});
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, far - 0.5, 1e-9 * far);
    EXPECT_NEAR(hit->position.z, 0.5, far > 1e15 ? 1 : 1e-9);
    EXPECT_NEAR(hit->normal.z, 1, 1e-12);
  }
  const auto scaled = cube.intersect({{0.2, 0.3, 5}, {0, 0, -1e20}}, 0);
  ASSERT_TRUE(scaled);
  EXPECT_NEAR(scaled->t, 4.5e-20, 1e-29);  // t in units of the given direction
  EXPECT_FALSE(cube.intersect({{5, 5, 1e19}, {0, 0, -1}}));  // passes beside the box
  EXPECT_FALSE(cube.intersect({{0.2, 0.3, 5}, {0, 0, 1}}));  // points away
}

}  // namespace
}  // namespace inkmat

#pragma once
// Built-in triangle meshes, so that a scene (and the gallery's Fig. 15 page) can show shape on
// a mesh without an OBJ file: `"object": {"mesh": {"builtin": NAME}}` (docs/SCENE.md).
//
//   torus  ring of major radius 0.7 and tube radius 0.3, axis tilted towards the camera
//   vase   closed solid of revolution about +y with a belly, a waist and a lip
//   knot   (2,3) torus knot: a tube of radius 0.16 along a trefoil
//
// Each is generated from its parametric surface: positions, outward unit normals and tangents
// from the analytic partial derivatives, and UVs laid out so that one unit of u spans 2 pi scene
// units and one of v spans pi, the same texel density as the unit sphere's equator (geometry.h),
// so a material looks the same size on every built-in object. Every mesh fits the unit sphere's
// bounding box (extent within [-1, 1]) and is deterministic.
#include <string>
#include <vector>

#include <inkmat/scene/mesh.h>

namespace inkmat {

std::vector<std::string> builtin_mesh_names();
/// Throws std::invalid_argument for an unknown name (the scene reader names the JSON path).
TriangleMesh make_builtin_mesh(const std::string& name);

}  // namespace inkmat

// Reads a model file (OBJ, glTF, PLY, STL, FBX, ...) and writes its G-buffer: every map of
// paper §4.1 as NAME.exr and NAME.png, framed and lit by the built-in studio.
//
//   mesh_gbuffer MODEL OUT_FOLDER [RESOLUTION]
#include <cstdio>
#include <cstdlib>

#include <inkmat/inkmat.h>

namespace im = inkmat::api;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MODEL OUT_FOLDER [RESOLUTION]\n", argv[0]);
    return 1;
  }
  try {
    im::SceneSpec spec;  // the scene as structs: the same rules as a scene file
    spec.mesh = argv[1];
    spec.camera.eye = {1.5, 1.0, 4.0};
    spec.camera.perspective = true;
    spec.camera.frame = true;
    spec.camera.width = spec.camera.height = argc > 3 ? std::atoi(argv[3]) : 256;
    spec.material.preset = "smooth-plastic";
    spec.lights = {im::LightSpec{im::LightSpec::Type::studio}};
    const im::GBuffer gbuffer = im::render(im::Scene::from_spec(spec));
    gbuffer.write(argv[2]);
    const im::Image mask = gbuffer.map("mask");
    std::size_t covered = 0;
    for (int y = 0; y < mask.height(); ++y)
      for (int x = 0; x < mask.width(); ++x) covered += mask.at(x, y) > 0.5f;
    std::printf("%dx%d, %zu buffers, the object covers %.1f%% of the view\n", gbuffer.width(), gbuffer.height(),
                gbuffer.names().size(), 100.0 * static_cast<double>(covered) / (mask.width() * mask.height()));
  } catch (const im::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}

// Draws a scene given as a string: a brushed-metal sphere under the built-in sky, hatched.
//
//   draw_scene_string OUT.svg [OUT.png]
//
// A bad scene (try changing "brushed-metal" to "brushed-metl") is reported as the CLI reports
// it, with the JSON path, and the program exits with code 2.
#include <cstdio>

#include <inkmat/inkmat.h>

namespace im = inkmat::api;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT.svg [OUT.png]\n", argv[0]);
    return 1;
  }
  const char* scene_text = R"({
    "camera": {"resolution": [384, 384]},
    "object": {"sphere": {}},
    "material": {"preset": "brushed-metal"},
    "lights": [{"type": "environment", "builtin": "sky"}]
  })";
  try {
    const im::Scene scene = im::Scene::from_json(scene_text);
    const im::GBuffer gbuffer = im::render(scene);
    const im::Abstraction abstraction = im::analyze(gbuffer);
    std::printf("inkmat %s: specular sharpness %.2f, contrast %.3f\n", im::version().c_str(),
                abstraction.specular_sharpness(), abstraction.specular_contrast());
    const im::Drawing drawing = im::draw(abstraction, R"({"marks": "hatch"})", 7);
    std::size_t strokes = 0, dots = 0;
    for (const im::Drawing::Layer& layer : drawing.layers()) strokes += layer.strokes.size(), dots += layer.dots.size();
    std::printf("%zu strokes, %zu dots\n", strokes, dots);
    drawing.write_svg(argv[1]);
    if (argc > 2) drawing.write_png(argv[2]);
  } catch (const im::Error& e) {
    std::fprintf(stderr, "error: %s\n  (file '%s', at '%s')\n", e.what(), e.file().c_str(), e.json_path().c_str());
    return 2;
  }
  return 0;
}

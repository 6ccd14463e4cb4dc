#include <inkmat/scene/scene.h>

namespace inkmat {

std::string default_scene_json() {
  return R"json({
  "camera": {"projection": "orthographic", "extent": 2.3, "eye": [0, 0, 5], "target": [0, 0, 0],
             "up": [0, 1, 0], "resolution": [512, 512]},
  "object": {"sphere": {"center": [0, 0, 0], "radius": 1}},
  "material": {"preset": "glossy-bumps"},
  "lights": [{"type": "environment", "builtin": "sky", "intensity": 1.0}],
  "render": {"exposure": "auto", "supersample": 2},
  "seed": 1
}
)json";
}

Scene default_scene() { return load_scene_json(default_scene_json(), "<built-in default scene>", ""); }

}  // namespace inkmat

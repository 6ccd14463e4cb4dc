// The Python module `inkmat._inkmat` (python/README.md): the public C++ API
// (include/inkmat/inkmat.h) and nothing else, as Python classes; python/inkmat/__init__.py
// re-exports it as `inkmat` and defines the exception classes the translator below raises.
//
// Images are not copied: a map is a read-only NumPy view of the api::Image's planar float32
// pixels, whose base (a capsule holding a copy of the Image, which shares ownership of the
// pixels) keeps them alive. The drawing's polylines are read-only views in the same way.
// Every long call (loading a scene, render, analyze, draw, the writers) releases the GIL
// around the C++ call only, never while Python objects are touched.
#include <inkmat/inkmat.h>

#include <malloc.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

namespace py = pybind11;
namespace api = inkmat::api;
namespace fs = std::filesystem;

namespace {

using Point = std::array<double, 2>;
using Points = std::vector<Point>;
static_assert(sizeof(Point) == 2 * sizeof(double), "a point is two contiguous doubles");

using release_gil = py::call_guard<py::gil_scoped_release>;

// --- errors ------------------------------------------------------------------------------------

/// The Python classes inkmat.Error, inkmat.InputError, inkmat.BudgetError (python/inkmat/__init__.py
/// defines them and hands them over with _register_errors). Owned references, kept for the
/// life of the process (an exception translator may run until the interpreter is gone).
struct ErrorClasses {
  PyObject* error = nullptr;
  PyObject* input = nullptr;
  PyObject* budget = nullptr;
};
ErrorClasses& error_classes() {
  static ErrorClasses classes;
  return classes;
}

/// A str from bytes that may not be UTF-8 (a file name): undecodable bytes as surrogates, as
/// os.fsdecode does.
py::str lenient_str(const std::string& s) {
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "surrogateescape");
  if (o == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

/// Raises `e` as an instance of `cls` (cls(what, file, json_path, message)); a plain ValueError
/// where the classes are not registered or the instance cannot be made.
void raise_error(PyObject* cls, const api::Error& e) {
  if (cls != nullptr) {
    try {
      py::object instance = py::reinterpret_borrow<py::object>(cls)(lenient_str(e.what()), lenient_str(e.file()),
                                                                    lenient_str(e.json_path()), lenient_str(e.message()));
      PyErr_SetObject(cls, instance.ptr());
      return;
    } catch (py::error_already_set&) {
      // fall through to the plain ValueError (the failure's own error is dropped with it)
    }
  }
  PyErr_SetString(PyExc_ValueError, e.what());
}

void translate_errors(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const api::BudgetError& e) {
    raise_error(error_classes().budget, e);
  } catch (const api::InputError& e) {
    raise_error(error_classes().input, e);
  } catch (const api::Error& e) {
    raise_error(error_classes().error, e);
  }
}

void register_errors(py::object error, py::object input, py::object budget) {
  for (const py::object* cls : {&error, &input, &budget})
    if (!PyType_Check(cls->ptr()) || !PyType_IsSubtype(reinterpret_cast<PyTypeObject*>(cls->ptr()),
                                                        reinterpret_cast<PyTypeObject*>(PyExc_Exception)))
      throw py::type_error("_register_errors expects three exception classes");
  ErrorClasses& c = error_classes();
  c.error = error.release().ptr();  // kept: see ErrorClasses
  c.input = input.release().ptr();
  c.budget = budget.release().ptr();
}

// --- JSON <-> Python ---------------------------------------------------------------------------

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

/// JSON text for a dict (json.dumps, NaN and infinities refused) or a str passed as it is.
std::string json_text(const py::object& value, const char* what) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (!py::isinstance<py::dict>(value))
    throw py::type_error(std::string(what) + " must be a dict, a JSON string or None, not " +
                         py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
  return py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false).cast<std::string>();
}

// --- arrays ------------------------------------------------------------------------------------

void make_read_only(py::array& a) { a.attr("setflags")(py::arg("write") = false); }

/// A read-only float32 view of `image`: (height, width) for one channel, (height, width,
/// channels) for several, strides (width*4, 4, height*width*4) over the planar pixels; its base
/// owns a copy of the Image, which keeps the pixels alive. An empty image gives a (0, 0) array.
py::array image_array(const api::Image& image) {
  const py::ssize_t w = image.width(), h = image.height(), c = image.channels();
  const py::ssize_t f = static_cast<py::ssize_t>(sizeof(float));
  py::array out;
  if (image.empty()) {
    out = py::array_t<float>(std::vector<py::ssize_t>{0, 0});
  } else {
    auto keep = std::make_unique<api::Image>(image);
    py::capsule owner(keep.get(), [](void* p) { delete static_cast<api::Image*>(p); });
    keep.release();  // the capsule owns it now
    if (c == 1)
      out = py::array_t<float>({h, w}, {w * f, f}, image.data(), owner);
    else
      out = py::array_t<float>({h, w, c}, {w * f, f, h * w * f}, image.data(), owner);
  }
  make_read_only(out);
  return out;
}

template <typename Maps>
py::dict maps_dict(const Maps& source) {
  py::dict maps;
  for (const std::string& name : source.names()) maps[py::str(name)] = image_array(source.map(name));
  return maps;
}

/// A (k, 2) float64 array of its own (a copy of `points`).
py::array points_copy(const Points& points) {
  py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(points.size()), 2});
  if (!points.empty()) std::memcpy(out.mutable_data(), points.data(), points.size() * sizeof(Point));
  return out;
}

/// A read-only (k, 2) float64 view of `points`, which `owner` keeps alive.
py::array points_view(const Points& points, const py::handle& owner) {
  py::array out;
  if (points.empty())
    out = py::array_t<double>(std::vector<py::ssize_t>{0, 2});
  else
    out = py::array_t<double>({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}}, points.front().data(), owner);
  make_read_only(out);
  return out;
}

/// A capsule holding a copy of the drawing (its contents are shared): the base of the views.
py::capsule drawing_owner(const api::Drawing& d) {
  auto keep = std::make_unique<api::Drawing>(d);
  py::capsule owner(keep.get(), [](void* p) { delete static_cast<api::Drawing*>(p); });
  keep.release();
  return owner;
}

py::list stroke_views(const std::vector<Points>& strokes, const py::capsule& owner) {
  py::list out;
  for (const Points& s : strokes) out.append(points_view(s, owner));
  return out;
}

/// One layer of a drawing, as Python sees it.
struct LayerRef {
  api::Drawing drawing;
  std::size_t index = 0;
  const api::Drawing::Layer& layer() const { return drawing.layers().at(index); }
};

// --- stage wrappers ----------------------------------------------------------------------------

api::GBuffer render_scene(const api::Scene& scene, int supersample) {
  if (supersample < 0 || supersample > 16)
    throw api::InputError("", "supersample", "expected 0 (the scene's setting) or 1..16 samples a side, found " +
                                                 std::to_string(supersample));
  api::RenderOptions options;
  options.supersample = supersample;
  py::gil_scoped_release unlocked;
  return api::render(scene, options);
}

api::Drawing draw_abstraction(const api::Abstraction& abstraction, const py::object& style,
                              std::optional<std::uint64_t> seed) {
  const std::string text = json_text(style, "style");
  py::gil_scoped_release unlocked;
  return api::draw(abstraction, text, seed);
}

/// The abstraction's to_json(), parsed once per Python object (kept in its __dict__).
py::dict abstraction_json(const py::object& self) {
  py::dict attributes = self.attr("__dict__");
  if (!attributes.contains("_json_cache")) {
    std::string text;
    {
      const api::Abstraction& a = self.cast<const api::Abstraction&>();
      py::gil_scoped_release unlocked;
      text = a.to_json();
    }
    attributes["_json_cache"] = json_loads(text);
  }
  return attributes["_json_cache"];
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

PYBIND11_MODULE(_inkmat, m) {
  // As the CLI (apps/inkmat/main.cpp): the pipeline allocates and frees many image-sized
  // buffers, which glibc would hand back to the kernel and fault in again, zeroed, for the
  // next (about 0.1 s of a 1024² drawing). Kept for reuse, they cost no peak memory.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  m.doc() = R"doc(inkmat's C++ extension: pen-and-ink drawings of physically described materials.

Import the package `inkmat`, which re-exports everything here. The pipeline, one call a stage:

    scene = inkmat.Scene.from_file("scene.json")   # or from_json, from_dict, default_scene()
    gbuffer = scene.render()                        # the maps of paper §4.1 (float32 arrays)
    abstraction = inkmat.analyze(gbuffer)           # tone, gloss and texture (§4)
    drawing = inkmat.draw(abstraction, {"marks": "hatch"})   # strokes and dots (§5)
    drawing.to_svg("out.svg")

Maps are read-only NumPy views of the C++ images (no copy). Errors of the input raise
inkmat.InputError (or inkmat.BudgetError), which carry .file, .json_path and .message. The
long calls release the GIL.)doc";

  // The classes and functions say they are inkmat's (inkmat.Scene, as the package exports them),
  // not inkmat._inkmat's: pybind11 takes their __module__ from the module's __name__.
  m.attr("__name__") = "inkmat";

  py::register_exception_translator(&translate_errors);
  m.def("_register_errors", &register_errors, py::arg("error"), py::arg("input_error"), py::arg("budget_error"),
        "Internal: the exception classes (inkmat.Error, inkmat.InputError, inkmat.BudgetError) that C++ errors are "
        "raised as. Called once by the package's __init__.");

  m.def("version", &api::version, "The library's version, \"MAJOR.MINOR.PATCH\" (the CLI's `inkmat --version`).");
  m.def("material_names", &api::material_names,
        "The built-in materials' names (a list of str), in `inkmat materials` order; a scene's "
        "material.preset takes one.");
  m.def("set_memory_budget", &api::set_memory_budget, py::arg("bytes"),
        "Sets the most memory one job (a render, an analysis, a drawing) may take, in bytes (1 to 2**62; "
        "default 4 GiB, the CLI's --max-memory). A job estimated to need more raises inkmat.BudgetError "
        "before it starts. Process-wide.");
  m.def("set_helper_folder", [](const fs::path& folder) { api::set_helper_folder(folder.string()); }, py::arg("folder"),
        "Sets the folder searched first for the helper files (the image codec module and the model reader "
        "program). Not needed normally: they are found beside this extension.");

  // The classes first, so that every signature names them (inkmat.GBuffer, not a C++ type).
  py::class_<api::Scene> scene_class(m, "Scene", R"doc(A scene: the object, its material, the lights and the view (docs/SCENE.md).

Make one with Scene.from_file, Scene.from_json, Scene.from_dict or inkmat.default_scene(). A
Scene is an immutable value: with_resolution returns a new one.)doc");
  py::class_<api::GBuffer> gbuffer_class(m, "GBuffer", R"doc(The G-buffer and the maps of paper §4.1: what scene.render() returns.

Each map is a read-only float32 NumPy array sharing the C++ image's memory (no copy): shape
(height, width) for a one-channel map ("mask", "depth", "tone", "specular_textured",
"specular_untextured", "material_id"), (height, width, channels) for the others ("normal_*": X,
Y, Z; "uv": U, V; "photoreal": R, G, B), rows from the top. The array keeps the pixels alive
on its own. Tone maps are in linear units of the one shared exposure.)doc");
  py::class_<api::Abstraction> abstraction_class(m, "Abstraction", py::dynamic_attr(),
                               R"doc(The material abstraction of paper §4: tone, gloss and texture.

The scalar parameters are attributes (those of the first material, part 0). So is every
top-level key of to_json() (abstraction.json), e.g. a.gloss, a.texture, a.inputs,
a.parameters, a.images: fresh Python values (dict, list, float, str) parsed from the JSON.
The maps are read-only float32 arrays as for GBuffer: "tone", "specular_textured",
"specular_untextured", "intensity", "mask" (height, width); "normal" (height, width, 3); "uv"
(height, width, 2); and "material_id" for several materials. "intensity" (the texture's
intensity, §4.3) is an empty (0, 0) array for a material without a texture.)doc");
  py::class_<LayerRef> layer_class(m, "Layer", R"doc(One layer of a drawing (one pen): its id and its marks, in plotting order.

Coordinates are drawing pixels: (0, 0) the top-left corner, x right, y down.)doc");
  py::class_<api::Drawing> drawing_class(m, "Drawing", R"doc(A pen-and-ink drawing (paper §5): what inkmat.draw returns.

Coordinates are pixels of the view: (0, 0) the top-left corner, x right, y down; the marks
are in plotting order, layer by layer. The arrays are read-only.)doc");

  // --- Scene -----------------------------------------------------------------------------------
  scene_class
      .def_static("from_file", [](const fs::path& path) { return api::Scene::from_file(path.string()); }, py::arg("path"),
                  release_gil(),
                  "Loads a scene file (JSON, docs/SCENE.md); the files it names (models, images) are resolved against "
                  "its folder. Raises inkmat.InputError naming the file and the JSON path at fault.")
      .def_static("from_json", &api::Scene::from_json, py::arg("json"), py::arg("base_dir") = "",
                  py::arg("name") = "<string>", release_gil(),
                  "A scene from JSON text. Files it names are resolved against base_dir (\"\" = the current folder); "
                  "`name` stands for the file in error messages (inkmat.Error.file).")
      .def_static(
          "from_dict",
          [](const py::dict& d, const std::string& base_dir, const std::string& name) {
            const std::string text = json_text(d, "the scene");
            py::gil_scoped_release unlocked;
            return api::Scene::from_json(text, base_dir, name);
          },
          py::arg("scene"), py::arg("base_dir") = "", py::arg("name") = "<dict>",
          "A scene from a dict of the JSON document's form: json.dumps(scene), then Scene.from_json(text, base_dir, "
          "name). NaN and infinities are refused (ValueError).")
      .def_static("default_scene", &api::Scene::default_scene, release_gil(),
                  "The built-in default scene (`inkmat default-scene` prints it): a glossy bumpy sphere under the "
                  "built-in sky, 512 x 512 pixels.")
      .def_property_readonly("width", &api::Scene::width, "The view's width in pixels (int).")
      .def_property_readonly("height", &api::Scene::height, "The view's height in pixels (int).")
      .def("with_resolution", &api::Scene::with_resolution, py::arg("width"), py::arg("height"),
           "The same scene at another view size, width x height pixels (1..8192 a side; inkmat.InputError "
           "otherwise). The scene itself is unchanged.")
      .def_property_readonly("part_count", &api::Scene::part_count,
                             "The number of materials of the object (int): 1, or a model file's parts.")
      .def("part_name", &api::Scene::part_name, py::arg("k"),
           "The name (str) of part k, 0 <= k < part_count (inkmat.InputError otherwise).")
      .def_property_readonly(
          "style", [](const api::Scene& s) { return py::dict(json_loads(s.style_json())); },
          "The scene's `style` section as a dict (a fresh copy): draw() starts from it for this scene's "
          "abstraction. Empty where the scene has none (the defaults).")
      .def("render", &render_scene, py::arg("supersample") = 0,
           "Renders the G-buffer (paper §4.1), returning an inkmat.GBuffer. supersample: k for k x k photoreal "
           "samples per pixel (1..16), 0 = the scene's setting (render.supersample). Releases the GIL.")
      .def("__repr__", [](const api::Scene& s) {
        return "<inkmat.Scene " + size_text(s.width(), s.height()) + ", " + std::to_string(s.part_count()) +
               (s.part_count() == 1 ? " part>" : " parts>");
      },
      "The view's size and the number of parts.");
  m.def("default_scene", &api::Scene::default_scene, release_gil(),
        "The built-in default scene (inkmat.Scene; `inkmat default-scene` prints it), 512 x 512 pixels.");

  // --- GBuffer ---------------------------------------------------------------------------------
  gbuffer_class
      .def_property_readonly("width", &api::GBuffer::width, "The width in pixels (int).")
      .def_property_readonly("height", &api::GBuffer::height, "The height in pixels (int).")
      .def_property_readonly("exposure", &api::GBuffer::exposure,
                             "The one exposure (float, a scale on radiance) every tone map shares.")
      .def_property_readonly("names", &api::GBuffer::names,
                             "The maps' names (list of str), the file names of `inkmat gbuffer`.")
      .def_property_readonly("maps", &maps_dict<api::GBuffer>,
                             "Every map: a dict name -> read-only float32 array (views, no copy).")
      .def("map", [](const api::GBuffer& g, const std::string& name) { return image_array(g.map(name)); },
           py::arg("name"),
           "One map as a read-only float32 array (height, width) or (height, width, channels), a view (no "
           "copy). inkmat.InputError for an unknown name (its json_path is the name).")
      .def("__getitem__", [](const api::GBuffer& g, const std::string& name) { return image_array(g.map(name)); },
           py::arg("name"), "gbuffer[name] is gbuffer.map(name).")
      .def("__contains__",
           [](const api::GBuffer& g, const std::string& name) {
             for (const std::string& n : g.names())
               if (n == name) return true;
             return false;
           },
           py::arg("name"), "Whether a map of that name exists.")
      .def("write", [](const api::GBuffer& g, const fs::path& folder) { g.write(folder.string()); }, py::arg("folder"),
           release_gil(),
           "Writes NAME.exr (32-bit float, exact) and NAME.png of every map into `folder`, as "
           "`inkmat gbuffer --out` does. Releases the GIL.")
      .def_property_readonly("scene", &api::GBuffer::scene, "The inkmat.Scene it was rendered from.")
      .def("__repr__", [](const api::GBuffer& g) {
        return "<inkmat.GBuffer " + size_text(g.width(), g.height()) + ", " + std::to_string(g.names().size()) + " maps>";
      },
      "The size and the number of maps.");
  m.def("render", &render_scene, py::arg("scene"), py::arg("supersample") = 0,
        "Renders a scene's G-buffer (paper §4.1): scene.render(supersample). Returns an inkmat.GBuffer. "
        "Releases the GIL.");

  // --- Abstraction -----------------------------------------------------------------------------
  abstraction_class
      .def_property_readonly("exposure", &api::Abstraction::exposure, "The exposure the tone maps share (float).")
      .def_property_readonly("specular_contrast", &api::Abstraction::specular_contrast,
                             "The specular contrast of §4.2 (float, dimensionless).")
      .def_property_readonly("specular_sharpness", &api::Abstraction::specular_sharpness,
                             "The specular sharpness of §4.2 (float): the spherical-harmonic band that holds the "
                             "highlight's energy; higher is sharper.")
      .def_property_readonly("roughness_px", &api::Abstraction::roughness_px,
                             "The surface roughness of §4.3 in material-texture pixels (float), None for a flat "
                             "normal map.")
      .def_property_readonly("dominant_orientations_rad", &api::Abstraction::dominant_orientations_rad,
                             "The dominant texture orientations of §4.3, in radians (list of float; empty if none).")
      .def_property_readonly(
          "feature_lines",
          [](const api::Abstraction& a) {
            py::list out;
            for (const Points& line : a.feature_lines()) out.append(points_copy(line));
            return out;
          },
          "The feature lines of §4.3: a list of (k, 2) float64 arrays, each a polyline of (x, y) "
          "material-texture pixels.")
      .def_property_readonly("part_count", &api::Abstraction::part_count,
                             "The number of materials (int); the others' parameters are in "
                             "to_dict()[\"further_materials\"].")
      .def("to_json", &api::Abstraction::to_json, release_gil(),
           "Every parameter as JSON text (str), as `inkmat analyze` writes abstraction.json (images by file name).")
      .def(
          "to_dict", [](const api::Abstraction& a) { return py::dict(json_loads(a.to_json())); },
          "to_json() parsed: a fresh dict.")
      .def_property_readonly("names", &api::Abstraction::names, "The maps' names (list of str).")
      .def_property_readonly("maps", &maps_dict<api::Abstraction>,
                             "Every map: a dict name -> read-only float32 array (views, no copy).")
      .def("map", [](const api::Abstraction& a, const std::string& name) { return image_array(a.map(name)); },
           py::arg("name"),
           "One map as a read-only float32 array (a view, no copy). inkmat.InputError for an unknown name.")
      .def("__getitem__", [](const api::Abstraction& a, const std::string& name) { return image_array(a.map(name)); },
           py::arg("name"), "abstraction[name] is abstraction.map(name).")
      .def("__contains__",
           [](const api::Abstraction& a, const std::string& name) {
             for (const std::string& n : a.names())
               if (n == name) return true;
             return false;
           },
           py::arg("name"), "Whether a map of that name exists.")
      .def("save", [](const api::Abstraction& a, const fs::path& folder) { a.save(folder.string()); }, py::arg("folder"),
           release_gil(),
           "Writes abstraction.json and its EXR maps into `folder` (what `inkmat draw` and Abstraction.load read). "
           "Releases the GIL.")
      .def_static("load", [](const fs::path& path) { return api::Abstraction::load(path.string()); }, py::arg("path"),
                  release_gil(),
                  "Reads what save() (or `inkmat analyze`) wrote: the folder or its abstraction.json. Drawn with the "
                  "default style (the scene is not kept).")
      .def(
          "__getattr__",
          [](const py::object& self, const std::string& name) -> py::object {
            if (name.empty() || name[0] == '_')  // no dunder or private lookups through the JSON
              throw py::attribute_error("'inkmat.Abstraction' object has no attribute '" + name + "'");
            py::dict j = abstraction_json(self);
            if (!j.contains(name))
              throw py::attribute_error("'inkmat.Abstraction' object has no attribute '" + name +
                                        "' (nor has its to_json())");
            return py::module_::import("copy").attr("deepcopy")(j[py::str(name)]);
          },
          py::arg("name"),
          "A top-level key of to_json() as an attribute (a fresh copy): a.gloss, a.texture, a.inputs, "
          "a.parameters, ...")
      .def(
          "__dir__",
          [](const py::object& self) {
            py::list names = py::module_::import("builtins").attr("object").attr("__dir__")(self);
            for (const auto& item : abstraction_json(self)) names.append(item.first);
            return names;
          },
          "The attributes, with to_json()'s top-level keys.")
      .def("__repr__", [](const api::Abstraction& a) {
        const api::Image tone = a.map("tone");
        return "<inkmat.Abstraction " + size_text(tone.width(), tone.height()) +
               ", specular_sharpness=" + py::repr(py::float_(a.specular_sharpness())).cast<std::string>() + ">";
      },
      "The size of the maps and the specular sharpness.");
  m.def(
      "analyze", [](const api::GBuffer& g) { return api::analyze(g); }, py::arg("gbuffer"), release_gil(),
      "Extracts the material abstraction of paper §4 (tone, gloss, texture) from a G-buffer: an "
      "inkmat.Abstraction, as `inkmat analyze` does. Releases the GIL.");

  // --- Drawing ---------------------------------------------------------------------------------
  layer_class
      .def_property_readonly("id", [](const LayerRef& l) { return l.layer().id; },
                             "The layer's id (str): \"contour\", \"texture\", \"tone\" or \"highlight\".")
      .def_property_readonly(
          "strokes", [](const LayerRef& l) { return stroke_views(l.layer().strokes, drawing_owner(l.drawing)); },
          "The polylines of the pen's width: a list of read-only (k, 2) float64 arrays of (x, y) pixels (views).")
      .def_property_readonly(
          "dots", [](const LayerRef& l) { return points_view(l.layer().dots, drawing_owner(l.drawing)); },
          "The round marks of the pen's width: a read-only (n, 2) float64 array of (x, y) pixels (a view).")
      .def("__repr__", [](const LayerRef& l) {
        return "<inkmat.Layer '" + l.layer().id + "', " + std::to_string(l.layer().strokes.size()) + " strokes, " +
               std::to_string(l.layer().dots.size()) + " dots>";
      },
      "The id and the number of strokes and dots.");

  drawing_class
      .def_property_readonly("width", &api::Drawing::width, "The drawing's width in pixels (int).")
      .def_property_readonly("height", &api::Drawing::height, "The drawing's height in pixels (int).")
      .def_property_readonly("pen_width_px", &api::Drawing::pen_width_px, "The pen's width in drawing pixels (float).")
      .def_property_readonly(
          "layers",
          [](const api::Drawing& d) {
            py::list out;
            for (std::size_t k = 0; k < d.layers().size(); ++k) out.append(py::cast(LayerRef{d, k}));
            return out;
          },
          "The layers (list of inkmat.Layer, with .id, .strokes, .dots), in plotting order.")
      .def_property_readonly(
          "strokes",
          [](const api::Drawing& d) {
            const py::capsule owner = drawing_owner(d);
            py::list out;
            for (const api::Drawing::Layer& layer : d.layers())
              for (const Points& s : layer.strokes) out.append(points_view(s, owner));
            return out;
          },
          "Every polyline of every layer, in order: a list of read-only (k, 2) float64 arrays of (x, y) pixels "
          "(views, no copy).")
      .def_property_readonly(
          "dots",
          [](const api::Drawing& d) {
            std::size_t n = 0;
            for (const api::Drawing::Layer& layer : d.layers()) n += layer.dots.size();
            py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), 2});
            double* p = out.mutable_data();
            for (const api::Drawing::Layer& layer : d.layers()) {
              if (layer.dots.empty()) continue;
              std::memcpy(p, layer.dots.data(), layer.dots.size() * sizeof(Point));
              p += 2 * layer.dots.size();
            }
            py::array result = std::move(out);
            make_read_only(result);
            return result;
          },
          "Every dot (stipple) of every layer, in order: a read-only (n, 2) float64 array of (x, y) pixels (a copy "
          "joining the layers).")
      .def_property_readonly(
          "stats",
          [](const api::Drawing& d) {
            std::string text;
            {
              py::gil_scoped_release unlocked;  // plans the plot: long for a large drawing
              text = d.stats_json();
            }
            return py::dict(json_loads(text));
          },
          "The engine's report as a dict (marks placed and drawn, plot time ...), as `inkmat render` writes it "
          "beside the SVG.")
      .def_property_readonly(
          "style", [](const api::Drawing& d) { return py::dict(json_loads(d.style_json())); },
          "The style it was drawn with, every key, as a dict.")
      .def_property_readonly("svg", py::cpp_function(&api::Drawing::svg, release_gil()),
                             "The drawing as SVG text (str), what to_svg writes.")
      .def("to_svg", [](const api::Drawing& d, const fs::path& path) { d.write_svg(path.string()); }, py::arg("path"),
           release_gil(), "Writes the SVG (one Inkscape layer per mark kind); the file appears whole or not at all.")
      .def("to_pdf", [](const api::Drawing& d, const fs::path& path) { d.write_pdf(path.string()); }, py::arg("path"),
           release_gil(), "Writes a PDF, the page in millimetres; the file appears whole or not at all.")
      .def("to_png", [](const api::Drawing& d, const fs::path& path, double dpi) { d.write_png(path.string(), dpi); },
           py::arg("path"), py::arg("dpi") = 0.0, release_gil(),
           "Writes a PNG, black ink on white: dpi 0 = one pixel per drawing pixel, else dots per inch of the page. "
           "The file appears whole or not at all.")
      .def("__repr__", [](const api::Drawing& d) {
        std::size_t strokes = 0, dots = 0;
        for (const api::Drawing::Layer& layer : d.layers()) strokes += layer.strokes.size(), dots += layer.dots.size();
        return "<inkmat.Drawing " + size_text(d.width(), d.height()) + ", " + std::to_string(strokes) + " strokes, " +
               std::to_string(dots) + " dots>";
      },
      "The size and the number of strokes and dots.");
  m.def("draw", &draw_abstraction, py::arg("abstraction"), py::arg("style") = py::none(), py::arg("seed") = py::none(),
        "Draws an abstraction in pen and ink (paper §5): an inkmat.Drawing. style: a dict (or JSON text) of the "
        "scene file's `style` section, e.g. {\"marks\": \"hatch\"}, merged over the style of the abstraction's "
        "scene (the defaults for one loaded from disk); None = that style. seed: an int >= 0 that replaces the "
        "style's seed, None = keep it. Releases the GIL.");
  m.attr("__name__") = "inkmat._inkmat";  // its own name again, for the import system
}

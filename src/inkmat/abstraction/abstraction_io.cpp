// Saving and loading the Abstraction: DIR/abstraction.json + 32-bit float EXR images.
// Doubles go through JSON with the shortest representation that reads back to the same bits
// (nlohmann-json), floats through EXR unchanged, so load(save(a)) == a exactly.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/abstraction/gloss.h>
#include <inkmat/core/budget.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>

namespace inkmat {

namespace {

constexpr const char* kFormat = "inkmat-abstraction";
constexpr int kVersion = 1;

// The images, by file stem, in a fixed order.
struct ImageSlot {
  const char* name;
  Image Abstraction::*member;
  int channels;  // expected channel count (0 = any)
};
// The largest view (render's --resolution) and map side a saved abstraction may claim.
constexpr int kMaxViewSidePx = 8192, kMaxMapSidePx = 1 << 16;

constexpr ImageSlot kImages[] = {
    {"tone", &Abstraction::tone, 1},
    {"specular_textured", &Abstraction::specular_textured, 1},
    {"specular_untextured", &Abstraction::specular_untextured, 1},
    {"intensity", &Abstraction::intensity, 1},
    {"mask", &Abstraction::mask, 1},
    {"normal", &Abstraction::normal, 3},
    {"uv", &Abstraction::uv, 2},
    {"material_id", &Abstraction::material_id, 1},
};

nlohmann::json parameters_json(const AnalysisParameters& p) {
  return {{"sharpness_energy_fraction", p.sharpness.energy_fraction},
          {"sharpness_distribution", to_string(p.sharpness.distribution)},
          {"sharpness_truncation_tolerance", p.sharpness.truncation_tolerance},
          {"sharpness_band_cap", p.sharpness.band_cap},
          {"orientation_bins", p.orientation.bins},
          {"orientation_tophat_width_rad", p.orientation.tophat_width_rad},
          {"orientation_peak_threshold", p.orientation.peak_threshold},
          {"orientation_smoothing_rad", p.orientation.smoothing_rad},
          {"feature_line_smoothing_px", p.feature_lines.smoothing_px},
          {"feature_line_simplify_px", p.feature_lines.simplify_px},
          {"feature_line_min_length_px", p.feature_lines.min_length_px},
          {"feature_line_range_percentile", p.feature_lines.range_percentile}};
}

nlohmann::json inputs_json(const AbstractionInputs& in) {
  return {{"scene_file", in.scene_file},
          {"material_preset", in.material_preset},
          {"brdf_summary", in.brdf_summary},
          {"brdf", in.brdf},
          {"normal_map", {{"source", in.normal_map_source},
                          {"width", in.normal_map_width},
                          {"height", in.normal_map_height},
                          {"strength", in.normal_strength}}},
          {"diffuse_map", {{"source", in.diffuse_map_source},
                           {"width", in.diffuse_map_width},
                           {"height", in.diffuse_map_height},
                           {"mean_luminance", in.diffuse_map_mean_luminance}}},
          {"uv_scale", {in.uv_scale_u, in.uv_scale_v}},
          {"view", {{"width", in.view_width}, {"height", in.view_height}}}};
}

nlohmann::json lines_json(const std::vector<Polyline>& lines) {
  nlohmann::json out = nlohmann::json::array();
  for (const Polyline& l : lines) {
    nlohmann::json pts = nlohmann::json::array();
    for (const Vec2& p : l.points) pts.push_back({p.x, p.y});
    out.push_back({{"closed", l.closed}, {"points", std::move(pts)}});
  }
  return out;
}

// --- reading ---------------------------------------------------------------------------

std::vector<double> numbers(const JsonNode& n) {
  const nlohmann::json& raw = n.raw();
  if (!raw.is_array()) n.fail("expected an array of numbers");
  std::vector<double> out;
  out.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!raw[i].is_number()) n.element(i).fail("expected a number");
    out.push_back(raw[i].get<double>());
  }
  return out;
}

std::optional<double> optional_number(const JsonNode& n) {
  if (n.raw().is_null()) return std::nullopt;
  return n.as_number();
}

int as_size(const JsonNode& n) { return n.as_int(0, 1 << 20); }

AnalysisParameters read_parameters(const JsonNode& n) {
  AnalysisParameters p;
  p.sharpness.energy_fraction = n.at("sharpness_energy_fraction").as_number(NumberRange{0, 1, true, true});
  p.sharpness.distribution =
      normal_distribution_from_string(n.at("sharpness_distribution").as_enum({"normals", "mirrored"}));
  p.sharpness.truncation_tolerance = n.at("sharpness_truncation_tolerance").as_number(NumberRange::positive());
  p.sharpness.band_cap = n.at("sharpness_band_cap").as_int(1, 1 << 16);
  p.orientation.bins = n.at("orientation_bins").as_int(8, 1 << 20);
  p.orientation.tophat_width_rad = n.at("orientation_tophat_width_rad").as_number(NumberRange{0, kPi, true, true});
  p.orientation.peak_threshold = n.at("orientation_peak_threshold").as_number(NumberRange::positive());
  p.orientation.smoothing_rad = n.at("orientation_smoothing_rad").as_number(NumberRange::closed(0, kPi));
  p.feature_lines.smoothing_px = n.at("feature_line_smoothing_px").as_number(NumberRange::non_negative());
  p.feature_lines.simplify_px = n.at("feature_line_simplify_px").as_number(NumberRange::non_negative());
  p.feature_lines.min_length_px = n.at("feature_line_min_length_px").as_int(0, 1 << 30);
  p.feature_lines.range_percentile = n.at("feature_line_range_percentile").as_number(NumberRange{0, 50, false, true});
  n.finish();
  return p;
}

AbstractionInputs read_inputs(const JsonNode& n) {
  AbstractionInputs in;
  in.scene_file = n.at("scene_file").as_string();
  in.material_preset = n.at("material_preset").as_string();
  in.brdf_summary = n.at("brdf_summary").as_string();
  const JsonNode brdf = n.at("brdf");
  brdf.require_object();
  in.brdf = brdf.raw();
  const JsonNode nm = n.at("normal_map");
  in.normal_map_source = nm.at("source").as_string();
  in.normal_map_width = as_size(nm.at("width"));
  in.normal_map_height = as_size(nm.at("height"));
  in.normal_strength = nm.at("strength").as_number();
  nm.finish();
  const JsonNode dm = n.at("diffuse_map");
  in.diffuse_map_source = dm.at("source").as_string();
  in.diffuse_map_width = as_size(dm.at("width"));
  in.diffuse_map_height = as_size(dm.at("height"));
  in.diffuse_map_mean_luminance = dm.at("mean_luminance").as_number(NumberRange::non_negative());
  dm.finish();
  const JsonNode uv = n.at("uv_scale");
  if (uv.size() != 2) uv.fail("expected [u, v]");
  in.uv_scale_u = uv.element(0).as_number(NumberRange::positive());
  in.uv_scale_v = uv.element(1).as_number(NumberRange::positive());
  const JsonNode view = n.at("view");
  in.view_width = view.at("width").as_int(1, kMaxViewSidePx);
  in.view_height = view.at("height").as_int(1, kMaxViewSidePx);
  view.finish();
  n.finish();
  return in;
}

std::vector<Polyline> read_lines(const JsonNode& n) {
  std::vector<Polyline> lines;
  for (const JsonNode& l : n.elements()) {
    Polyline line;
    line.closed = l.at("closed").as_bool();
    const JsonNode pts = l.at("points");
    const nlohmann::json& raw = pts.raw();
    if (!raw.is_array()) pts.fail("expected an array of [x, y] points");
    line.points.reserve(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const nlohmann::json& p = raw[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
        pts.element(i).fail("expected a point [x, y]");
      // Material-texture pixels: the bound is the largest map side; the image's own size is
      // checked once the intensity image is read.
      const double x = p[0].get<double>(), y = p[1].get<double>();
      if (!(std::abs(x) <= kMaxMapSidePx && std::abs(y) <= kMaxMapSidePx))
        pts.element(i).fail("expected a point inside the material's texture (coordinates within +-" +
                            std::to_string(kMaxMapSidePx) + " px)");
      line.points.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    l.finish();
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace

namespace {

/// The keys of one material's measures (the top level holds part 0's, further_materials the rest).
nlohmann::json material_json(const MaterialAbstraction& a) {
  const SpecularSharpness& s = a.sharpness;
  const Roughness& r = a.roughness;
  return {
      {"material_name", a.name},
      {"inputs", inputs_json(a.inputs)},
      // The headline parameters (the paper's Fig. 4, middle column).
      {"specular_contrast", a.contrast.contrast},
      {"specular_sharpness", s.sharpness},
      {"roughness_px", r.roughness_px ? nlohmann::json(*r.roughness_px) : nlohmann::json(nullptr)},
      {"dominant_orientations_rad", a.orientations.dominant_orientations_rad},
      {"gradient_orientation_peaks_rad", a.orientations.gradient_peaks_rad},
      {"feature_lines", lines_json(a.feature_lines)},
      // What they were measured from.
      {"gloss", {{"rho_d", a.contrast.rho_d},
                 {"rho_s", a.contrast.rho_s},
                 {"lobe_cutoff", s.lobe_cutoff},
                 {"band_limit", s.band_limit},
                 {"band_capped", s.band_capped},
                 {"truncation_bound", s.truncation_bound},
                 {"normal_band_energy", s.normal_band_energy},
                 {"lobe_zonal", s.lobe_zonal},
                 {"convolved_band_energy", s.convolved_band_energy}}},
      {"texture", {{"roughness_omega_max", r.omega_max},
                   {"roughness_side_px", r.side},
                   {"gradient_spectrum", r.spectrum},
                   {"intensity_source", a.intensity_source},
                   {"orientation_histogram", a.orientations.histogram},
                   {"orientation_tophat", a.orientations.tophat}}},
  };
}

/// File stem of part k's intensity image (part 0's is "intensity").
std::string intensity_stem(std::size_t k) { return k == 0 ? "intensity" : "intensity_" + std::to_string(k); }

}  // namespace

nlohmann::json abstraction_to_json(const Abstraction& a) {
  nlohmann::json images = nlohmann::json::object();
  for (const ImageSlot& slot : kImages)
    if (!(a.*slot.member).empty()) images[slot.name] = std::string(slot.name) + ".exr";
  nlohmann::json root = {
      {"format", kFormat},
      {"version", kVersion},
      {"parameters", parameters_json(a.parameters)},
      {"exposure", a.exposure},
  };
  root.update(material_json(a));
  if (!a.further_materials.empty()) {
    nlohmann::json further = nlohmann::json::array();
    for (std::size_t k = 1; k < a.part_count(); ++k) {
      nlohmann::json m = material_json(a.part(k));
      nlohmann::json part_images = nlohmann::json::object();
      if (!a.part(k).intensity.empty()) part_images["intensity"] = intensity_stem(k) + ".exr";
      m["images"] = part_images;
      further.push_back(std::move(m));
    }
    root["further_materials"] = std::move(further);
  }
  root["images"] = images;
  return root;
}

void save_abstraction(const Abstraction& a, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  if (!existed) {
    try {
      create_output_folder(dir);  // removed again if the command's OutputTransaction fails
    } catch (const fs::filesystem_error& e) {
      throw InputError(dir, "", "cannot create the output folder: " + e.code().message());
    }
  }
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "expected a folder, but a file of that name exists");
  // The JSON goes last, so a folder without it is never mistaken for a saved abstraction; on a
  // failure what was written is removed again.
  std::vector<std::string> written;
  try {
    for (const ImageSlot& slot : kImages) {
      if ((a.*slot.member).empty()) continue;
      const std::string path = dir + "/" + slot.name + ".exr";
      write_exr(a.*slot.member, path);
      written.push_back(path);
    }
    for (std::size_t k = 1; k < a.part_count(); ++k) {
      if (a.part(k).intensity.empty()) continue;
      const std::string path = dir + "/" + intensity_stem(k) + ".exr";
      write_exr(a.part(k).intensity, path);
      written.push_back(path);
    }
    const std::string text = abstraction_to_json(a).dump(1) + "\n";
    write_atomically(dir + "/abstraction.json", [&](const std::string& tmp) {
      std::ofstream out(tmp, std::ios::binary);
      out << text;
      out.close();
      if (!out) throw InputError(dir + "/abstraction.json", "", "cannot write the file");
    });
  } catch (...) {
    for (const std::string& f : written) fs::remove(f, ec);
    if (!existed) fs::remove_all(dir, ec);
    throw;
  }
}

namespace {

/// Reads one material's measures from the keys material_json wrote.
void read_material(const JsonNode& n, MaterialAbstraction& a) {
  if (const auto name = n.get("material_name")) a.name = name->as_string();  // absent before several materials
  a.inputs = read_inputs(n.at("inputs"));
  a.contrast.contrast = n.at("specular_contrast").as_number();
  SpecularSharpness& s = a.sharpness;
  s.sharpness = n.at("specular_sharpness").as_number(NumberRange::non_negative());
  a.roughness.roughness_px = optional_number(n.at("roughness_px"));
  a.orientations.dominant_orientations_rad = numbers(n.at("dominant_orientations_rad"));
  a.orientations.gradient_peaks_rad = numbers(n.at("gradient_orientation_peaks_rad"));
  a.feature_lines = read_lines(n.at("feature_lines"));

  const JsonNode gloss = n.at("gloss");
  a.contrast.rho_d = gloss.at("rho_d").as_number(NumberRange::non_negative());
  a.contrast.rho_s = gloss.at("rho_s").as_number(NumberRange::non_negative());
  s.lobe_cutoff = gloss.at("lobe_cutoff").as_number(NumberRange::non_negative());
  s.band_limit = gloss.at("band_limit").as_int(0, 1 << 16);
  s.band_capped = gloss.at("band_capped").as_bool();
  s.truncation_bound = gloss.at("truncation_bound").as_number(NumberRange::non_negative());
  s.normal_band_energy = numbers(gloss.at("normal_band_energy"));
  s.lobe_zonal = numbers(gloss.at("lobe_zonal"));
  s.convolved_band_energy = numbers(gloss.at("convolved_band_energy"));
  gloss.finish();

  const JsonNode texture = n.at("texture");
  a.roughness.omega_max = texture.at("roughness_omega_max").as_number(NumberRange::non_negative());
  a.roughness.side = texture.at("roughness_side_px").as_int(0, 1 << 20);
  a.roughness.spectrum = numbers(texture.at("gradient_spectrum"));
  a.intensity_source = texture.at("intensity_source").as_enum({"diffuse map", "height from normal map", "none"});
  a.orientations.histogram = numbers(texture.at("orientation_histogram"));
  a.orientations.tophat = numbers(texture.at("orientation_tophat"));
  texture.finish();
}

/// An image an `images` entry names, beside abstraction.json: checked for its channels and
/// finite values.
Image read_entry_image(const JsonNode& entry, const std::string& dir, int channels) {
  const std::string name = entry.as_string();
  if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    entry.fail("expected a file name beside abstraction.json");
  Image img = read_image((std::filesystem::path(dir) / name).string());
  if (channels && img.channels() != channels)
    entry.fail("expected an image with " + std::to_string(channels) + " channel(s), " + name + " has " +
               std::to_string(img.channels()));
  for (float v : img.data())
    if (!std::isfinite(v)) entry.fail("expected finite values; " + name + " holds NaN or infinity");
  return img;
}

/// Feature lines lie on the intensity image (material-texture pixels), give or take a pixel.
void check_feature_lines(const MaterialAbstraction& a, const JsonNode& lines) {
  for (std::size_t l = 0; l < a.feature_lines.size(); ++l)
    for (const Vec2& p : a.feature_lines[l].points)
      if (a.intensity.empty() || p.x < -2 || p.y < -2 || p.x > a.intensity.width() + 2 || p.y > a.intensity.height() + 2)
        lines.element(l).fail(a.intensity.empty() ? std::string("expected no feature lines without an intensity image")
                                                  : "expected points on the " + std::to_string(a.intensity.width()) + "x" +
                                                        std::to_string(a.intensity.height()) + " intensity image");
}

}  // namespace

Abstraction load_abstraction(const std::string& path) {
  const std::string file =
      std::filesystem::is_directory(path) ? (std::filesystem::path(path) / "abstraction.json").string() : path;
  const std::string dir = std::filesystem::path(file).parent_path().string();
  const nlohmann::json root = parse_json_file(file);
  const JsonNode n(root, file, "");
  n.require_object();
  if (n.at("format").as_string() != kFormat) n.at("format").fail(std::string("expected \"") + kFormat + "\"");
  if (n.at("version").as_int(0, 1000) != kVersion) n.at("version").fail("expected version " + std::to_string(kVersion));

  Abstraction a;
  a.parameters = read_parameters(n.at("parameters"));
  a.exposure = n.at("exposure").as_number(NumberRange::positive());
  read_material(n, a);
  std::vector<JsonNode> further_elements;
  if (const auto further = n.get("further_materials")) {
    further_elements = further->elements();
    if (further_elements.empty()) further->fail("expected at least one further material (or no 'further_materials')");
    if (further_elements.size() > 4096) further->fail("expected at most 4096 materials");
    for (const JsonNode& m : further_elements) {
      m.require_object();
      a.further_materials.emplace_back();
      read_material(m, a.further_materials.back());
    }
  }

  const JsonNode images = n.at("images");
  images.require_object();
  {
    // The view's maps as read (core/budget.h): 10 floats a view pixel, each decoded once more.
    const double px = static_cast<double>(a.inputs.view_width) * a.inputs.view_height;
    JobEstimate job;
    job.add("the maps of the " + std::to_string(a.inputs.view_width) + "x" + std::to_string(a.inputs.view_height) + " view",
            px * 10 * 2 * sizeof(float), 0, "analyse a smaller view");
    enforce_budget(job, file, "inputs.view");
  }
  for (const ImageSlot& slot : kImages) {
    const std::string slot_name = slot.name;
    const auto entry = images.get(slot_name);
    // The view's maps are what any engine reads; the intensity image exists with its source,
    // the material ids with several materials.
    const bool required = slot_name == "intensity" ? a.intensity_source != "none"
                          : slot_name == "material_id" ? !a.further_materials.empty()
                                                       : true;
    if (!entry) {
      if (required) images.fail("expected the image \"" + slot_name + "\" (every view map" +
                                (slot_name == "intensity"     ? ", and the intensity image unless its source is \"none\")"
                                 : slot_name == "material_id" ? ", and the material ids with further_materials)"
                                                              : ")"));
      continue;
    }
    if (slot_name == "material_id" && a.further_materials.empty())
      entry->fail("expected no material ids without further_materials");
    Image img = read_entry_image(*entry, dir, slot.channels);
    if (slot_name == "mask")
      for (float v : img.data())
        if (v < 0 || v > 1) entry->fail("expected mask values in [0, 1]; " + entry->as_string() + " holds " + std::to_string(v));
    if (slot_name == "material_id")
      for (float v : img.data())
        if (!(v >= 0 && v <= static_cast<float>(a.further_materials.size()) && v == std::round(v)))
          entry->fail("expected part numbers 0 .. " + std::to_string(a.further_materials.size()) + "; " + entry->as_string() +
                      " holds " + std::to_string(v));
    a.*slot.member = std::move(img);
  }
  images.finish();
  for (std::size_t k = 0; k < further_elements.size(); ++k) {
    MaterialAbstraction& m = a.further_materials[k];
    const JsonNode part_images = further_elements[k].at("images");
    part_images.require_object();
    if (const auto entry = part_images.get("intensity")) m.intensity = read_entry_image(*entry, dir, 1);
    else if (m.intensity_source != "none")
      part_images.fail("expected the image \"intensity\" (its source is \"" + m.intensity_source + "\")");
    part_images.finish();
    further_elements[k].finish();
    check_feature_lines(m, further_elements[k].at("feature_lines"));
  }
  n.finish();
  check_feature_lines(a, n.at("feature_lines"));

  // The view's images must agree with the view size they claim.
  for (const ImageSlot& slot : kImages) {
    const Image& img = a.*slot.member;
    if (img.empty() || std::string(slot.name) == "intensity") continue;
    if (img.width() != a.inputs.view_width || img.height() != a.inputs.view_height)
      images.at(slot.name).fail("expected a " + std::to_string(a.inputs.view_width) + "x" +
                                std::to_string(a.inputs.view_height) + " image (inputs.view), got " +
                                std::to_string(img.width()) + "x" + std::to_string(img.height()));
  }
  return a;
}

Abstraction part_view(const Abstraction& a, std::size_t k) {
  INKMAT_CHECK(k < a.part_count(), "part " << k << " of " << a.part_count());
  INKMAT_CHECK(a.further_materials.empty() ||
                   (a.material_id.width() == a.mask.width() && a.material_id.height() == a.mask.height()),
               "material ids of " << a.material_id.width() << "x" << a.material_id.height() << " for a "
                                  << a.mask.width() << "x" << a.mask.height() << " view");
  Abstraction v;
  static_cast<MaterialAbstraction&>(v) = a.part(k);
  v.parameters = a.parameters;
  v.exposure = a.exposure;
  v.tone = a.tone;
  v.specular_textured = a.specular_textured;
  v.specular_untextured = a.specular_untextured;
  v.normal = a.normal;
  v.uv = a.uv;
  v.mask = a.mask;
  if (!a.material_id.empty()) {
    const auto part = static_cast<float>(k);
    for (std::size_t i = 0; i < v.mask.pixel_count(); ++i)
      if (a.material_id.data()[i] != part) v.mask.data()[i] = 0;
  }
  return v;
}

}  // namespace inkmat

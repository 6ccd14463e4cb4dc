// `inkmat batch MANIFEST.json`: many drawings in one process (docs/BATCH.md).
//
// A manifest names a base scene and jobs, each the base with overrides (material, camera,
// lights, style, seed, resolution, outputs), and generators that multiply them (every
// built-in material, a turntable of views, a sweep of one value). Every job has a stable id,
// its files are OUT/ID.svg (.png, .pdf, .gcode, .hpgl) and OUT/ID.settings.json, committed when
// the job finishes, and its result is one JSON line, on stdout and appended to OUT's status
// file. A batch run again skips every job whose recorded outputs are still there with the
// recorded hashes, so a killed batch resumes; a failed job is recorded and the batch goes on,
// exiting 2 at the end. `--shard I/N` runs the I-th of N shares (shard_jobs): any scheduler
// (GNU parallel, Slurm arrays) spreads a batch, and a job's files do not depend on the shard.
#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <inkmat/core/budget.h>
#include <inkmat/core/cache.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/input_file.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/material/presets.h>
#include <inkmat/pipeline/pipeline.h>

#include "commands.h"

namespace fs = std::filesystem;
using inkmat::JsonNode;
using inkmat::parse_json_file;
using inkmat::parse_json_text;
using nlohmann::json;

namespace inkmat_cli {

namespace {

const std::vector<std::string> kOutputKinds{"svg", "png", "pdf", "gcode", "hpgl"};

/// One job, expanded: its id, the scene it draws, and what it writes.
struct Job {
  std::string id;
  json scene;
  std::string base_dir;  // where the scene's relative file names are resolved
  std::vector<std::string> outputs;
};

/// A job id is a file name: letters, digits, '.', '_', '-', '=' and '+'; not starting with '.'.
bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 200 || id[0] == '.') return false;
  for (const char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' || c == '=' || c == '+'))
      return false;
  return true;
}

/// A value in a generated id: "16", "0.25", "oak".
std::string id_part(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v.get<double>());
    return buf;
  }
  return v.dump();
}

/// "material.brdf.lobes[0].n" as a JSON pointer, "/material/brdf/lobes/0/n".
json::json_pointer pointer_of(const JsonNode& where, const std::string& path) {
  std::string pointer;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string index = close == std::string::npos ? "" : path.substr(i + 1, close - i - 1);
      if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
        where.fail("expected a path such as \"material.brdf.lobes[0].n\", found \"" + path + "\"");
      pointer += "/" + index;
      i = close + 1;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.find_first_of("/~") != std::string::npos) where.fail("a key of the path holds '/' or '~'");
    pointer += "/" + key;
    i = end == std::string::npos ? path.size() : end;
  }
  if (pointer.empty()) where.fail("expected a path such as \"material.brdf.lobes[0].n\"");
  return json::json_pointer(pointer);
}

/// The scene a "scene" value names: "default", a file (relative to `dir`), or an object.
std::pair<json, std::string> scene_value(const JsonNode& n, const std::string& dir) {
  if (n.raw().is_object()) return {n.raw(), dir};
  const std::string s = n.as_string();
  if (s == "default") return {parse_json_text(inkmat::default_scene_json(), "<built-in default scene>"), dir};
  const fs::path path = fs::path(s).is_absolute() ? fs::path(s) : fs::path(dir) / s;
  json scene = parse_json_file(path.string());
  if (!scene.is_object()) n.fail("expected a scene file holding a JSON object");
  return {scene, path.parent_path().string()};
}

/// The camera's eye turned about the target, around the up axis, by `degrees`.
/// A camera that is not an object, or an eye, target or up that is not three numbers, is left
/// as it is: the scene reader then names it.
void turn_view(json& scene, double degrees) {
  json& camera = scene["camera"];
  if (!camera.is_object()) return;
  const auto is_vec = [&](const char* key) {
    const json& v = camera[key];
    return v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() && v[2].is_number();
  };
  for (const char* key : {"eye", "target", "up"})
    if (camera.contains(key) && !is_vec(key)) return;
  const auto vec = [&](const char* key, inkmat::Vec3 fallback) {
    if (!camera.contains(key)) return fallback;
    return inkmat::Vec3{camera[key][0].get<double>(), camera[key][1].get<double>(), camera[key][2].get<double>()};
  };
  const inkmat::Vec3 eye = vec("eye", {0, 0, 5}), target = vec("target", {0, 0, 0});
  inkmat::Vec3 axis = vec("up", {0, 1, 0});
  axis = inkmat::normalize(axis);
  const double a = degrees * inkmat::kPi / 180, c = std::cos(a), s = std::sin(a);
  const inkmat::Vec3 v = eye - target;  // Rodrigues' rotation of v about the axis
  const inkmat::Vec3 r = v * c + inkmat::cross(axis, v) * s + axis * (inkmat::dot(axis, v) * (1 - c));
  const inkmat::Vec3 e = target + r;
  camera["eye"] = {e.x, e.y, e.z};
}

struct Manifest {
  std::vector<Job> jobs;
  std::string out;
};

Manifest read_manifest(const std::string& path, const std::string& out_flag) {
  const json doc = parse_json_file(path);
  const JsonNode root(doc, path, "");
  root.require_object();
  const std::string dir = fs::path(path).parent_path().string();
  Manifest m;
  if (!out_flag.empty()) m.out = out_flag;
  if (const auto out = root.get("out")) {
    const std::string o = out->as_string();
    if (out_flag.empty()) m.out = fs::path(o).is_absolute() ? o : (fs::path(dir) / o).string();
  }
  if (m.out.empty()) root.fail("expected an output folder: the manifest's \"out\" or --out");

  std::optional<std::pair<json, std::string>> base;
  if (const auto s = root.get("scene")) base = scene_value(*s, dir);
  std::vector<std::string> outputs{"svg", "png"};
  const auto read_outputs = [&](const JsonNode& n) {
    std::vector<std::string> kinds;
    for (const JsonNode& k : n.elements()) {
      const std::string kind = k.as_enum(kOutputKinds);
      if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) k.fail("\"" + kind + "\" is listed twice");
      kinds.push_back(kind);
    }
    if (kinds.empty()) n.fail("expected at least one output kind (svg, png, pdf, gcode, hpgl)");
    return kinds;
  };
  if (const auto o = root.get("outputs")) outputs = read_outputs(*o);

  // The listed jobs (one implicit job of the base alone when there are none).
  std::vector<Job> listed;
  const auto jobs = root.get("jobs");
  const std::size_t count = jobs ? jobs->size() : 1;
  if (jobs && count == 0) jobs->fail("expected at least one job (or no \"jobs\": the base scene alone)");
  for (std::size_t k = 0; k < count; ++k) {
    const json empty = json::object();
    const std::optional<JsonNode> node = jobs ? std::optional<JsonNode>(jobs->element(k)) : std::nullopt;
    const JsonNode j = node ? *node : JsonNode(empty, path, "jobs[0]");
    j.require_object();
    Job job;
    char fallback_id[32];
    std::snprintf(fallback_id, sizeof fallback_id, "job-%04zu", k);
    job.id = j.string_or("id", fallback_id);
    if (!valid_id(job.id)) j.at("id").fail("expected an id usable as a file name (letters, digits, . _ - = +)");
    std::pair<json, std::string> scene;
    if (const auto s = j.get("scene")) scene = scene_value(*s, dir);
    else if (base) scene = *base;
    else j.fail("expected a \"scene\" (the job's or the manifest's)");
    job.scene = scene.first;
    job.base_dir = scene.second;
    if (const auto v = j.get("material")) job.scene["material"] = v->raw();  // replaces the scene's
    if (const auto v = j.get("materials")) job.scene["materials"] = v->raw();
    if (const auto v = j.get("lights")) job.scene["lights"] = v->raw();
    if (const auto v = j.get("camera")) job.scene["camera"].merge_patch(v->raw());
    if (const auto v = j.get("style")) job.scene["style"].merge_patch(v->raw());
    if (const auto v = j.get("seed")) job.scene["seed"] = v->as_uint64();
    if (const auto v = j.get("resolution")) job.scene["camera"]["resolution"] = v->raw();
    job.outputs = j.get("outputs") ? read_outputs(*j.get("outputs")) : outputs;
    j.finish();
    listed.push_back(std::move(job));
  }

  // Generators: every listed job x materials x views x sweep values, in that order.
  std::vector<Job> expanded = std::move(listed);
  if (const auto g = root.get("generate")) {
    g->require_object();
    if (const auto mats = g->get("materials")) {
      std::vector<std::string> names;
      if (mats->raw().is_string()) {
        if (mats->as_string() != "all") mats->fail("expected \"all\" or a list of built-in material names");
        names = inkmat::material_preset_names();
      } else {
        for (const JsonNode& n : mats->elements()) names.push_back(n.as_enum(inkmat::material_preset_names()));
        if (names.empty()) mats->fail("expected at least one material");
      }
      std::vector<Job> next;
      for (const Job& job : expanded)
        for (const std::string& name : names) {
          Job j = job;
          j.id += "." + name;
          j.scene["material"] = {{"preset", name}};
          next.push_back(std::move(j));
        }
      expanded = std::move(next);
    }
    if (const auto views = g->get("views")) {
      views->require_object();
      const int n = views->at("turntable").as_int(1, 3600);
      views->finish();
      std::vector<Job> next;
      for (const Job& job : expanded)
        for (int k = 0; k < n; ++k) {
          Job j = job;
          char part[32];
          std::snprintf(part, sizeof part, ".view-%03d", k);
          j.id += part;
          turn_view(j.scene, 360.0 * k / n);
          next.push_back(std::move(j));
        }
      expanded = std::move(next);
    }
    if (const auto sweep = g->get("sweep")) {
      sweep->require_object();
      const JsonNode path_node = sweep->at("path");
      const std::string key = path_node.as_string();
      const json::json_pointer pointer = pointer_of(path_node, key);
      const JsonNode values = sweep->at("values");
      if (values.size() == 0 || values.size() > 100000) values.fail("expected 1 to 100000 values");
      sweep->finish();
      const std::string short_key = key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
      std::vector<Job> next;
      for (const Job& job : expanded)
        for (const JsonNode& v : values.elements()) {
          Job j = job;
          j.id += "." + short_key + "=" + id_part(v.raw());
          try {
            j.scene[pointer] = v.raw();
          } catch (const json::exception&) {
            path_node.fail("the path does not fit the scene (an index into something that is not an array?)");
          }
          next.push_back(std::move(j));
        }
      expanded = std::move(next);
    }
    g->finish();
  }
  root.finish();
  std::set<std::string> ids;
  for (const Job& job : expanded) {
    if (!valid_id(job.id)) root.fail("a generated job id is not a file name: \"" + job.id + "\" (rename the job or the values)");
    if (!ids.insert(job.id).second) root.fail("two jobs have the id \"" + job.id + "\" (ids must be unique)");
  }
  m.jobs = std::move(expanded);
  return m;
}

/// The SHA-256 of a file's bytes, in hex (OpenSSL).
std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    EVP_DigestUpdate(ctx, buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx, digest, &n);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < n; ++i) std::snprintf(two, sizeof two, "%02x", digest[i]), hex += two;
  return hex;
}

/// The last record of every job in OUT's status files (a line cut short by a kill is ignored).
std::map<std::string, json> recorded_status(const std::string& out) {
  std::map<std::string, json> last;
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return last;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.path().filename().string().rfind("status", 0) == 0 && e.path().extension() == ".jsonl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::ifstream in(f);
    std::string line;
    while (std::getline(in, line)) {
      const json j = json::parse(line, nullptr, false);
      if (j.is_object() && j.contains("id") && j["id"].is_string() && j.contains("status")) last[j["id"]] = j;
    }
  }
  return last;
}

/// Whether a recorded job is done and its files are still what it wrote.
bool still_done(const json& record, const std::string& out) {
  if (record.value("status", "") != "done" || !record.contains("outputs") || !record["outputs"].is_object()) return false;
  for (const auto& [name, hash] : record["outputs"].items())
    if (!hash.is_string() || file_sha256((fs::path(out) / name).string()) != hash.get<std::string>()) return false;
  return !record["outputs"].empty();
}

/// Appends one line with one write() (O_APPEND: lines of concurrent shards do not interleave).
void append_line(const std::string& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw inkmat::InputError(path, "", "cannot write the status file: " + std::string(std::strerror(errno)));
  const std::string text = line + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::fsync(fd);
  ::close(fd);
  if (!ok) throw inkmat::InputError(path, "", "cannot write the status file");
}

/// What a job's render and analysis depend on: its scene less the style and the seed (the
/// seed only jitters the photoreal image's supersamples, which a batch does not make), and
/// where its file names are resolved. Jobs of one key draw from one abstraction.
std::string render_key(const Job& job) {
  json scene = job.scene;
  scene.erase("style");
  scene.erase("seed");
  return scene.dump() + "\n" + job.base_dir;
}

/// The abstraction of the last job, held while the next job of the shard has the same
/// render_key (a sweep of a style key or of seeds, several outputs of one view): that job
/// draws from it and skips the render and the analysis.
struct HeldRender {
  std::string key;
  std::optional<inkmat::Abstraction> abstraction;
  std::size_t reused = 0;  // jobs drawn from a held abstraction
};

/// Runs one job: its scene through the pipeline, its files into `out`. Returns the file names.
/// `key` is the job's render_key, `next_key` that of the shard's next job ("" if none).
std::vector<std::string> run_job(const Job& job, const std::string& manifest, const std::string& out, HeldRender& held,
                                 const std::string& key, const std::string& next_key) {
  if (held.key != key) held.abstraction.reset();
  const inkmat::Scene scene = inkmat::load_scene_json(job.scene.dump(), manifest + " (job " + job.id + ")", job.base_dir);
  DrawArgs a;
  a.quiet = true;
  const auto file = [&](const std::string& ext) { return (fs::path(out) / (job.id + "." + ext)).string(); };
  for (const std::string& kind : job.outputs) {
    if (kind == "svg") a.svg = file("svg");
    if (kind == "png") a.png = file("png");
    if (kind == "pdf") a.pdf = file("pdf");
    if (kind == "gcode") a.gcode = file("gcode");
    if (kind == "hpgl") a.hpgl = file("hpgl");
  }
  // The SVG is the drawing's record (with its settings.json beside it): always written.
  if (a.svg.empty()) a.svg = file("svg");
  inkmat::InkStyle style = inkmat::scene_style(scene);
  style.plotter.step_mm = inkmat::resolved_plotter_step_mm(style.plotter, !a.hpgl.empty());  // as `render` does
  inkmat::PipelineOptions options;
  options.supersample = 1;
  options.styles = {style};
  options.release_maps = true;
  enforce_job(inkmat::estimate_pipeline(scene, options), scene.camera.width, scene.camera.height, style, a, scene.file);
  // Holding the abstraction for the next job keeps the view's maps while this one draws: only
  // when that fits the budget too.
  bool hold = !held.abstraction && next_key == key;
  if (hold) {
    inkmat::PipelineOptions kept = options;
    kept.release_maps = false;
    try {
      enforce_job(inkmat::estimate_pipeline(scene, kept), scene.camera.width, scene.camera.height, style, a, scene.file);
    } catch (const inkmat::BudgetError&) {
      hold = false;
    }
  }
  std::vector<inkmat::PipelineDrawing> drawings;
  if (held.abstraction) {
    drawings = inkmat::draw_styles(*held.abstraction, {style});
    ++held.reused;
  } else if (hold) {
    options.until = inkmat::PipelineStop::abstraction;
    held.key = key;
    held.abstraction = inkmat::run_pipeline(scene, options).abstraction;
    drawings = inkmat::draw_styles(*held.abstraction, {style});
  } else {
    drawings = inkmat::run_pipeline(scene, options).drawings;
  }
  if (next_key != key) held.abstraction.reset();
  inkmat::StageTimings timings;
  json record = {{"command", "batch"}, {"manifest", fs::absolute(manifest).string()}, {"job", job.id}};
  const inkmat::PipelineDrawing& d = drawings.front();
  const WrittenDrawing written = write_drawing_files(d.drawing, d.style, d.stats, d.engine_order, a, record, timings);
  inkmat::commit_outputs();  // this job's files are in place now, whatever happens to the next
  std::vector<std::string> names;
  for (const std::string& p : written.paths) names.push_back(fs::path(p).filename().string());
  return names;
}

/// "I/N" with 0 <= I < N.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto digits = [](const std::string& s) { return !s.empty() && s.size() < 10 && s.find_first_not_of("0123456789") == std::string::npos; };
  if (slash != std::string::npos && digits(text.substr(0, slash)) && digits(text.substr(slash + 1))) {
    const std::size_t i = std::stoul(text.substr(0, slash)), n = std::stoul(text.substr(slash + 1));
    if (n >= 1 && i < n) return {i, n};
  }
  throw inkmat::InputError("", "--shard", "expected I/N with 0 <= I < N (e.g. 0/8), found '" + text + "'");
}

/// The jobs of shard I of N, in order. Runs of consecutive jobs that share a render (render_key:
/// a sweep of seeds or of a style key) stay together so that they draw from one render, cut to
/// at most ceil(jobs / N) so that every shard gets work; the runs are dealt out in turn (with no
/// shared renders: job index modulo N). Deterministic: the same manifest, the same shares.
/// `keys`: every job's render_key, in the manifest's order.
std::vector<std::size_t> shard_jobs(const std::vector<std::string>& keys, std::size_t shard, std::size_t shards) {
  const std::size_t most = (keys.size() + shards - 1) / shards;
  std::vector<std::size_t> mine;
  std::size_t run = 0, in_run = 0;  // the run's index, and its length so far
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k > 0 && (keys[k] != keys[k - 1] || in_run == most)) ++run, in_run = 0;
    ++in_run;
    if (run % shards == shard) mine.push_back(k);
  }
  return mine;
}

}  // namespace

void add_batch_args(CLI::App& cmd, BatchArgs& a) {
  cmd.add_option("manifest", a.manifest, "the batch manifest (JSON; docs/BATCH.md)")->required();
  cmd.add_option("--out", a.out, "the output folder (default: the manifest's \"out\", relative to the manifest)");
  cmd.add_option("--shard", a.shard,
                 "run the I-th of N deterministic shares of the jobs (runs of jobs sharing a render dealt out in turn; else job index modulo N), e.g. 0/8")
      ->type_name("I/N");
  cmd.add_flag("--list", a.list, "print the expanded jobs' ids, one per line (with --shard: that share's), and stop");
  cmd.add_flag("-q,--quiet", a.quiet, "no status lines on stdout");
}

int run_batch(const BatchArgs& a) {
  const auto [shard, shards] = a.shard.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parse_shard(a.shard);
  const Manifest m = read_manifest(a.manifest, a.out);
  std::vector<std::string> keys;
  for (const Job& job : m.jobs) keys.push_back(render_key(job));
  if (a.list) {
    for (std::size_t k : shard_jobs(keys, shard, shards)) std::cout << m.jobs[k].id << "\n";
    return 0;
  }
  inkmat::create_output_folder(m.out);
  inkmat::commit_outputs();  // the folder stays, whatever the jobs do
  const std::string status_file =
      (fs::path(m.out) / (shards == 1 ? std::string("status.jsonl")
                                      : "status-" + std::to_string(shard) + "-of-" + std::to_string(shards) + ".jsonl"))
          .string();
  const std::map<std::string, json> recorded = recorded_status(m.out);
  std::size_t ran = 0, failed = 0, skipped = 0;
  const char* abort_after = std::getenv("INKMAT_BATCH_ABORT_AFTER");  // tests: a kill after N jobs
  // The jobs this shard runs, in order, and which of them were done before (skipped).
  const std::vector<std::size_t> mine = shard_jobs(keys, shard, shards);
  std::vector<bool> done_before;
  for (std::size_t k : mine) {
    const auto it = recorded.find(m.jobs[k].id);
    done_before.push_back(it != recorded.end() && still_done(it->second, m.out));
  }
  HeldRender held;
  for (std::size_t t = 0; t < mine.size(); ++t) {
    const Job& job = m.jobs[mine[t]];
    if (done_before[t]) {
      ++skipped;
      if (!a.quiet) std::cout << json{{"id", job.id}, {"status", "skipped"}, {"reason", "done before, outputs unchanged"}}.dump() << "\n" << std::flush;
      continue;
    }
    std::string next_key;  // the render of the next job this shard runs
    for (std::size_t u = t + 1; u < mine.size() && next_key.empty(); ++u)
      if (!done_before[u]) next_key = keys[mine[u]];
    const auto t0 = std::chrono::steady_clock::now();
    json line = {{"id", job.id}};
    try {
      const std::vector<std::string> files = run_job(job, a.manifest, m.out, held, keys[mine[t]], next_key);
      json outputs = json::object();
      for (const std::string& f : files) outputs[f] = file_sha256((fs::path(m.out) / f).string());
      line["status"] = "done";
      line["outputs"] = outputs;
    } catch (const inkmat::InputError& e) {
      inkmat::discard_outputs();  // a failed job leaves no file
      ++failed;
      line["status"] = "failed";
      line["error"] = {{"file", e.file()}, {"where", e.where()}, {"message", e.expected()}};
    }
    line["seconds"] = std::round(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1000) / 1000;
    append_line(status_file, line.dump());
    if (!a.quiet) std::cout << line.dump() << "\n" << std::flush;
    ++ran;
    if (abort_after && ran >= static_cast<std::size_t>(std::atoi(abort_after))) std::_Exit(137);
  }
  std::cerr << "inkmat batch: " << ran - failed << " done, " << skipped << " skipped, " << failed << " failed"
            << (shards > 1 ? " (shard " + std::to_string(shard) + "/" + std::to_string(shards) + ")" : "") << "; status in "
            << status_file << "\n";
  const inkmat::CacheStats c = inkmat::cache_stats();
  std::cerr << "inkmat batch: cache: " << c.memory_hits << " from memory, " << c.folder_hits << " from the folder, "
            << c.misses << " computed, " << c.corrupt << " corrupt; " << held.reused
            << " job(s) drawn from the previous job's render (the same scene but for style and seed)\n";
  if (failed > 0) {
    std::cerr << "inkmat: error: " << failed << " job(s) failed (their lines in " << status_file << " say why)\n";
    return kInputErrorExit;
  }
  return 0;
}

}  // namespace inkmat_cli

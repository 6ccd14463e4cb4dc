// The inkmat command line, run as a separate process (INKMAT_CLI): help and version, the
// photoreal and gbuffer subcommands on a small scene, quiet and progress output, and the
// error contract: bad input exits with code 2, names the file and the JSON path, and leaves
// no output (nor temporaries) behind.
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/image_io.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::run_cli;
using testing::TempDir;
using testing::write_text;

std::string sh_quote(const std::string& s) { return "'" + s + "'"; }

bool contains(const std::string& haystack, const std::string& needle) { return haystack.find(needle) != std::string::npos; }

std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// 64x48, built-in sky: renders in a fraction of a second.
const char* const kSmallScene = R"({
  "camera": {"projection": "orthographic", "extent": 2.4, "resolution": [64, 48]},
  "object": {"sphere": {"radius": 1}},
  "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.5,
                        "lobes": [{"cxy": -1, "cz": 1, "n": 40, "rho_s": 0.2}]},
               "normal_map": {"procedural": "fbm", "size": 64}},
  "lights": [{"type": "environment", "builtin": "sky"}]
})";

// The same under a directional light: no environment to prepare, for the many error runs.
const char* const kFastScene = R"({
  "camera": {"resolution": [64, 48]},
  "object": {"sphere": {}},
  "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.5,
                        "lobes": [{"cxy": -1, "cz": 1, "n": 40, "rho_s": 0.2}]}},
  "lights": [{"type": "directional", "to_light": [0.3, 0.4, 1]}]
})";

class Cli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string scene, fast;
  const std::set<std::string> inputs{"small.json", "fast.json"};
  void SetUp() override {
    scene = dir.file("small.json");
    write_text(scene, kSmallScene);
    fast = dir.file("fast.json");
    write_text(fast, kFastScene);
  }
};

TEST(CliBasics, VersionPrintsTheVersion) {
  const CommandResult r = run_cli("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "inkmat 0.")) << r.output;
}

TEST(CliBasics, HelpListsTheSubcommands) {
  const CommandResult r = run_cli("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "photoreal")) << r.output;
  EXPECT_TRUE(contains(r.output, "gbuffer")) << r.output;
}

TEST(CliBasics, SubcommandHelpShowsItsOptions) {
  const CommandResult p = run_cli("photoreal --help");
  EXPECT_EQ(p.exit_code, 0) << p.output;
  for (const char* option : {"--output", "--default", "--quiet", "--supersample", "scene"})
    EXPECT_TRUE(contains(p.output, option)) << option << " missing in:\n" << p.output;
  const CommandResult g = run_cli("gbuffer --help");
  EXPECT_EQ(g.exit_code, 0) << g.output;
  for (const char* option : {"--out", "--default", "--quiet", "--supersample", "scene"})
    EXPECT_TRUE(contains(g.output, option)) << option << " missing in:\n" << g.output;
}

TEST(CliBasics, NoSubcommandFails) {
  const CommandResult r = run_cli("");
  EXPECT_NE(r.exit_code, 0) << r.output;
}

TEST(CliBasics, UnknownSubcommandFails) {
  const CommandResult r = run_cli("draw");
  EXPECT_NE(r.exit_code, 0) << r.output;
}

TEST(CliBasics, DefaultScenePrintsALoadableScene) {
  TempDir dir;
  const std::string out = dir.file("default.json");
  const CommandResult r = run_cli("default-scene > " + sh_quote(out));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NO_THROW(load_scene(out));
}

TEST_F(Cli, GbufferWritesExactlyTheTenBuffersAsPngAndExr) {
  const std::string out = dir.file("gbuf");
  const CommandResult r = run_cli("gbuffer " + sh_quote(scene) + " --out " + sh_quote(out) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // -q: nothing on stdout or stderr
  std::set<std::string> expected;
  for (const char* name : {"mask", "depth", "uv", "normal_geometric", "normal_shading", "tone", "specular_textured",
                           "specular_untextured", "photoreal", "material_id"}) {
    expected.insert(std::string(name) + ".png");
    expected.insert(std::string(name) + ".exr");
  }
  ASSERT_TRUE(fs::is_directory(out));
  EXPECT_EQ(entries(out), expected);
  const Image mask = read_image(out + "/mask.exr");
  EXPECT_EQ(mask.width(), 64);
  EXPECT_EQ(mask.height(), 48);
  const Image photo = read_image(out + "/photoreal.png");
  EXPECT_EQ(photo.width(), 64);
  EXPECT_EQ(photo.height(), 48);
  EXPECT_EQ(photo.channels(), 3);
  EXPECT_EQ(entries(dir.path()), (std::set<std::string>{"small.json", "fast.json", "gbuf"}));
}

TEST_F(Cli, SceneCommandsTakeTheResolution) {
  // gbuffer, analyze and photoreal at another view size, as render does it (W keeps the aspect).
  const std::string out = dir.file("gbuf");
  ASSERT_EQ(run_cli("gbuffer " + sh_quote(scene) + " --resolution 32 --out " + sh_quote(out) + " -q").exit_code, 0);
  const Image mask = read_image(out + "/mask.exr");
  EXPECT_EQ(mask.width(), 32);
  EXPECT_EQ(mask.height(), 24);
  const std::string photo = dir.file("p.png");
  ASSERT_EQ(run_cli("photoreal " + sh_quote(scene) + " --resolution 40x20 -o " + sh_quote(photo) + " -q").exit_code, 0);
  EXPECT_EQ(read_image(photo).width(), 40);
  EXPECT_EQ(read_image(photo).height(), 20);
  const CommandResult bad = run_cli("analyze " + sh_quote(scene) + " --resolution 8x8 --out " + sh_quote(dir.file("a")) + " -q");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--resolution: expected W or WxH"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir.file("a")));
}

TEST_F(Cli, PhotorealWritesThePng) {
  const std::string out = dir.file("out.png");
  const CommandResult r = run_cli("photoreal " + sh_quote(scene) + " -o " + sh_quote(out) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");
  ASSERT_TRUE(fs::is_regular_file(out));
  const Image img = read_image(out);
  EXPECT_EQ(img.width(), 64);
  EXPECT_EQ(img.height(), 48);
  EXPECT_EQ(img.channels(), 3);
  // No temporaries left beside it.
  EXPECT_EQ(entries(dir.path()), (std::set<std::string>{"small.json", "fast.json", "out.png"}));
}

TEST_F(Cli, PhotorealWritesAnExr) {
  const std::string out = dir.file("out.exr");
  const CommandResult r = run_cli("photoreal " + sh_quote(fast) + " --output " + sh_quote(out) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Image img = read_image(out);
  EXPECT_EQ(img.width(), 64);
  EXPECT_EQ(img.channels(), 3);
}

TEST_F(Cli, PhotorealOfTheDefaultSceneWithSupersampling) {
  const std::string out = dir.file("x.png");
  const CommandResult r = run_cli("photoreal --default -o " + sh_quote(out) + " --supersample 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");
  const Image img = read_image(out);
  EXPECT_EQ(img.width(), 512);
  EXPECT_EQ(img.height(), 512);
}

TEST_F(Cli, QuietPrintsNothingOnStderr) {
  // stderr alone, to a file (run_cli's own 2>&1 then applies to `exit` only).
  const std::string err = dir.file("stderr.txt");
  const CommandResult r = run_cli("photoreal " + sh_quote(fast) + " -o " + sh_quote(dir.file("q.png")) + " -q 2>" +
                                  sh_quote(err) + "; exit $?");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(testing::read_text(err), "");
  EXPECT_EQ(r.output, "");
}

TEST_F(Cli, ProgressLinesWithoutQuietWhenNotATerminal) {
  const std::string err = dir.file("stderr.txt");
  const CommandResult r =
      run_cli("photoreal " + sh_quote(fast) + " -o " + sh_quote(dir.file("p.png")) + " 2>" + sh_quote(err) + "; exit $?");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string progress = testing::read_text(err);
  EXPECT_TRUE(contains(progress, "rendering")) << progress;
  EXPECT_TRUE(contains(progress, "wrote")) << progress;
  EXPECT_FALSE(contains(progress, "\r")) << "a bar (carriage returns) on a pipe:\n" << progress;
  EXPECT_FALSE(contains(progress, "\x1b[")) << "terminal escapes on a pipe:\n" << progress;

  const CommandResult g = run_cli("gbuffer " + sh_quote(fast) + " --out " + sh_quote(dir.file("g")));
  ASSERT_EQ(g.exit_code, 0) << g.output;
  EXPECT_TRUE(contains(g.output, "rendering")) << g.output;
}

struct BadCase {
  std::string name;
  std::string text;
  std::string where;  // expected in the message
};

TEST_F(Cli, BadScenesExitWithCode2AndLeaveNoOutput) {
  const std::vector<BadCase> cases = {
      {"resolution.json",
       R"({"camera": {"resolution": [0, 48]}, "object": {"sphere": {}},
           "material": {"brdf": {"model": "lafortune", "form": "ngan"}},
           "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})",
       "camera.resolution[0]"},
      {"lobe.json",
       R"({"camera": {"resolution": [64, 48]}, "object": {"sphere": {}},
           "material": {"brdf": {"model": "lafortune", "form": "ngan", "lobes": [{"cxy": -1, "cz": 1, "rho_s": 0.1}]}},
           "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})",
       "material.brdf.lobes[0]"},
      {"normalmap.json",
       R"({"camera": {"resolution": [64, 48]}, "object": {"sphere": {}},
           "material": {"brdf": {"model": "lafortune", "form": "ngan"}, "normal_map": "missing.png"},
           "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})",
       "material.normal_map"},
      {"overflow.json", "{\"camera\": {\"extent\": 1e999}}", "line 1, column 23"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir work;
    const std::string path = work.file(c.name);
    write_text(path, c.text);
    const std::string out_png = work.file("out.png");
    const std::string out_dir = work.file("gbuf");

    const CommandResult p = run_cli("photoreal " + sh_quote(path) + " -o " + sh_quote(out_png));
    EXPECT_EQ(p.exit_code, 2) << p.output;
    EXPECT_TRUE(contains(p.output, "inkmat: error: ")) << p.output;
    EXPECT_TRUE(contains(p.output, path + ": " + c.where + ": ")) << p.output;
    EXPECT_FALSE(contains(p.output, "internal error")) << p.output;
    EXPECT_FALSE(fs::exists(out_png));

    const CommandResult g = run_cli("gbuffer " + sh_quote(path) + " --out " + sh_quote(out_dir) + " -q");
    EXPECT_EQ(g.exit_code, 2) << g.output;
    EXPECT_TRUE(contains(g.output, "inkmat: error: ")) << g.output;
    EXPECT_TRUE(contains(g.output, path + ": " + c.where + ": ")) << g.output;
    EXPECT_FALSE(fs::exists(out_dir));

    // Nothing else appeared beside the scene (no temporaries either).
    EXPECT_EQ(entries(work.path()), std::set<std::string>{c.name});
  }
}

TEST_F(Cli, MissingSceneFileExitsWith2) {
  const std::string missing = dir.file("nope.json");
  const CommandResult r = run_cli("photoreal " + sh_quote(missing) + " -o " + sh_quote(dir.file("o.png")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "inkmat: error: " + missing)) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("o.png")));
}

TEST_F(Cli, SceneArgumentsMustBeOneOfFileOrDefault) {
  const CommandResult none = run_cli("photoreal -o " + sh_quote(dir.file("o.png")));
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_TRUE(contains(none.output, "inkmat: error:")) << none.output;
  const CommandResult both = run_cli("photoreal " + sh_quote(fast) + " --default -o " + sh_quote(dir.file("o.png")));
  EXPECT_EQ(both.exit_code, 2) << both.output;
  EXPECT_FALSE(fs::exists(dir.file("o.png")));
}

TEST_F(Cli, BadCommandLineValuesExitWith2) {
  const CommandResult ss = run_cli("photoreal " + sh_quote(fast) + " -o " + sh_quote(dir.file("o.png")) + " --supersample 0");
  EXPECT_EQ(ss.exit_code, 2) << ss.output;
  const CommandResult missing_out = run_cli("photoreal " + sh_quote(fast));
  EXPECT_EQ(missing_out.exit_code, 2) << missing_out.output;
  EXPECT_EQ(entries(dir.path()), inputs);
}

TEST_F(Cli, WrongOutputExtensionExitsWith2) {
  const std::string out = dir.file("out.jpg");
  const CommandResult r = run_cli("photoreal " + sh_quote(fast) + " -o " + sh_quote(out) + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "inkmat: error:")) << r.output;
  EXPECT_TRUE(contains(r.output, ".png or .exr")) << r.output;
  EXPECT_EQ(entries(dir.path()), inputs);
}

TEST_F(Cli, UnwritableOutputExitsWith2WithoutACrash) {
  // Under /proc nothing can be created; under a regular file there is no folder.
  const std::vector<std::string> photo_targets = {"/proc/inkmat-test-x.png", fast + "/x.png"};
  for (const std::string& target : photo_targets) {
    SCOPED_TRACE(target);
    const CommandResult r = run_cli("photoreal " + sh_quote(fast) + " -o " + sh_quote(target) + " -q");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, "inkmat: error: " + target)) << r.output;
    EXPECT_FALSE(contains(r.output, "internal error")) << r.output;
  }
  for (const std::string& target : {std::string("/proc/inkmat-test-gbuf"), fast + "/gbuf"}) {
    SCOPED_TRACE(target);
    const CommandResult r = run_cli("gbuffer " + sh_quote(fast) + " --out " + sh_quote(target) + " -q");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, "inkmat: error: " + target)) << r.output;
    EXPECT_FALSE(contains(r.output, "internal error")) << r.output;
  }
  EXPECT_EQ(entries(dir.path()), inputs);
}

TEST_F(Cli, GbufferIntoAnExistingFileExitsWith2) {
  const std::string file = dir.file("taken");
  write_text(file, "not a folder");
  const CommandResult r = run_cli("gbuffer " + sh_quote(fast) + " --out " + sh_quote(file) + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "inkmat: error: " + file)) << r.output;
  EXPECT_EQ(testing::read_text(file), "not a folder");
  EXPECT_EQ(entries(dir.path()), (std::set<std::string>{"small.json", "fast.json", "taken"}));
}

}  // namespace
}  // namespace inkmat

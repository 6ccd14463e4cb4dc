// The gallery (gallery/gallery.h): its plan covers every material and figure, the Fig. 13
// series rises in measured sharpness, a render writes what the pages link to, and bad
// command lines exit 2 without writing anything. The pages in a browser: gallery_browser_test.sh.
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <inkmat/core/error.h>
#include <inkmat/reports/gallery.h>
#include <inkmat/reports/gallery_pages.h>
#include <inkmat/material/presets.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;

std::set<std::string> ids_of_group(const GalleryPlan& plan, const std::string& group) {
  std::set<std::string> ids;
  for (const GalleryJob& j : plan.jobs)
    if (j.group == group) ids.insert(j.id);
  return ids;
}

TEST(Gallery, ThePlanHasEveryMaterialAndEveryFigure) {
  GalleryOptions o;
  const GalleryPlan plan = plan_gallery(o);
  const std::vector<std::string> names = material_preset_names();
  EXPECT_EQ(ids_of_group(plan, "material"), std::set<std::string>(names.begin(), names.end()));
  for (const GalleryJob& j : plan.jobs) {
    if (j.group != "material") continue;
    EXPECT_TRUE(j.figures && j.stipple && j.hatch) << j.id;
    EXPECT_EQ(j.scene.at("camera").at("resolution"), nlohmann::json({512, 512})) << j.id;
  }
  EXPECT_EQ(ids_of_group(plan, "fig11").size(), 2u);  // sky and studio without --envmaps
  EXPECT_EQ(ids_of_group(plan, "fig13").size(), 5u);
  EXPECT_EQ(ids_of_group(plan, "fig15"), (std::set<std::string>{"fig15-vase", "fig15-knot", "fig15-torus"}));
  // Every job's id is its own folder.
  std::set<std::string> all;
  for (const GalleryJob& j : plan.jobs) EXPECT_TRUE(all.insert(j.id).second) << j.id;
}

TEST(Gallery, RealProbesJoinFigure11WhenTheirFolderIsGiven) {
  INKMAT_REQUIRE_SHARED(dir, "envmaps");
  GalleryOptions o;
  o.envmaps_dir = dir;
  const GalleryPlan plan = plan_gallery(o);
  EXPECT_EQ(ids_of_group(plan, "fig11").size(), 4u);
}

TEST(Gallery, UnknownMaterialIsAnInputErrorWithASuggestion) {
  GalleryOptions o;
  o.materials = {"oak", "granit"};
  try {
    plan_gallery(o);
    FAIL() << "accepted an unknown material";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--materials");
    EXPECT_NE(std::string(e.what()).find("did you mean \"granite\""), std::string::npos) << e.what();
  }
}

TEST(Gallery, Figure13SeriesRisesInSharpnessAndWritesWhatItsPageLinks) {
  testing::TempDir dir;
  GalleryOptions o;
  o.resolution = testing::sanitized() ? 48 : 96;
  o.materials = {"lambert-white"};
  const GalleryPlan plan = plan_gallery(o);
  double previous = 0;
  int series = 0;
  for (const GalleryJob& j : plan.jobs) {
    if (j.group != "fig13") continue;
    const GalleryRender r = run_gallery_render(j, dir.path().string());
    const double sharpness = r.parameters.at("specular_sharpness").get<double>();
    EXPECT_GT(sharpness, previous) << j.id;
    previous = sharpness;
    ++series;
    for (const char* f : {"scene.json", "photoreal.png", "stipple.svg", "stipple.png", "parameters.json"})
      EXPECT_TRUE(fs::is_regular_file(fs::path(dir.path()) / "renders" / j.id / f)) << j.id << "/" << f;
    EXPECT_FALSE(fs::exists(fs::path(dir.path()) / "renders" / j.id / "hatch.png")) << "the series is stippled only";
  }
  EXPECT_EQ(series, 5);
}

TEST(Gallery, BadCommandLinesExitWith2AndWriteNothing) {
  testing::TempDir dir;
  const std::string out = dir.file("g");
  const auto unknown = testing::run_cli("gallery -q --out " + out + " --materials oak,granit");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("granite"), std::string::npos) << unknown.output;
  const auto missing_probes = testing::run_cli("gallery -q --out " + out + " --envmaps " + dir.file("nowhere"));
  EXPECT_EQ(missing_probes.exit_code, 2) << missing_probes.output;
  EXPECT_NE(missing_probes.output.find("--envmaps"), std::string::npos) << missing_probes.output;
  EXPECT_FALSE(fs::exists(out));
  testing::write_text(out, "a file");
  const auto onto_file = testing::run_cli("gallery -q --out " + out);
  EXPECT_EQ(onto_file.exit_code, 2) << onto_file.output;
  EXPECT_EQ(testing::read_text(out), "a file");
  const auto bad_size = testing::run_cli("gallery -q --out " + dir.file("h") + " --resolution 8");
  EXPECT_EQ(bad_size.exit_code, 2) << bad_size.output;
  EXPECT_FALSE(fs::exists(dir.file("h")));
}

}  // namespace
}  // namespace inkmat

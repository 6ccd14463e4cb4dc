// The resource budget (core/budget.h): sizes parse, a job over the budget is refused with what
// to lower, and the estimates agree with what the pipeline really takes.
#include <sys/resource.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include <inkmat/core/budget.h>
#include <inkmat/ink/engine.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

// Restores the process's budget after a test changes it.
struct BudgetGuard {
  ResourceBudget saved = resource_budget();
  ~BudgetGuard() { set_resource_budget(saved); }
};

TEST(MemorySize, ParsesBinaryUnitsAndPlainMegabytes) {
  EXPECT_EQ(parse_memory_size("4G", "f"), std::int64_t{4} << 30);
  EXPECT_EQ(parse_memory_size("4g", "f"), std::int64_t{4} << 30);
  EXPECT_EQ(parse_memory_size("512M", "f"), std::int64_t{512} << 20);
  EXPECT_EQ(parse_memory_size("512MB", "f"), std::int64_t{512} << 20);
  EXPECT_EQ(parse_memory_size("4096", "f"), std::int64_t{4096} << 20);
  EXPECT_EQ(parse_memory_size("1.5G", "f"), std::int64_t{3} << 29);
  EXPECT_EQ(parse_memory_size("2T", "f"), std::int64_t{2} << 40);
  for (const char* bad : {"", "G", "4x", "-4G", "1.5.2G", ".5G", "1M", "2000T", "4 G", "nan"})
    EXPECT_THROW(parse_memory_size(bad, "--max-memory"), InputError) << bad;
}

TEST(MemorySize, FormatsInTheUnitsItReads) {
  EXPECT_EQ(format_bytes(4.0 * (1 << 30)), "4.0 GiB");
  EXPECT_EQ(format_bytes(300.0 * (1 << 20)), "300 MiB");
  EXPECT_EQ(format_bytes(1e300), "more than a million TiB");
  EXPECT_EQ(format_seconds(90), "90 s");
  EXPECT_EQ(format_seconds(600), "10.0 min");
}

TEST(Budget, RefusesAJobOverItNamingTheLargestPartAndWhatToLower) {
  BudgetGuard guard;
  set_resource_budget({std::int64_t{1} << 30, 0});
  JobEstimate job;
  job.add("small part", 1e6, 0, "lower the small part");
  job.add("the big part", 2e9, 0, "lower the big part");
  try {
    enforce_budget(job, "scene.json", "camera");
    FAIL() << "not refused";
  } catch (const BudgetError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.json: camera: this needs about 1.9 GiB of memory, more than the budget of 1.0 GiB"),
              std::string::npos) << what;
    EXPECT_NE(what.find("the big part 1.9 GiB"), std::string::npos) << what;
    EXPECT_EQ(what.find("small part 1 MiB"), std::string::npos) << "a part under 5% is left out: " << what;
    EXPECT_NE(what.find("Lower the big part, or raise --max-memory"), std::string::npos) << what;
  }
  JobEstimate fits;
  fits.add("fits", 0.9e9, 0, "");
  EXPECT_NO_THROW(enforce_budget(fits, "", ""));
}

TEST(Budget, TimeBudgetRefusesSlowJobsWhenSet) {
  BudgetGuard guard;
  JobEstimate job;
  job.add("slow part", 0, 100, "lower it");
  set_resource_budget({std::int64_t{1} << 30, 0});
  EXPECT_NO_THROW(enforce_budget(job, "", ""));
  set_resource_budget({std::int64_t{1} << 30, 10});
  EXPECT_THROW(enforce_budget(job, "", ""), BudgetError);
}

// The pipeline refuses before it renders: with a budget below the view's estimate, nothing runs.
TEST(Budget, PipelineRefusesAViewOverTheBudgetBeforeRendering) {
  BudgetGuard guard;
  Scene scene = default_scene();
  scene.camera.width = scene.camera.height = 2048;
  const JobEstimate job = estimate_pipeline(scene);
  set_resource_budget({static_cast<std::int64_t>(job.bytes() / 2), 0});
  EXPECT_THROW(run_pipeline(scene), BudgetError);
}

// Properties: more pixels, more memory; a thinner pen, more marks (as 1 / pen² for stipples,
// 1 / pen for hatching line).
TEST(Budget, EstimatesGrowWithTheViewAndWithAThinnerPen) {
  Scene scene = default_scene();
  double previous = 0;
  for (int side : {256, 512, 1024, 4096}) {
    scene.camera.width = scene.camera.height = side;
    const double bytes = estimate_pipeline(scene).bytes();
    EXPECT_GT(bytes, previous) << side;
    previous = bytes;
  }
  Image coverage = Image::gray(64, 64, 0.5f);
  InkStyle stipple, hatch;
  hatch.marks = InkStyle::Marks::hatch;
  const double s1 = estimate_tone_marks(coverage, stipple, 2).marks, s2 = estimate_tone_marks(coverage, stipple, 1).marks;
  EXPECT_NEAR(s2 / s1, 4, 1e-9);
  const double h1 = estimate_tone_marks(coverage, hatch, 2).marks, h2 = estimate_tone_marks(coverage, hatch, 1).marks;
  EXPECT_NEAR(h2 / h1, 2, 1e-9);
  // A lighter tone takes fewer marks.
  EXPECT_LT(estimate_tone_marks(Image::gray(64, 64, 0.2f), stipple, 2).marks, s1);
}

// The stipple estimate is the engine's own count: the dots it places for a target tone
// (draw_tone_image: the coverage is 1 - tone everywhere, no gloss, no texture).
TEST(Budget, StippleEstimateIsTheNumberOfStipplesPlaced) {
  for (float tone : {0.2f, 0.6f, 0.9f}) {
    const Image image = Image::gray(160, 120, tone);
    InkStats stats;
    (void)draw_tone_image(image, InkStyle{}, &stats);
    const double estimate = estimate_tone_marks(Image::gray(160, 120, 1 - tone), InkStyle{}, stats.pen_width_px).marks;
    EXPECT_NEAR(estimate, stats.initial_tone_marks, 0.02 * stats.initial_tone_marks + 2) << "tone " << tone;
  }
}

// The estimate against the real peak (resident) memory of `inkmat render`: a bound, not far
// above. (Sanitizers inflate resident memory several times; measured in the Release build.)
TEST(Budget, RenderPeakMemoryIsWithinTheEstimate) {
  if (testing::sanitized()) GTEST_SKIP() << "AddressSanitizer's shadow memory inflates the resident size";
  for (int side : {512, 1536}) {
    testing::TempDir dir;
    const std::string command = std::string("'") + INKMAT_CLI + "' render -q --default --resolution " + std::to_string(side) +
                                " -o '" + dir.file("out.svg") + "' --png '" + dir.file("out.png") + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0);
    rusage usage{};
    getrusage(RUSAGE_CHILDREN, &usage);  // the largest child's peak so far: the larger render
    const double peak = static_cast<double>(usage.ru_maxrss) * 1024;
    Scene scene = default_scene();
    scene.camera.width = scene.camera.height = side;
    PipelineOptions options;
    options.supersample = 1;
    JobEstimate job = estimate_pipeline(scene, options);
    add_png_estimate(job, side, side, scene_style(scene).page, 0);
    EXPECT_GE(job.bytes(), peak) << side << "²: estimate " << format_bytes(job.bytes()) << ", peak " << format_bytes(peak);
    EXPECT_LE(job.bytes(), 2.0 * peak) << side << "²: estimate " << format_bytes(job.bytes()) << ", peak " << format_bytes(peak);
  }
}

}  // namespace
}  // namespace inkmat

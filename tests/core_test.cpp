// Core utilities: parallel_for, the planar Image and its wrapped bilinear sampling, the JSON
// reader's error reporting, and Frame::around.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <opencv2/imgproc.hpp>

#include <inkmat/core/blur.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/vec.h>

#include "test_support.h"

namespace inkmat {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ---------------------------------------------------------------------------------------
// parallel_for

// Caps the pool for one scope, as INKMAT_THREADS does for a process.
tbb::global_control at_most(std::size_t threads) {
  return tbb::global_control(tbb::global_control::max_allowed_parallelism, threads);
}

TEST(ParallelFor, ThreadCountFollowsTheLimitInForce) {
  const int machine = thread_count();
  EXPECT_GE(machine, 1);
  EXPECT_GE(thread_slot_count(), machine);
  {
    const auto one = at_most(1);
    EXPECT_EQ(thread_count(), 1);
    // Only the calling thread runs the chunks.
    std::atomic<int> others{0};
    const auto caller = std::this_thread::get_id();
    parallel_for(64, 1, [&](std::size_t, std::size_t, int) {
      if (std::this_thread::get_id() != caller) others.fetch_add(1);
    });
    EXPECT_EQ(others.load(), 0);
  }
  {
    const auto two = at_most(2);
    EXPECT_EQ(thread_count(), std::min(machine, 2));
  }
  EXPECT_EQ(thread_count(), machine);
}

TEST(ParallelFor, CoversTheRangeExactlyOnceInFixedChunks) {
  const std::size_t sizes[] = {0, 1, 2, 3, 7, 64, 100, 1000, 4097, 100003};
  const std::size_t grains[] = {0, 1, 3, 64, 1000, 1u << 20};
  for (std::size_t n : sizes) {
    for (std::size_t grain : grains) {
      std::vector<std::atomic<int>> hits(n);
      for (auto& h : hits) h.store(0);
      const std::size_t g = std::max<std::size_t>(1, grain);
      std::atomic<int> bad_chunks{0}, bad_threads{0}, calls{0};
      parallel_for(n, grain, [&](std::size_t b, std::size_t e, int t) {
        calls.fetch_add(1);
        // Chunk c is exactly [c g, min(n, (c + 1) g)), whatever the thread count.
        if (b % g != 0 || e != std::min(n, b + g)) bad_chunks.fetch_add(1);
        if (t < 0 || t >= thread_slot_count()) bad_threads.fetch_add(1);
        for (std::size_t i = b; i < e && i < n; ++i) hits[i].fetch_add(1);
      });
      SCOPED_TRACE("n=" + std::to_string(n) + " grain=" + std::to_string(grain));
      EXPECT_EQ(bad_chunks.load(), 0);
      EXPECT_EQ(bad_threads.load(), 0);
      std::size_t wrong = 0;
      for (std::size_t i = 0; i < n; ++i) wrong += hits[i].load() != 1;
      EXPECT_EQ(wrong, 0u);
      EXPECT_EQ(static_cast<std::size_t>(calls.load()), (n + g - 1) / g);
    }
  }
}

TEST(ParallelFor, ChunksAreTheSameAtOneAndTwoThreads) {
  auto chunks_at = [](std::size_t threads) {
    const auto limit = at_most(threads);
    std::mutex m;
    std::vector<std::pair<std::size_t, std::size_t>> chunks;
    parallel_for(1000, 64, [&](std::size_t b, std::size_t e, int) {
      std::lock_guard<std::mutex> lock(m);
      chunks.emplace_back(b, e);
    });
    std::sort(chunks.begin(), chunks.end());
    return chunks;
  };
  const auto serial = chunks_at(1);
  ASSERT_EQ(serial.size(), 16u);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(serial[i].first, i * 64);
    EXPECT_EQ(serial[i].second, std::min<std::size_t>(1000, i * 64 + 64));
  }
  EXPECT_EQ(chunks_at(2), serial);
}

TEST(ParallelFor, NoTwoRunningChunksOfALoopShareAThreadIndexEvenWhenNested) {
  // Per-thread scratch is safe only if a thread waiting inside a chunk (for a nested loop)
  // never starts another chunk of the same loop. Each loop marks its indices in use. Eight
  // threads (more than this machine's cores, on purpose): with two, the thieves take the
  // outer loop's chunks first and the clash this looks for hardly ever arises.
  const auto eight = at_most(8);
  tbb::task_arena arena(8);
  std::atomic<int> clashes{0}, inner_chunks{0};
  arena.execute([&] {
    ASSERT_EQ(thread_slot_count(), 8);
    auto mark = [&](std::vector<std::atomic<int>>& in_use, int t) {
      if (in_use[static_cast<std::size_t>(t)].fetch_add(1) != 0) clashes.fetch_add(1);
    };
    for (int repeat = 0; repeat < 10; ++repeat) {
      std::vector<std::atomic<int>> outer(8);
      for (auto& u : outer) u.store(0);
      parallel_for(64, 1, [&](std::size_t b, std::size_t, int t) {
        mark(outer, t);
        std::vector<std::atomic<int>> inner(8);
        for (auto& u : inner) u.store(0);
        parallel_for(1 + (b % 4) * 8, 1, [&](std::size_t, std::size_t, int ti) {
          mark(inner, ti);
          std::this_thread::sleep_for(std::chrono::microseconds(300));
          inner_chunks.fetch_add(1);
          inner[static_cast<std::size_t>(ti)].fetch_sub(1);
        });
        outer[static_cast<std::size_t>(t)].fetch_sub(1);
      });
    }
  });
  EXPECT_EQ(clashes.load(), 0);
  EXPECT_EQ(inner_chunks.load(), 10 * 16 * (1 + 9 + 17 + 25));
}

TEST(ParallelFor, RowsCoverEveryRowOnce) {
  for (int height : {0, 1, 5, 97, 480}) {
    for (int tile : {1, 4, 16, 1000}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(height));
      for (auto& h : hits) h.store(0);
      parallel_for_rows(height, tile, [&](int y0, int y1, int) {
        for (int y = y0; y < y1; ++y) hits[static_cast<std::size_t>(y)].fetch_add(1);
      });
      for (int y = 0; y < height; ++y) ASSERT_EQ(hits[static_cast<std::size_t>(y)].load(), 1) << "height " << height << " tile " << tile;
    }
  }
}

TEST(ParallelFor, PropagatesAnExceptionFromAWorker) {
  // Thrown from a late chunk (likely a worker thread), from the first chunk, and from a
  // loop of a single chunk.
  for (std::size_t bad : {std::size_t{0}, std::size_t{517}, std::size_t{9999}}) {
    std::atomic<int> after{0};
    try {
      parallel_for(10000, 16, [&](std::size_t b, std::size_t e, int) {
        if (bad >= b && bad < e) throw std::runtime_error("boom at " + std::to_string(bad));
        after.fetch_add(1);
      });
      ADD_FAILURE() << "no exception for item " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "boom at " + std::to_string(bad));
    }
  }
  EXPECT_THROW(parallel_for(5, 100, [](std::size_t, std::size_t, int) { throw std::logic_error("serial"); }),
               std::logic_error);
  // Every chunk throwing: exactly one exception comes out, and the call returns.
  EXPECT_THROW(parallel_for(1000, 1, [](std::size_t, std::size_t, int) { throw std::out_of_range("all"); }),
               std::out_of_range);
  // From a loop nested in a loop, at one thread and at two.
  for (std::size_t threads : {1u, 2u}) {
    const auto limit = at_most(threads);
    EXPECT_THROW(parallel_for(8, 1,
                              [](std::size_t b, std::size_t, int) {
                                parallel_for(100, 10, [&](std::size_t ib, std::size_t, int) {
                                  if (b == 5 && ib == 70) throw std::invalid_argument("nested");
                                });
                              }),
                 std::invalid_argument)
        << threads << " threads";
  }
  // The first error stops the loop: after chunk 0 throws, most of the 10000 chunks never start.
  {
    std::atomic<int> started{0};
    EXPECT_THROW(parallel_for(10000, 1,
                              [&](std::size_t b, std::size_t, int) {
                                started.fetch_add(1);
                                if (b == 0) throw std::runtime_error("first");
                                std::this_thread::sleep_for(std::chrono::microseconds(20));
                              }),
                 std::runtime_error);
    EXPECT_LT(started.load(), 1000);
  }
  // Still usable afterwards.
  std::atomic<std::size_t> sum{0};
  parallel_for(100, 7, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t i = b; i < e; ++i) sum.fetch_add(i);
  });
  EXPECT_EQ(sum.load(), 4950u);
}

TEST(ParallelFor, DeterministicReductionMatchesSerial) {
  // Per-item results written to their own slot, then reduced in index order: the result may
  // not depend on which thread ran which chunk (thread_count() is cached, so the thread count
  // itself cannot be varied here; the serial reference stands in for INKMAT_THREADS=1).
  const std::size_t n = 50000;
  auto item = [](std::size_t i) { return std::sin(0.001 * static_cast<double>(i)) / (1.0 + static_cast<double>(i)); };
  double serial = 0;
  for (std::size_t i = 0; i < n; ++i) serial += item(i);
  for (std::size_t grain : {1u, 37u, 1000u, 100000u}) {
    for (int repeat = 0; repeat < 3; ++repeat) {
      std::vector<double> slots(n, std::nan(""));
      parallel_for(n, grain, [&](std::size_t b, std::size_t e, int) {
        for (std::size_t i = b; i < e; ++i) slots[i] = item(i);
      });
      double total = 0;
      for (double v : slots) total += v;
      EXPECT_EQ(total, serial) << "grain " << grain;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Image

TEST(Image, PlanarLayout) {
  Image img(4, 3, {"R", "G", "B"});
  ASSERT_EQ(img.channels(), 3);
  ASSERT_EQ(img.pixel_count(), 12u);
  ASSERT_EQ(img.data().size(), 36u);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) img.at(x, y, c) = static_cast<float>(100 * c + 10 * y + x);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(img.plane(c), img.data().data() + static_cast<std::ptrdiff_t>(c) * 12);
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) {
        const float want = static_cast<float>(100 * c + 10 * y + x);
        EXPECT_EQ(img.plane(c)[y * 4 + x], want);
        EXPECT_EQ(img.data()[static_cast<std::size_t>((c * 3 + y) * 4 + x)], want);
      }
  }
  const Image& cimg = img;
  EXPECT_EQ(cimg.plane(2)[0], 200.0f);
  EXPECT_EQ(img.rgb_at(3, 2), Vec3(23, 123, 223));
  img.set_rgb(1, 1, {0.5, 0.25, 0.125});
  EXPECT_EQ(img.at(1, 1, 0), 0.5f);
  EXPECT_EQ(img.at(1, 1, 1), 0.25f);
  EXPECT_EQ(img.at(1, 1, 2), 0.125f);
  EXPECT_EQ(Image::rgb(2, 2).channel_names(), (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_EQ(Image::gray(2, 2).channel_names(), (std::vector<std::string>{"Y"}));
  EXPECT_EQ(Image::rgb(2, 2, 0.5f).at(1, 1, 2), 0.5f);
  EXPECT_TRUE(Image().empty());
  EXPECT_TRUE(Image::gray(0, 5).empty());
  EXPECT_THROW(Image(-1, 2, {"Y"}), std::logic_error);
}

TEST(Image, GrayRgbAtRepeatsTheChannel) {
  Image g = Image::gray(2, 1);
  g.at(1, 0) = 0.75f;
  EXPECT_EQ(g.rgb_at(1, 0), Vec3(0.75, 0.75, 0.75));
  EXPECT_EQ(g.sample_rgb_wrap(0.75, 0.5), Vec3(0.75, 0.75, 0.75));
}

/// A 5x4 RGB image with distinct values per texel and channel.
Image test_pattern() {
  Image img = Image::rgb(5, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) img.set_rgb(x, y, {1.0 + x + 10.0 * y, 0.5 * x - y, static_cast<double>(x * y)});
  return img;
}

void expect_near_vec(const Vec3& a, const Vec3& b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

double u_centre(const Image& img, int x) { return (x + 0.5) / img.width(); }
double v_centre(const Image& img, int y) { return 1.0 - (y + 0.5) / img.height(); }  // v = 0 is the bottom

TEST(ImageSample, TexelCentresReturnTexelValues) {
  const Image img = test_pattern();
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      expect_near_vec(img.sample_rgb_wrap(u_centre(img, x), v_centre(img, y)), img.rgb_at(x, y), 1e-12,
                      "texel " + std::to_string(x) + "," + std::to_string(y));
}

TEST(ImageSample, VZeroIsTheBottomRow) {
  const Image img = test_pattern();
  const int bottom = img.height() - 1;
  expect_near_vec(img.sample_rgb_wrap(u_centre(img, 2), 0.5 / img.height()), img.rgb_at(2, bottom), 1e-12, "bottom");
  expect_near_vec(img.sample_rgb_wrap(u_centre(img, 2), 1.0 - 0.5 / img.height()), img.rgb_at(2, 0), 1e-12, "top");
}

TEST(ImageSample, BilinearMidpointsAreAverages) {
  const Image img = test_pattern();
  const double v1 = v_centre(img, 1);
  // Halfway between the centres of columns 1 and 2 of row 1.
  expect_near_vec(img.sample_rgb_wrap(2.0 / img.width(), v1), (img.rgb_at(1, 1) + img.rgb_at(2, 1)) * 0.5, 1e-12, "u mid");
  // Halfway between rows 1 and 2 (v decreases downwards).
  expect_near_vec(img.sample_rgb_wrap(u_centre(img, 3), 1.0 - 2.0 / img.height()),
                  (img.rgb_at(3, 1) + img.rgb_at(3, 2)) * 0.5, 1e-12, "v mid");
  // The corner shared by texels (1,1), (2,1), (1,2), (2,2).
  expect_near_vec(img.sample_rgb_wrap(2.0 / img.width(), 1.0 - 2.0 / img.height()),
                  (img.rgb_at(1, 1) + img.rgb_at(2, 1) + img.rgb_at(1, 2) + img.rgb_at(2, 2)) * 0.25, 1e-12, "corner");
  // A quarter of the way: 3/4 of the nearer texel.
  expect_near_vec(img.sample_rgb_wrap((1.5 + 0.25) / img.width(), v1), img.rgb_at(1, 1) * 0.75 + img.rgb_at(2, 1) * 0.25,
                  1e-12, "u quarter");
}

TEST(ImageSample, WrapsAround) {
  const Image img = test_pattern();
  const double eps = 1e-9;
  const double v2 = v_centre(img, 2);
  // u = 1 + eps is u = eps: between the last and the first column, almost half and half.
  const Vec3 seam = (img.rgb_at(img.width() - 1, 2) + img.rgb_at(0, 2)) * 0.5;
  expect_near_vec(img.sample_rgb_wrap(1.0 + eps, v2), seam, 1e-6, "u = 1 + eps");
  expect_near_vec(img.sample_rgb_wrap(0.0, v2), seam, 1e-12, "u = 0");
  expect_near_vec(img.sample_rgb_wrap(1.0 + eps, v2), img.sample_rgb_wrap(eps, v2), 1e-9, "period in u");
  // Whole periods in u and v, positive and negative.
  for (double du : {-2.0, -1.0, 1.0, 3.0})
    for (double dv : {-1.0, 2.0})
      expect_near_vec(img.sample_rgb_wrap(0.3 + du, 0.7 + dv), img.sample_rgb_wrap(0.3, 0.7), 1e-9,
                      "period du=" + std::to_string(du) + " dv=" + std::to_string(dv));
  // Negative v: the centre of the top row seen from below the bottom edge.
  expect_near_vec(img.sample_rgb_wrap(u_centre(img, 1), -0.5 / img.height()), img.rgb_at(1, 0), 1e-12, "v < 0");
  // v = 0 exactly lies between the bottom row and (wrapped) the top row.
  expect_near_vec(img.sample_rgb_wrap(u_centre(img, 4), 0.0), (img.rgb_at(4, img.height() - 1) + img.rgb_at(4, 0)) * 0.5,
                  1e-12, "v = 0");
  // Corner wrap: (0, 0) averages the four corner texels.
  const int w = img.width() - 1, h = img.height() - 1;
  expect_near_vec(img.sample_rgb_wrap(0, 0), (img.rgb_at(0, 0) + img.rgb_at(w, 0) + img.rgb_at(0, h) + img.rgb_at(w, h)) * 0.25,
                  1e-12, "corner wrap");
}

// ---------------------------------------------------------------------------------------
// JSON reader

TEST(EditDistance, KnownValues) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("sitting", "kitten"), 3u);
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("same", "same"), 0u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("resolutoin", "resolution"), 2u);
  EXPECT_EQ(edit_distance("a", "b"), 1u);
}

TEST(ClosestMatch, SuggestsNearKeysOnly) {
  const std::vector<std::string> keys = {"camera", "resolution", "samples", "seed", "environment"};
  EXPECT_EQ(closest_match("resolutoin", keys), "resolution");
  EXPECT_EQ(closest_match("resolution", keys), "resolution");
  EXPECT_EQ(closest_match("sed", keys), "seed");
  EXPECT_EQ(closest_match("enviroment", keys), "environment");
  EXPECT_EQ(closest_match("zzz", keys), "");
  EXPECT_EQ(closest_match("totally-unrelated", keys), "");
  EXPECT_EQ(closest_match("anything", {}), "");
}

/// Runs f, expecting an InputError; returns it (fails the test if none or another type).
template <typename F>
InputError expect_input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got " << e.what();
    return InputError("", "", "");
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return InputError("", "", "");
}

const char* kScene = R"({
  "camera": {"fov": 40, "resolutoin": [640, 480], "position": [0, 0, 0]},
  "material": {"brdf": {"lobes": [{"n": -3, "cxy": 0.5}], "rho_d": [0.1, 2, 0.3]}, "weight": 1.5, "zzz": 1},
  "light": {"direction": [0, 0, 0], "up": [0, 0, 2], "color": 0.5, "tint": [0.1, 0.2, 0.3], "bad": [1, 2]}
})";

struct Doc {
  nlohmann::json json = parse_json_text(kScene, "scene.json");
  JsonNode root{json, "scene.json", ""};
};

TEST(JsonNodeErrors, MissingKeyNamesTheKeyAndPath) {
  Doc d;
  const JsonNode cam = d.root.at("camera");
  EXPECT_EQ(cam.path(), "camera");
  const InputError e = expect_input_error([&] { cam.at("resolution"); });
  EXPECT_EQ(e.file(), "scene.json");
  EXPECT_EQ(e.where(), "camera");
  EXPECT_TRUE(contains(e.what(), "'resolution'")) << e.what();
  EXPECT_TRUE(contains(e.what(), "missing")) << e.what();
  EXPECT_TRUE(contains(e.what(), "scene.json: camera: ")) << e.what();
  // At the top level the place is named as such.
  const InputError top = expect_input_error([&] { d.root.at("render"); });
  EXPECT_EQ(top.where(), "(top level)");
  EXPECT_TRUE(contains(top.what(), "'render'")) << top.what();
  // Nested paths go through arrays.
  const JsonNode lobe0 = d.root.at("material").at("brdf").at("lobes").element(0);
  EXPECT_EQ(lobe0.path(), "material.brdf.lobes[0]");
  const InputError deep = expect_input_error([&] { lobe0.at("cz"); });
  EXPECT_EQ(deep.where(), "material.brdf.lobes[0]");
  EXPECT_TRUE(contains(deep.what(), "'cz'")) << deep.what();
}

TEST(JsonNodeErrors, UnknownKeyGetsDidYouMean) {
  Doc d;
  const JsonNode cam = d.root.at("camera");
  EXPECT_FALSE(cam.get("resolution").has_value());
  EXPECT_EQ(cam.at("fov").as_number(), 40.0);
  EXPECT_TRUE(cam.has("position"));
  const InputError e = expect_input_error([&] { cam.finish(); });
  EXPECT_EQ(e.file(), "scene.json");
  EXPECT_EQ(e.where(), "camera");
  EXPECT_TRUE(contains(e.what(), "unknown key 'resolutoin'")) << e.what();
  EXPECT_TRUE(contains(e.what(), "did you mean 'resolution'")) << e.what();

  // No near match: the known keys are listed instead.
  const JsonNode mat = d.root.at("material");
  mat.at("brdf");
  mat.get("weight");
  const InputError f = expect_input_error([&] { mat.finish(); });
  EXPECT_EQ(f.where(), "material");
  EXPECT_TRUE(contains(f.what(), "unknown key 'zzz'")) << f.what();
  EXPECT_FALSE(contains(f.what(), "did you mean")) << f.what();
  EXPECT_TRUE(contains(f.what(), "brdf")) << f.what();
  EXPECT_TRUE(contains(f.what(), "weight")) << f.what();

  // Once every key was read, finish() accepts.
  const JsonNode light = d.root.at("light");
  for (const char* k : {"direction", "up", "color", "tint", "bad"}) light.get(k);
  EXPECT_NO_THROW(light.finish());
}

TEST(JsonNodeErrors, NumberRangesAreNamed) {
  Doc d;
  const JsonNode lobe0 = d.root.at("material").at("brdf").at("lobes").element(0);
  const InputError e = expect_input_error([&] { lobe0.at("n").as_number(NumberRange::positive()); });
  EXPECT_EQ(e.file(), "scene.json");
  EXPECT_EQ(e.where(), "material.brdf.lobes[0].n");
  EXPECT_TRUE(contains(e.what(), "a positive number")) << e.what();
  EXPECT_TRUE(contains(e.what(), "-3")) << e.what();

  const InputError w = expect_input_error([&] { d.root.at("material").at("weight").as_number(NumberRange::unit()); });
  EXPECT_EQ(w.where(), "material.weight");
  EXPECT_TRUE(contains(w.what(), "[0, 1]")) << w.what();
  EXPECT_TRUE(contains(w.what(), "1.5")) << w.what();

  const InputError c = expect_input_error([&] { lobe0.at("cxy").as_number(NumberRange::closed(-2, -0.25)); });
  EXPECT_TRUE(contains(c.what(), "[-2, -0.25]")) << c.what();

  const InputError nn = expect_input_error([&] { lobe0.at("n").as_number(NumberRange::non_negative()); });
  EXPECT_TRUE(contains(nn.what(), "a non-negative number")) << nn.what();

  const InputError s = expect_input_error([&] { d.root.at("camera").at("position").as_number(); });
  EXPECT_EQ(s.where(), "camera.position");
  EXPECT_TRUE(contains(s.what(), "a finite number")) << s.what();

  // In range: accepted, boundaries included for closed ranges.
  EXPECT_EQ(lobe0.at("cxy").as_number(NumberRange::unit()), 0.5);
  EXPECT_EQ(lobe0.at("n").as_number(NumberRange::closed(-3, 0)), -3.0);
  NumberRange open_low = NumberRange::closed(-3, 0);
  open_low.min_exclusive = true;
  EXPECT_THROW(lobe0.at("n").as_number(open_low), InputError);
  EXPECT_TRUE(contains(open_low.describe(), "(-3, 0]")) << open_low.describe();
}

TEST(JsonNodeErrors, DirectionsMustHaveLength) {
  Doc d;
  const JsonNode light = d.root.at("light");
  const InputError e = expect_input_error([&] { light.at("direction").as_direction(); });
  EXPECT_EQ(e.where(), "light.direction");
  EXPECT_TRUE(contains(e.what(), "non-zero length")) << e.what();
  EXPECT_EQ(light.at("up").as_direction(), Vec3(0, 0, 1));
  const InputError b = expect_input_error([&] { light.at("bad").as_direction(); });
  EXPECT_EQ(b.where(), "light.bad");
  EXPECT_EQ(light.at("tint").as_vec3(), Vec3(0.1, 0.2, 0.3));
}

TEST(JsonNodeErrors, Colors) {
  Doc d;
  const JsonNode light = d.root.at("light");
  EXPECT_EQ(light.at("color").as_color(NumberRange::unit()), Vec3(0.5, 0.5, 0.5));
  EXPECT_EQ(light.at("tint").as_color(NumberRange::unit()), Vec3(0.1, 0.2, 0.3));
  const InputError e = expect_input_error([&] { d.root.at("material").at("brdf").at("rho_d").as_color(NumberRange::unit()); });
  EXPECT_EQ(e.file(), "scene.json");
  EXPECT_EQ(e.where(), "material.brdf.rho_d[1]");
  EXPECT_TRUE(contains(e.what(), "[0, 1]")) << e.what();
  EXPECT_TRUE(contains(e.what(), "2")) << e.what();
  const InputError n = expect_input_error([&] { d.root.at("material").at("weight").as_color(NumberRange::unit()); });
  EXPECT_EQ(n.where(), "material.weight");
  const InputError s = expect_input_error([&] { light.at("bad").as_color(NumberRange::unit()); });
  EXPECT_EQ(s.where(), "light.bad");
  EXPECT_TRUE(contains(s.what(), "[r, g, b]")) << s.what();
  // Defaults when absent; the value when present.
  EXPECT_EQ(light.color_or("missing", {0.1, 0.1, 0.1}, NumberRange::unit()), Vec3(0.1, 0.1, 0.1));
  EXPECT_EQ(light.color_or("color", {0.1, 0.1, 0.1}, NumberRange::unit()), Vec3(0.5, 0.5, 0.5));
}

TEST(JsonNodeErrors, WrongTypesAndEnums) {
  Doc d;
  const InputError o = expect_input_error([&] { d.root.at("camera").at("fov").at("x"); });
  EXPECT_EQ(o.where(), "camera.fov");
  EXPECT_TRUE(contains(o.what(), "expected an object")) << o.what();
  const nlohmann::json j = parse_json_text(R"({"form": "ngna", "count": 2.5, "flag": 1})", "m.json");
  const JsonNode r(j, "m.json", "");
  const InputError en = expect_input_error([&] { r.at("form").as_enum({"ngan", "classic"}); });
  EXPECT_EQ(en.where(), "form");
  EXPECT_TRUE(contains(en.what(), "did you mean \"ngan\"")) << en.what();
  const InputError in = expect_input_error([&] { r.at("count").as_int(0, 10); });
  EXPECT_TRUE(contains(in.what(), "an integer in [0, 10]")) << in.what();
  EXPECT_THROW(r.at("flag").as_bool(), InputError);
  EXPECT_THROW(r.at("flag").as_string(), InputError);
}

TEST(ParseJson, MalformedJsonReportsTheLine) {
  const std::string text = "{\n  \"a\": 1,\n  \"b\": ]\n}\n";
  const InputError e = expect_input_error([&] { parse_json_text(text, "broken.json"); });
  EXPECT_EQ(e.file(), "broken.json");
  EXPECT_TRUE(contains(e.where(), "line 3")) << e.where();
  EXPECT_TRUE(contains(e.what(), "broken.json: line 3")) << e.what();
  EXPECT_TRUE(contains(e.what(), "malformed JSON")) << e.what();

  const InputError first = expect_input_error([&] { parse_json_text("{oops}", "one.json"); });
  EXPECT_TRUE(contains(first.where(), "line 1")) << first.where();

  const InputError truncated = expect_input_error([&] { parse_json_text("{\n\"a\": [1, 2,\n", "t.json"); });
  EXPECT_TRUE(contains(truncated.where(), "line ")) << truncated.where();

  EXPECT_EQ(parse_json_text("{\"x\": [1, 2]}", "ok.json")["x"][1], 2);
}

TEST(ParseJson, MissingFileIsAnInputError) {
  const ::inkmat::testing::TempDir dir;
  const InputError e = expect_input_error([&] { parse_json_file(dir.file("absent.json")); });
  EXPECT_EQ(e.file(), dir.file("absent.json"));
  ::inkmat::testing::write_text(dir.file("bad.json"), "[1,\n2,\n,3]");
  const InputError b = expect_input_error([&] { parse_json_file(dir.file("bad.json")); });
  EXPECT_EQ(b.file(), dir.file("bad.json"));
  EXPECT_TRUE(contains(b.where(), "line 3")) << b.where();
}

// ---------------------------------------------------------------------------------------
// Frame

void expect_orthonormal_right_handed(const Vec3& n) {
  const Frame f = Frame::around(n);
  const std::string what = "n=(" + std::to_string(n.x) + "," + std::to_string(n.y) + "," + std::to_string(n.z) + ")";
  EXPECT_EQ(f.n, n) << what;
  EXPECT_NEAR(length(f.t), 1.0, 1e-12) << what;
  EXPECT_NEAR(length(f.b), 1.0, 1e-12) << what;
  EXPECT_NEAR(dot(f.t, f.b), 0.0, 1e-12) << what;
  EXPECT_NEAR(dot(f.t, f.n), 0.0, 1e-12) << what;
  EXPECT_NEAR(dot(f.b, f.n), 0.0, 1e-12) << what;
  // Right-handed: t x b = n.
  const Vec3 c = cross(f.t, f.b);
  EXPECT_NEAR(c.x, n.x, 1e-12) << what;
  EXPECT_NEAR(c.y, n.y, 1e-12) << what;
  EXPECT_NEAR(c.z, n.z, 1e-12) << what;
  // to_local inverts to_world.
  const Vec3 v{0.3, -0.5, 0.8};
  const Vec3 back = f.to_local(f.to_world(v));
  EXPECT_NEAR(back.x, v.x, 1e-12) << what;
  EXPECT_NEAR(back.y, v.y, 1e-12) << what;
  EXPECT_NEAR(back.z, v.z, 1e-12) << what;
  EXPECT_NEAR(f.to_local(n).z, 1.0, 1e-12) << what;
}

TEST(Frame, OrthonormalRightHandedAroundAnyUnitVector) {
  for (const Vec3& n : {Vec3{0, 0, 1}, Vec3{0, 0, -1}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{-1, 0, 0}, Vec3{0, -1, 0},
                        Vec3{1, 0, -0.0}, normalize(Vec3{1e-9, 0, -1}), normalize(Vec3{0, 1e-12, -1}),
                        normalize(Vec3{1e-9, 1e-9, 1})})
    expect_orthonormal_right_handed(n);
  std::mt19937_64 g(7);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 n = normalize(Vec3{gauss(g), gauss(g), gauss(g)});
    expect_orthonormal_right_handed(n);
    if (HasFailure()) break;
  }
}

}  // namespace
}  // namespace inkmat

namespace inkmat {
namespace {

// Large planes are blurred in bands on both cores: bit for bit what one OpenCV call gives, for
// every border rule, small and wide kernels, sizes that do not divide into bands, both forms.
TEST(Blur, BandsOnBothCoresAreOneCallBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(0, 1);
  for (const auto& [w, h] : {std::pair{1500, 1001}, std::pair{1024, 1300}}) {
    std::vector<float> plane(static_cast<std::size_t>(w) * h);
    for (float& v : plane) v = value(rng);
    for (const BlurBorder border : {BlurBorder::reflect, BlurBorder::replicate, BlurBorder::zero})
      for (const double sigma : {1.0, 4.0, 40.0}) {
        const int radius = static_cast<int>(std::ceil(4 * sigma));
        std::vector<float> one = plane;
        cv::Mat m(h, w, CV_32F, one.data());
        const int rule = border == BlurBorder::replicate ? cv::BORDER_REPLICATE
                         : border == BlurBorder::zero    ? cv::BORDER_CONSTANT
                                                         : cv::BORDER_REFLECT;
        cv::GaussianBlur(m, m, cv::Size(2 * radius + 1, 2 * radius + 1), sigma, sigma, rule);
        std::vector<float> in_place = plane, into(plane.size());
        gaussian_blur_plane(in_place.data(), w, h, sigma, {border});
        gaussian_blur_plane(plane.data(), into.data(), w, h, sigma, {border});
        EXPECT_TRUE(in_place == one) << w << "x" << h << " sigma " << sigma;
        EXPECT_TRUE(into == one) << w << "x" << h << " sigma " << sigma;
      }
  }
}

}  // namespace
}  // namespace inkmat

// The cache of derived images (core/cache.h): entries round-trip through memory and the
// folder exactly, a corrupt file is detected and computed again, the folder keeps to its size
// limit by dropping the least recently used, concurrent writers of one key are safe, and a
// render through the cache gives the same maps as one without it; a light probe is decoded
// once per content, and a bad one is never cached.
#include <inkmat/core/cache.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>

#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/environment.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;

Image pattern(int w, int h, float offset) {
  Image img(w, h, {"R", "G"});
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = offset + 0.25f * static_cast<float>(i);
  return img;
}

std::vector<fs::path> entries(const std::string& folder) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    if (e.path().extension() == ".inkmatcache") files.push_back(e.path());
  return files;
}

/// Each test its own folder and a clean memory cache; the folder is switched off after.
class Cache : public ::testing::Test {
 protected:
  void SetUp() override { set_memory_cache_limit(0); }
  void TearDown() override {
    set_cache_folder("", 0);
    set_memory_cache_limit(0);
  }
  testing::TempDir dir;
};

TEST_F(Cache, KeysDependOnEveryInputAndItsOrder) {
  const CacheKey a = CacheKeyBuilder("k", 1).add(1.0).add(std::string_view("x")).key();
  EXPECT_EQ(a, CacheKeyBuilder("k", 1).add(1.0).add(std::string_view("x")).key());
  EXPECT_NE(a, CacheKeyBuilder("k", 2).add(1.0).add(std::string_view("x")).key()) << "the version";
  EXPECT_NE(a, CacheKeyBuilder("j", 1).add(1.0).add(std::string_view("x")).key()) << "the kind";
  EXPECT_NE(a, CacheKeyBuilder("k", 1).add(std::string_view("x")).add(1.0).key()) << "the order";
  Image big = pattern(64, 64, 0), other = big;
  other.data()[4000] += 1e-3f;
  EXPECT_NE(CacheKeyBuilder("k", 1).add(big).key(), CacheKeyBuilder("k", 1).add(other).key()) << "one texel";
  EXPECT_EQ(a.hex().size(), 32u);
}

TEST_F(Cache, EntriesComeBackExactlyFromTheFolderAndFromMemory) {
  set_cache_folder(dir.file("cache"), 1 << 30);
  const CacheKey key = CacheKeyBuilder("test-roundtrip", 1).key();
  int computed = 0;
  const auto make = [&] {
    ++computed;
    return std::vector<Image>{pattern(17, 9, 0.5f), pattern(3, 2, -7)};
  };
  const CacheStats before = cache_stats();
  const std::vector<Image> first = cached_images(key, make);
  const std::vector<Image> second = cached_images(key, make);  // from the folder
  EXPECT_EQ(computed, 1);
  ASSERT_EQ(second.size(), 2u);
  EXPECT_EQ(second[0], first[0]);
  EXPECT_EQ(second[1], first[1]);
  EXPECT_EQ(cache_stats().folder_hits, before.folder_hits + 1);
  set_memory_cache_limit(1 << 20);
  (void)cached_images(key, make);
  const std::vector<Image> from_memory = cached_images(key, make);
  EXPECT_EQ(from_memory[0], first[0]);
  EXPECT_EQ(cache_stats().memory_hits, before.memory_hits + 1);
  EXPECT_EQ(computed, 1);
}

TEST_F(Cache, ACorruptEntryIsDetectedAndComputedAgain) {
  set_cache_folder(dir.file("cache"), 1 << 30);
  const CacheKey key = CacheKeyBuilder("test-corrupt", 1).key();
  int computed = 0;
  const auto make = [&] {
    ++computed;
    return std::vector<Image>{pattern(32, 32, 1)};
  };
  const std::vector<Image> good = cached_images(key, make);
  ASSERT_EQ(entries(dir.file("cache")).size(), 1u);
  const fs::path file = entries(dir.file("cache"))[0];
  for (const std::string damage : {"flip", "truncate"}) {
    SCOPED_TRACE(damage);
    if (damage == "flip") {
      std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(100);
      f.put('\x7f');
    } else {
      fs::resize_file(file, fs::file_size(file) / 2);
    }
    const std::uint64_t corrupt = cache_stats().corrupt;
    const int before = computed;
    EXPECT_EQ(cached_images(key, make)[0], good[0]);
    EXPECT_EQ(computed, before + 1) << "computed again";
    EXPECT_EQ(cache_stats().corrupt, corrupt + 1);
    EXPECT_EQ(cached_images(key, make)[0], good[0]);
    EXPECT_EQ(computed, before + 1) << "and written again, whole";
  }
}

TEST_F(Cache, TheFolderKeepsToItsLimitDroppingTheLeastRecentlyUsed) {
  const std::uint64_t entry = 64 * 64 * 2 * sizeof(float);  // about 32 KiB each
  set_cache_folder(dir.file("cache"), 3 * entry + entry / 2);
  const auto key = [](int k) { return CacheKeyBuilder("test-lru", 1).add(static_cast<std::int64_t>(k)).key(); };
  const auto make = [](int k) { return [k] { return std::vector<Image>{pattern(64, 64, static_cast<float>(k))}; }; };
  for (int k = 0; k < 3; ++k) cached_images(key(k), make(k));
  // Entry 0 is used again (its time renewed), so 1 is the least recently used when 3 comes.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::uint64_t hits = cache_stats().folder_hits;
  cached_images(key(0), make(0));
  EXPECT_EQ(cache_stats().folder_hits, hits + 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  cached_images(key(3), make(3));
  std::uint64_t total = 0;
  for (const fs::path& f : entries(dir.file("cache"))) total += fs::file_size(f);
  EXPECT_LE(total, 3 * entry + entry / 2);
  const std::uint64_t misses = cache_stats().misses;
  cached_images(key(0), make(0));
  EXPECT_EQ(cache_stats().misses, misses) << "entry 0, used lately, stayed";
  cached_images(key(1), make(1));
  EXPECT_EQ(cache_stats().misses, misses + 1) << "entry 1, the least recently used, went";
}

TEST_F(Cache, ConcurrentWritersOfOneKeyLeaveOneWholeEntry) {
  set_cache_folder(dir.file("cache"), 1 << 30);
  const CacheKey key = CacheKeyBuilder("test-concurrent", 1).key();
  std::vector<std::thread> threads;
  std::vector<Image> results(4);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] { results[static_cast<std::size_t>(t)] = cached_images(key, [] { return std::vector<Image>{pattern(128, 64, 2)}; })[0]; });
  for (auto& th : threads) th.join();
  for (const Image& r : results) EXPECT_EQ(r, results[0]);
  const auto files = entries(dir.file("cache"));
  ASSERT_EQ(files.size(), 1u) << "no temporaries left, one entry";
  const std::uint64_t corrupt = cache_stats().corrupt;
  EXPECT_EQ(cached_images(key, [] { return std::vector<Image>{}; })[0], results[0]);
  EXPECT_EQ(cache_stats().corrupt, corrupt);
}

// A mirror-like metal's sharp lobe (pre-convolved) and oak's procedural maps, through the
// cache and without it: the same maps, bit for bit.
TEST_F(Cache, RendersThroughTheCacheGiveTheSameMaps) {
  for (const char* preset : {"polished-metal", "oak"}) {
    SCOPED_TRACE(preset);
    const std::string text = std::string(R"({"camera": {"resolution": [64, 64]}, "object": {"sphere": {}}, "material": {"preset": ")") +
                             preset + R"("}, "lights": [{"type": "environment", "builtin": "sky"}]})";
    set_cache_folder("", 0);
    const GBuffer plain = render_gbuffer(load_scene_json(text, "t", ""));
    set_cache_folder(dir.file(std::string("cache-") + preset), 1 << 30);
    const GBuffer first = render_gbuffer(load_scene_json(text, "t", ""));
    const std::uint64_t hits = cache_stats().folder_hits;
    const GBuffer second = render_gbuffer(load_scene_json(text, "t", ""));
    EXPECT_GT(cache_stats().folder_hits, hits) << "the second render read the folder";
    const auto a = plain.named(), b = first.named(), c = second.named();
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(*a[i].second, *b[i].second) << a[i].first;
      EXPECT_EQ(*a[i].second, *c[i].second) << a[i].first;
    }
  }
}


// A lat-long probe whose texels depend on `offset`; `bad` puts one negative texel in it.
Image probe_image(float offset, bool bad = false) {
  Image img = Image::rgb(32, 16);
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = offset + 0.01f * static_cast<float>(i % 97);
  if (bad) img.data()[40] = -1;
  return img;
}

const std::vector<Image>& environment_pyramid(const Scene& s) {
  return std::get<EnvironmentLight>(s.lights.at(0)).map->pyramid();
}

TEST_F(Cache, ALightProbeIsDecodedOncePerContentAndABadOneIsNeverKept) {
  set_memory_cache_limit(1 << 28);
  const std::string probe = dir.file("probe.exr");
  const std::string text = R"({"camera": {"resolution": [32, 32]}, "object": {"sphere": {}}, "material": {"preset": "lambert-white"},
      "lights": [{"type": "environment", "file": "probe.exr", "intensity": 2, "rotation_deg": 30}]})";
  write_exr(probe_image(0.5f), probe);
  const CacheStats before = cache_stats();
  const Scene first = load_scene_json(text, "t", dir.path().string());
  const Scene second = load_scene_json(text, "t", dir.path().string());
  EXPECT_EQ(cache_stats().memory_hits, before.memory_hits + 1) << "the second load is a hit";
  // The same pyramid as a map made without the cache, scaled by the intensity; the rotation
  // is the scene's.
  const EnvironmentMap direct(probe_image(0.5f), EnvMapping::latlong, 0, 2);
  ASSERT_EQ(environment_pyramid(second).size(), direct.pyramid().size());
  for (std::size_t i = 0; i < direct.pyramid().size(); ++i) {
    EXPECT_EQ(environment_pyramid(first)[i], direct.pyramid()[i]) << "level " << i;
    EXPECT_EQ(environment_pyramid(second)[i], direct.pyramid()[i]) << "level " << i;
  }
  EXPECT_EQ(std::get<EnvironmentLight>(second.lights.at(0)).map->rotation_deg(), 30);

  // New bytes at the same path are a new entry, not the old one.
  write_exr(probe_image(0.75f), probe);
  const std::uint64_t misses = cache_stats().misses;
  const Scene changed = load_scene_json(text, "t", dir.path().string());
  EXPECT_EQ(cache_stats().misses, misses + 1);
  EXPECT_EQ(environment_pyramid(changed)[0], EnvironmentMap(probe_image(0.75f), EnvMapping::latlong, 0, 2).pyramid()[0]);

  // A probe that fails its checks fails every time, naming the field.
  write_exr(probe_image(0.5f, true), probe);
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      (void)load_scene_json(text, "t", dir.path().string());
      ADD_FAILURE() << "a negative texel was accepted (attempt " << attempt << ")";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("lights[0].file"), std::string::npos) << e.what();
    }
  }
}

TEST(EnvironmentPyramid, OnlyAChainOfSmallerRgbLevelsEndingAtOnePixelIsAccepted) {
  const EnvironmentMap made(probe_image(0.5f), EnvMapping::latlong);
  const EnvironmentMap copy(made.pyramid(), 45);
  EXPECT_EQ(copy.levels(), made.levels());
  EXPECT_EQ(copy.rotation_deg(), 45);
  std::vector<Image> cut = made.pyramid();
  cut.pop_back();
  EXPECT_THROW(EnvironmentMap(cut, 0), std::invalid_argument) << "not ending at 1 x 1";
  std::vector<Image> grown = made.pyramid();
  std::swap(grown[0], grown[1]);
  EXPECT_THROW(EnvironmentMap(grown, 0), std::invalid_argument) << "a level larger than the one before";
  std::vector<Image> gray = made.pyramid();
  gray[1] = Image::gray(gray[1].width(), gray[1].height());
  EXPECT_THROW(EnvironmentMap(gray, 0), std::invalid_argument) << "one channel";
  EXPECT_THROW(EnvironmentMap(std::vector<Image>{}, 0), std::invalid_argument) << "empty";
}

}  // namespace
}  // namespace inkmat

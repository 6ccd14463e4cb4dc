// Benchmarks of image reading and writing (core/image_io): a 1024² PNG and a 1024² OpenEXR
// made at start into /tmp by write_png/write_exr, and the shared light probes (a Radiance .hdr
// and a tiled, mip-mapped OpenEXR) read where they lie; those are skipped when absent.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <inkmat/core/image_io.h>

namespace {

namespace fs = std::filesystem;

// A smooth colour field with a fine ripple: compresses like a rendered figure, not like noise.
inkmat::Image bench_image(int size) {
  inkmat::Image image = inkmat::Image::rgb(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float u = static_cast<float>(x) / static_cast<float>(size), v = static_cast<float>(y) / static_cast<float>(size);
      const float ripple = 0.1f * std::sin(0.37f * static_cast<float>(x)) * std::cos(0.23f * static_cast<float>(y));
      image.at(x, y, 0) = 0.5f * u + 0.4f + ripple;
      image.at(x, y, 1) = 0.8f * v * u + ripple;
      image.at(x, y, 2) = 0.9f - 0.6f * v + ripple;
    }
  return image;
}

const inkmat::Image& image_1024() {
  static const inkmat::Image image = bench_image(1024);
  return image;
}

std::string temp_file(const std::string& name) {
  return (fs::temp_directory_path() / ("inkmat_bench_" + std::to_string(::getpid()) + "_" + name)).string();
}

// Written once (the first benchmark that needs it), removed at exit.
struct TempImage {
  std::string path;
  ~TempImage() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};
const std::string& png_1024() {
  static const TempImage file = [] {
    TempImage f{temp_file("1024.png")};
    inkmat::write_png(image_1024(), f.path);
    return f;
  }();
  return file.path;
}
const std::string& exr_1024() {
  static const TempImage file = [] {
    TempImage f{temp_file("1024.exr")};
    inkmat::write_exr(image_1024(), f.path);
    return f;
  }();
  return file.path;
}

// ../shared/data beside the source folder, as the tests find it.
std::string shared_file(const char* relative) { return (fs::path(INKMAT_SHARED_DATA) / relative).lexically_normal().string(); }

void read_benchmark(benchmark::State& state, const std::string& path) {
  if (!fs::exists(path)) {
    state.SkipWithError((path + " is absent: skipping").c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::read_image(path));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(fs::file_size(path)));
}

void BM_ReadPng1024(benchmark::State& state) { read_benchmark(state, png_1024()); }
void BM_ReadExr1024(benchmark::State& state) { read_benchmark(state, exr_1024()); }
void BM_ReadHdrProbe(benchmark::State& state) { read_benchmark(state, shared_file("envmaps/probulator_grace.hdr")); }
void BM_ReadExrTiledMipMapped(benchmark::State& state) {
  read_benchmark(state, shared_file("envmaps/openexr_OrientationLatLong.exr"));
}

void BM_WritePng1024(benchmark::State& state) {
  const std::string path = temp_file("write.png");
  for (auto _ : state) inkmat::write_png(image_1024(), path);
  std::error_code ec;
  fs::remove(path, ec);
}
void BM_WriteExr1024(benchmark::State& state) {
  const std::string path = temp_file("write.exr");
  for (auto _ : state) inkmat::write_exr(image_1024(), path);
  std::error_code ec;
  fs::remove(path, ec);
}

BENCHMARK(BM_ReadPng1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadExr1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadHdrProbe)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadExrTiledMipMapped)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WritePng1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteExr1024)->Unit(benchmark::kMillisecond);

}  // namespace

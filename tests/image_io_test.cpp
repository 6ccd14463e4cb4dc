// Tests of image_io: round trips through PNG and OpenEXR, the sRGB curves, content-based format
// detection, and that every kind of bad input file ends in an InputError naming the file.
#include <inkmat/core/image_io.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <inkmat/core/error.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using Bytes = std::vector<unsigned char>;

// ---- helpers ---------------------------------------------------------------------------------

void write_bytes(const std::string& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

void cut_file(const std::string& path, std::uintmax_t size) { fs::resize_file(path, size); }

// A writable copy (fs::copy_file would keep the read-only mode of ../shared/data).
std::string writable_copy(const std::string& source, const TempDir& dir, const std::string& name) {
  const std::string text = testing::read_text(source);
  write_bytes(dir.file(name), Bytes(text.begin(), text.end()));
  return dir.file(name);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// read_image(path) must throw InputError whose message names the file and contains `word`.
::testing::AssertionResult ReadFailsWith(const std::string& path, const std::string& word) {
  try {
    const Image image = read_image(path);
    return ::testing::AssertionFailure() << "no exception; read " << image.width() << "x" << image.height();
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (e.file() != path) return ::testing::AssertionFailure() << "file() is \"" << e.file() << "\": " << message;
    if (message.find(fs::path(path).filename().string()) == std::string::npos)
      return ::testing::AssertionFailure() << "message lacks the file name: " << message;
    if (lower(message).find(lower(word)) == std::string::npos)
      return ::testing::AssertionFailure() << "message lacks \"" << word << "\": " << message;
    return ::testing::AssertionSuccess() << message;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "wrong exception type: " << e.what();
  }
}

Image random_image(int width, int height, std::vector<std::string> names, unsigned seed) {
  Image image(width, height, std::move(names));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& v : image.data()) v = u(rng);
  return image;
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A minimal PNG encoder (stored deflate blocks), so that the tests can make colour types that
// write_png never writes (gray+alpha, RGBA, palette) and damaged files, without OpenCV.
std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}

void put32(Bytes& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<unsigned char>(v >> s));
}

void add_chunk(Bytes& png, const std::string& type, const Bytes& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  Bytes body(type.begin(), type.end());
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  put32(png, crc32(body.data(), body.size()));
}

// `samples`: rows of raw big-endian samples without filter bytes.
Bytes make_png(std::uint32_t width, std::uint32_t height, int bit_depth, int color_type, const Bytes& samples,
               const Bytes& palette = {}) {
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr;
  put32(ihdr, width);
  put32(ihdr, height);
  ihdr.insert(ihdr.end(), {static_cast<unsigned char>(bit_depth), static_cast<unsigned char>(color_type), 0, 0, 0});
  add_chunk(png, "IHDR", ihdr);
  if (!palette.empty()) add_chunk(png, "PLTE", palette);
  Bytes raw;
  const std::size_t row = height ? samples.size() / height : 0;
  for (std::uint32_t y = 0; y < height; ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), samples.begin() + static_cast<std::ptrdiff_t>(y * row),
               samples.begin() + static_cast<std::ptrdiff_t>((y + 1) * row));
  }
  Bytes z = {0x78, 0x01};
  for (std::size_t pos = 0; pos < raw.size() || pos == 0;) {
    const std::size_t n = std::min<std::size_t>(raw.size() - pos, 65535);
    const bool last = pos + n == raw.size();
    z.insert(z.end(), {static_cast<unsigned char>(last), static_cast<unsigned char>(n), static_cast<unsigned char>(n >> 8),
                       static_cast<unsigned char>(~n), static_cast<unsigned char>(~n >> 8)});
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos), raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  put32(z, (b << 16) | a);
  add_chunk(png, "IDAT", z);
  add_chunk(png, "IEND", {});
  return png;
}

// A 16x8 baseline JPEG (quality 90) of one flat colour, sRGB (200, 100, 40).
Bytes small_jpeg() {
  static const char* hex =
    "ffd8ffe000104a46494600010100000100010000ffdb0043000302020302020303030304030304050805050404050a07"
    "0706080c0a0c0c0b0a0b0b0d0e12100d0e110e0b0b1016101113141515150c0f171816141812141514ffdb0043010304"
    "0405040509050509140d0b0d141414141414141414141414141414141414141414141414141414141414141414141414"
    "1414141414141414141414141414ffc00011080008001003012200021101031101ffc4001f0000010501010101010100"
    "000000000000000102030405060708090a0bffc400b5100002010303020403050504040000017d010203000411051221"
    "31410613516107227114328191a1082342b1c11552d1f02433627282090a161718191a25262728292a3435363738393a"
    "434445464748494a535455565758595a636465666768696a737475767778797a838485868788898a9293949596979899"
    "9aa2a3a4a5a6a7a8a9aab2b3b4b5b6b7b8b9bac2c3c4c5c6c7c8c9cad2d3d4d5d6d7d8d9dae1e2e3e4e5e6e7e8e9eaf1"
    "f2f3f4f5f6f7f8f9faffc4001f0100030101010101010101010000000000000102030405060708090a0bffc400b51100"
    "020102040403040705040400010277000102031104052131061241510761711322328108144291a1b1c109233352f015"
    "6272d10a162434e125f11718191a262728292a35363738393a434445464748494a535455565758595a63646566676869"
    "6a737475767778797a82838485868788898a92939495969798999aa2a3a4a5a6a7a8a9aab2b3b4b5b6b7b8b9bac2c3c4"
    "c5c6c7c8c9cad2d3d4d5d6d7d8d9dae2e3e4e5e6e7e8e9eaf2f3f4f5f6f7f8f9faffda000c03010002110311003f00a5"
    "451457e047f499ffd9";
  Bytes out;
  for (const char* p = hex; p[0] && p[1]; p += 2) out.push_back(static_cast<unsigned char>(std::stoi(std::string(p, 2), nullptr, 16)));
  return out;
}

// Radiance .hdr: header, resolution line, then pixel bytes as given.
Bytes make_hdr(const std::string& resolution, const Bytes& pixels) {
  const std::string header = "#?RADIANCE\n# inkmat test\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=1.0\n\n" + resolution + "\n";
  Bytes out(header.begin(), header.end());
  out.insert(out.end(), pixels.begin(), pixels.end());
  return out;
}

// ---- sRGB curves -------------------------------------------------------------------------------

TEST(Srgb, KnownPoints) {
  EXPECT_DOUBLE_EQ(srgb_to_linear(0.0), 0.0);
  EXPECT_NEAR(srgb_to_linear(1.0), 1.0, 1e-12);
  EXPECT_NEAR(srgb_to_linear(0.5), 0.214041140, 1e-8);
  EXPECT_DOUBLE_EQ(linear_to_srgb(0.0), 0.0);
  EXPECT_NEAR(linear_to_srgb(1.0), 1.0, 1e-12);
  EXPECT_NEAR(linear_to_srgb(0.214041140), 0.5, 1e-8);
  EXPECT_NEAR(linear_to_srgb(0.18), 0.461356, 1e-6);  // middle grey
}

TEST(Srgb, LinearSegmentBelowKnee) {
  // Up to and including the knee values of IEC 61966-2-1 (0.04045 and 0.0031308).
  for (double e : {0.001, 0.02, 0.0404, 0.04045}) EXPECT_DOUBLE_EQ(srgb_to_linear(e), e / 12.92) << e;
  for (double l : {0.0001, 0.003, 0.00313, 0.0031308}) EXPECT_DOUBLE_EQ(linear_to_srgb(l), l * 12.92) << l;
  EXPECT_NE(srgb_to_linear(0.0405), 0.0405 / 12.92);  // just above: the power curve
  EXPECT_NE(linear_to_srgb(0.0031309), 0.0031309 * 12.92);
  // The two pieces meet at the knee (within the precision of the standard's constants).
  EXPECT_NEAR(0.04045 / 12.92, std::pow((0.04045 + 0.055) / 1.055, 2.4), 1e-7);
  EXPECT_NEAR(srgb_to_linear(0.04045), 0.0031308, 1e-7);
  EXPECT_NEAR(srgb_to_linear(std::nextafter(0.04045, 1.0)), 0.0031308, 1e-7);
}

TEST(Srgb, InverseAndMonotonic) {
  double previous = -1.0;
  for (int i = 0; i <= 1000; ++i) {
    const double e = i / 1000.0;
    const double l = srgb_to_linear(e);
    EXPECT_GT(l, previous) << e;
    previous = l;
    EXPECT_NEAR(linear_to_srgb(l), e, 1e-12) << e;
  }
}

TEST(Srgb, DecodeImageTouchesColourChannelsOnly) {
  Image rgba(3, 2, {"R", "G", "B", "A"}, 0.5f);
  decode_srgb(rgba);
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(rgba.at(2, 1, c), static_cast<float>(srgb_to_linear(0.5))) << c;
  EXPECT_EQ(rgba.at(2, 1, 3), 0.5f);  // alpha is never sRGB-encoded

  Image gray = Image::gray(2, 2, 0.5f);
  decode_srgb(gray);
  EXPECT_FLOAT_EQ(gray.at(1, 1), static_cast<float>(srgb_to_linear(0.5)));
}

// ---- PNG round trips ---------------------------------------------------------------------------

void expect_near_all(const Image& a, const Image& b, double tolerance) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  ASSERT_EQ(a.channels(), b.channels());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.data().size(); ++i)
    worst = std::max(worst, std::abs(static_cast<double>(a.data()[i]) - static_cast<double>(b.data()[i])));
  EXPECT_LE(worst, tolerance);
}

TEST(PngRoundTrip, Gray8) {
  TempDir dir;
  const Image image = random_image(37, 19, {"Y"}, 1);
  write_png(image, dir.file("g.png"));
  const Image back = read_image(dir.file("g.png"));
  EXPECT_EQ(back.channel_names(), std::vector<std::string>({"Y"}));
  expect_near_all(image, back, 0.5 / 255 + 1e-7);
}

TEST(PngRoundTrip, Rgb8) {
  TempDir dir;
  const Image image = random_image(23, 41, {"R", "G", "B"}, 2);
  write_png(image, dir.file("c.png"));
  const Image back = read_image(dir.file("c.png"));
  EXPECT_EQ(back.channel_names(), std::vector<std::string>({"R", "G", "B"}));
  expect_near_all(image, back, 0.5 / 255 + 1e-7);
}

TEST(PngRoundTrip, Gray16AndRgb16) {
  TempDir dir;
  for (const auto& names : {std::vector<std::string>{"Y"}, std::vector<std::string>{"R", "G", "B"}}) {
    const Image image = random_image(31, 17, names, 3);
    write_png(image, dir.file("d.png"), {.bit_depth = 16});
    const Image back = read_image(dir.file("d.png"));
    EXPECT_EQ(back.channel_names(), names);
    expect_near_all(image, back, 0.5 / 65535 + 1e-7);
  }
}

TEST(PngRoundTrip, ExtraChannelsAreDroppedAndValuesClamped) {
  TempDir dir;
  Image image(2, 1, {"R", "G", "B", "A"});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float values[2][4] = {{-1.0f, 2.0f, nan, 0.3f}, {0.25f, 0.5f, 1.0f, 0.9f}};
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 4; ++c) image.at(x, 0, c) = values[x][c];
  write_png(image, dir.file("clamp.png"));
  const Image back = read_image(dir.file("clamp.png"));
  ASSERT_EQ(back.channels(), 3);
  EXPECT_EQ(back.at(0, 0, 0), 0.0f);
  EXPECT_EQ(back.at(0, 0, 1), 1.0f);
  EXPECT_EQ(back.at(0, 0, 2), 0.0f);  // NaN is written as 0
  EXPECT_EQ(back.at(1, 0, 0), 64.0f / 255.0f);
  EXPECT_EQ(back.at(1, 0, 1), 128.0f / 255.0f);
  EXPECT_EQ(back.at(1, 0, 2), 1.0f);
}

TEST(PngRoundTrip, SrgbEncodeThenDecode) {
  TempDir dir;
  const Image image = random_image(29, 13, {"R", "G", "B"}, 4);
  write_png(image, dir.file("s16.png"), {.bit_depth = 16, .encode_srgb = true});
  Image back = read_image(dir.file("s16.png"));
  decode_srgb(back);
  // Quantisation happens in sRGB space; the curve's slope is at most 1/12.92... 2.3.
  expect_near_all(image, back, 2.3 * 0.5 / 65535 + 1e-7);

  // 8-bit: a linear 0.5 is stored as round(255 * linear_to_srgb(0.5)) = 188.
  write_png(Image::gray(1, 1, 0.5f), dir.file("s8.png"), {.encode_srgb = true});
  EXPECT_EQ(read_image(dir.file("s8.png")).at(0, 0), 188.0f / 255.0f);
}

TEST(PngRoundTrip, OverwritesAnExistingFile) {
  TempDir dir;
  write_png(Image::gray(4, 4, 0.0f), dir.file("o.png"));
  write_png(Image::gray(5, 3, 1.0f), dir.file("o.png"));
  const Image back = read_image(dir.file("o.png"));
  EXPECT_EQ(back.width(), 5);
  EXPECT_EQ(back.at(4, 2), 1.0f);
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"o.png"}));
}

// ---- PNG colour types written by other programs ------------------------------------------------

TEST(PngRead, GrayAlphaGivesOneChannel) {
  TempDir dir;
  write_bytes(dir.file("ga.png"), make_png(2, 1, 8, 4, {10, 255, 200, 0}));
  const Image image = read_image(dir.file("ga.png"));
  ASSERT_EQ(image.channel_names(), std::vector<std::string>({"Y"}));
  EXPECT_EQ(image.at(0, 0), 10.0f / 255.0f);
  EXPECT_EQ(image.at(1, 0), 200.0f / 255.0f);  // alpha is dropped, not multiplied in
}

TEST(PngRead, GrayAlpha16) {
  TempDir dir;
  write_bytes(dir.file("ga16.png"), make_png(1, 2, 16, 4, {0x12, 0x34, 0xff, 0xff, 0xfe, 0xdc, 0x00, 0x01}));
  const Image image = read_image(dir.file("ga16.png"));
  ASSERT_EQ(image.channels(), 1);
  EXPECT_EQ(image.at(0, 0), 0x1234 / 65535.0f);
  EXPECT_EQ(image.at(0, 1), 0xfedc / 65535.0f);
}

TEST(PngRead, RgbaAndRgb16KeepChannelOrder) {
  TempDir dir;
  write_bytes(dir.file("rgba.png"), make_png(1, 1, 8, 6, {10, 20, 30, 40}));
  const Image rgba = read_image(dir.file("rgba.png"));
  ASSERT_EQ(rgba.channel_names(), std::vector<std::string>({"R", "G", "B"}));
  EXPECT_EQ(rgba.at(0, 0, 0), 10.0f / 255.0f);
  EXPECT_EQ(rgba.at(0, 0, 1), 20.0f / 255.0f);
  EXPECT_EQ(rgba.at(0, 0, 2), 30.0f / 255.0f);

  write_bytes(dir.file("rgb16.png"), make_png(1, 1, 16, 2, {0x00, 0x01, 0x80, 0x00, 0xff, 0xff}));
  const Image rgb16 = read_image(dir.file("rgb16.png"));
  ASSERT_EQ(rgb16.channels(), 3);
  EXPECT_EQ(rgb16.at(0, 0, 0), 1.0f / 65535.0f);
  EXPECT_EQ(rgb16.at(0, 0, 1), 32768.0f / 65535.0f);
  EXPECT_EQ(rgb16.at(0, 0, 2), 1.0f);
}

TEST(PngRead, PaletteGivesRgb) {
  TempDir dir;
  write_bytes(dir.file("pal.png"), make_png(2, 1, 8, 3, {1, 0}, {0, 0, 0, 255, 128, 0}));
  const Image image = read_image(dir.file("pal.png"));
  ASSERT_EQ(image.channels(), 3);
  EXPECT_EQ(image.at(0, 0, 0), 1.0f);
  EXPECT_EQ(image.at(0, 0, 1), 128.0f / 255.0f);
  EXPECT_EQ(image.at(0, 0, 2), 0.0f);
  EXPECT_EQ(image.at(1, 0, 0), 0.0f);
}

// ---- JPEG --------------------------------------------------------------------------------------

TEST(JpegRead, SmallColourJpeg) {
  TempDir dir;
  write_bytes(dir.file("small.jpg"), small_jpeg());
  const Image image = read_image(dir.file("small.jpg"));
  ASSERT_EQ(image.width(), 16);
  ASSERT_EQ(image.height(), 8);
  ASSERT_EQ(image.channel_names(), std::vector<std::string>({"R", "G", "B"}));
  const float expected[3] = {200, 100, 40};  // R, G, B: OpenCV's BGR order must not leak through
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(5, 4, c) * 255.0f, expected[c], 3.0f) << c;
}

TEST(JpegRead, TrailingPaddingIsAccepted) {
  TempDir dir;
  Bytes padded = small_jpeg();
  padded.insert(padded.end(), 64, 0);
  write_bytes(dir.file("padded.jpg"), padded);
  EXPECT_EQ(read_image(dir.file("padded.jpg")).width(), 16);
}

TEST(JpegRead, RealTexture) {
  INKMAT_REQUIRE_SHARED(path, "textures/ambientcg_Rock058/Rock058_normal.jpg");
  const Image image = read_image(path);
  EXPECT_EQ(image.width(), 1024);
  EXPECT_EQ(image.height(), 1024);
  EXPECT_EQ(image.channels(), 3);
  // A tangent-space normal map: blue (z) dominates on average.
  double r = 0, b = 0;
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    r += static_cast<double>(image.plane(0)[i]);
    b += static_cast<double>(image.plane(2)[i]);
  }
  EXPECT_GT(b, r);
}

TEST(JpegRead, TruncatedRealTexture) {
  INKMAT_REQUIRE_SHARED(path, "textures/ambientcg_Rock058/Rock058_normal.jpg");
  TempDir dir;
  const std::string cut = writable_copy(path, dir, "cut.jpg");
  cut_file(cut, fs::file_size(cut) / 2);
  EXPECT_TRUE(ReadFailsWith(cut, "truncated"));
}

// ---- Radiance .hdr -----------------------------------------------------------------------------

TEST(HdrRead, FlatPixelsDecodeExactly) {
  TempDir dir;
  // 2x2: (1, 0.5, 0.25), black, (255, 1, 0), (2^-8 * 3, ...)
  write_bytes(dir.file("flat.hdr"),
              make_hdr("-Y 2 +X 2", {128, 64, 32, 129, 0, 0, 0, 0, 255, 1, 0, 136, 3, 2, 1, 128}));
  const Image image = read_image(dir.file("flat.hdr"));
  ASSERT_EQ(image.width(), 2);
  ASSERT_EQ(image.height(), 2);
  ASSERT_EQ(image.channel_names(), std::vector<std::string>({"R", "G", "B"}));
  EXPECT_EQ(image.rgb_at(0, 0), Vec3(1.0, 0.5, 0.25));
  EXPECT_EQ(image.rgb_at(1, 0), Vec3(0.0, 0.0, 0.0));
  EXPECT_EQ(image.rgb_at(0, 1), Vec3(255.0, 1.0, 0.0));
  EXPECT_EQ(image.rgb_at(1, 1), Vec3(3.0 / 256, 2.0 / 256, 1.0 / 256));
}

TEST(HdrRead, RunLengthEncodedAndBottomUp) {
  // Width 16 uses the new RLE: row 0 in runs, row 1 in literals. "+Y" stores the bottom row first.
  Bytes pixels;
  const unsigned char run[4] = {128, 64, 32, 130};  // (2, 1, 0.5)
  pixels.insert(pixels.end(), {2, 2, 0, 16});
  for (unsigned char v : run) pixels.insert(pixels.end(), {128 + 16, v});
  pixels.insert(pixels.end(), {2, 2, 0, 16});
  for (int c = 0; c < 4; ++c) {
    pixels.push_back(16);
    for (int x = 0; x < 16; ++x) pixels.push_back(c == 3 ? 128 : static_cast<unsigned char>(x * 16));
  }
  TempDir dir;
  write_bytes(dir.file("rle.hdr"), make_hdr("+Y 2 +X 16", pixels));
  const Image image = read_image(dir.file("rle.hdr"));
  ASSERT_EQ(image.width(), 16);
  ASSERT_EQ(image.height(), 2);
  EXPECT_EQ(image.rgb_at(7, 1), Vec3(2.0, 1.0, 0.5));   // first stored row is the bottom one
  EXPECT_EQ(image.rgb_at(5, 0), Vec3(80.0 / 256, 80.0 / 256, 80.0 / 256));

  // Cut by one byte: the last literal is missing.
  pixels.pop_back();
  write_bytes(dir.file("rle_cut.hdr"), make_hdr("+Y 2 +X 16", pixels));
  EXPECT_TRUE(ReadFailsWith(dir.file("rle_cut.hdr"), "truncated"));
}

TEST(HdrRead, RealProbe) {
  INKMAT_REQUIRE_SHARED(path, "envmaps/probulator_grace.hdr");
  const Image image = read_image(path);
  EXPECT_EQ(image.width(), 256);
  EXPECT_EQ(image.height(), 128);
  EXPECT_EQ(image.channels(), 3);
  float peak = 0.0f;
  for (float v : image.data()) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    peak = std::max(peak, v);
  }
  EXPECT_GT(peak, 1.0f);  // a light probe: values above display white survive untouched
}

TEST(HdrRead, TruncatedRealProbe) {
  INKMAT_REQUIRE_SHARED(path, "envmaps/probulator_grace.hdr");
  TempDir dir;
  const std::string cut = writable_copy(path, dir, "cut.hdr");
  for (std::uintmax_t size : {fs::file_size(cut) - 1, fs::file_size(cut) / 2, std::uintmax_t{70}}) {
    cut_file(cut, size);
    EXPECT_TRUE(ReadFailsWith(cut, "truncated")) << size;
  }
}

TEST(HdrRead, BadHeaders) {
  TempDir dir;
  write_bytes(dir.file("nores.hdr"), make_hdr("nonsense", {}));
  EXPECT_TRUE(ReadFailsWith(dir.file("nores.hdr"), "resolution"));
  write_bytes(dir.file("zero.hdr"), make_hdr("-Y 0 +X 4", {}));
  EXPECT_TRUE(ReadFailsWith(dir.file("zero.hdr"), "zero size"));
  const std::string no_end = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n";
  write_bytes(dir.file("noend.hdr"), Bytes(no_end.begin(), no_end.end() - 1));
  EXPECT_TRUE(ReadFailsWith(dir.file("noend.hdr"), "truncated"));
  const std::string xyze = "#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n\1\1\1\1";
  write_bytes(dir.file("xyze.hdr"), Bytes(xyze.begin(), xyze.end()));
  EXPECT_TRUE(ReadFailsWith(dir.file("xyze.hdr"), "XYZE"));
}

// ---- OpenEXR -----------------------------------------------------------------------------------

// Random bit patterns, including NaNs, infinities, denormals and -0: the round trip is bitwise.
Image random_bits_image(int width, int height, std::vector<std::string> names, unsigned seed) {
  Image image(width, height, std::move(names));
  std::mt19937 rng(seed);
  for (float& v : image.data()) v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
  if (!image.data().empty()) image.data()[0] = -0.0f;
  return image;
}

void expect_bitwise_equal(const Image& a, const Image& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  ASSERT_EQ(a.channel_names(), b.channel_names());
  ASSERT_EQ(a.data().size(), b.data().size());
  EXPECT_EQ(std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)), 0);
}

TEST(ExrRoundTrip, OneToFourChannelsAnyNamesBitwise) {
  TempDir dir;
  const std::vector<std::vector<std::string>> cases = {
      {"Y"}, {"depth"}, {"R", "G"}, {"Z", "A"},  // not alphabetical: the order must survive
      {"R", "G", "B"}, {"normal.z", "normal.x", "normal.y"}, {"R", "G", "B", "A"}, {"w", "c", "b", "a"}};
  unsigned seed = 10;
  for (const auto& names : cases) {
    const Image image = random_bits_image(41, 23, names, seed++);
    std::string name = "t";  // built by appending: GCC 12 warns falsely (-Wrestrict) on "t" + string
    name += std::to_string(seed);
    name += ".exr";
    const std::string path = dir.file(name);
    write_exr(image, path);
    expect_bitwise_equal(image, read_image(path));
  }
  EXPECT_EQ(files_in(dir.path()).size(), cases.size());  // no temporaries left
}

TEST(ExrRoundTrip, LargeZipCompressedImage) {
  TempDir dir;
  const Image image = random_image(300, 170, {"R", "G", "B"}, 20);
  write_exr(image, dir.file("big.exr"));
  expect_bitwise_equal(image, read_image(dir.file("big.exr")));
}

TEST(ExrRead, FormatComesFromContentNotName) {
  TempDir dir;
  const Image image = random_image(5, 3, {"u", "v"}, 21);
  write_exr(image, dir.file("really_exr.png"));
  expect_bitwise_equal(image, read_image(dir.file("really_exr.png")));
  write_png(Image::gray(3, 2, 1.0f), dir.file("really_png.exr"));
  EXPECT_EQ(read_image(dir.file("really_png.exr")).channel_names(), std::vector<std::string>({"Y"}));
}

TEST(ExrRead, TruncatedScanlineFile) {
  TempDir dir;
  const std::string path = dir.file("cut.exr");
  write_exr(random_image(64, 64, {"R", "G", "B"}, 22), path);
  const std::uintmax_t size = fs::file_size(path);
  for (std::uintmax_t cut : {size - 1, size / 2, std::uintmax_t{300}}) {
    cut_file(path, cut);
    EXPECT_TRUE(ReadFailsWith(path, "truncated")) << cut;
  }
  cut_file(path, 6);
  EXPECT_TRUE(ReadFailsWith(path, "OpenEXR"));
}

TEST(ExrRead, RealTiledMipMappedFile) {
  INKMAT_REQUIRE_SHARED(path, "envmaps/openexr_OrientationLatLong.exr");
  const Image image = read_image(path);
  EXPECT_EQ(image.width(), 1024);
  EXPECT_EQ(image.height(), 512);
  EXPECT_EQ(image.channel_names(), std::vector<std::string>({"R", "G", "B"}));  // its alpha is dropped
  for (float v : image.data()) ASSERT_TRUE(std::isfinite(v));
}

TEST(ExrRead, TruncatedTiledFileEvenWhenLevelZeroSurvives) {
  INKMAT_REQUIRE_SHARED(path, "envmaps/openexr_OrientationLatLong.exr");
  TempDir dir;
  const std::string cut = writable_copy(path, dir, "cut.exr");
  // Level 0 is about 3/4 of a mip-mapped file: at 90% only the small levels are gone, which
  // OpenEXR itself does not notice when it reads level 0.
  const std::uintmax_t size = fs::file_size(cut);
  for (std::uintmax_t n : {size * 9 / 10, size / 2}) {
    cut_file(cut, n);
    EXPECT_TRUE(ReadFailsWith(cut, "truncated")) << n;
  }
}

// ---- files written by other programs (here OpenImageIO itself): tiled, mip-mapped, .hdr ------

// Planar image -> interleaved samples, the layout OpenImageIO writes from.
std::vector<float> interleaved(const Image& image) {
  std::vector<float> out(image.pixel_count() * static_cast<std::size_t>(image.channels()));
  for (std::size_t i = 0; i < image.pixel_count(); ++i)
    for (int c = 0; c < image.channels(); ++c) out[i * static_cast<std::size_t>(image.channels()) + static_cast<std::size_t>(c)] = image.plane(c)[i];
  return out;
}

OIIO::ImageSpec spec_of(const Image& image) {
  OIIO::ImageSpec spec(image.width(), image.height(), image.channels(), OIIO::TypeDesc::FLOAT);
  spec.channelnames = image.channel_names();
  return spec;
}

// Writes `levels` (level 0 first) as one file with OpenImageIO; a tile size makes it tiled.
void write_with_oiio(const std::string& path, const char* format, const std::vector<Image>& levels, int tile = 0) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(format);
  ASSERT_TRUE(out) << OIIO::geterror();
  for (std::size_t level = 0; level < levels.size(); ++level) {
    OIIO::ImageSpec spec = spec_of(levels[level]);
    if (tile > 0) spec.tile_width = spec.tile_height = tile;
    spec.attribute("compression", "zip");
    if (levels.size() > 1) {  // what OpenImageIO's EXR writer takes for a mip-map
      spec.attribute("textureformat", "Plain Texture");
      spec.attribute("openexr:levelmode", 1);  // Imf::MIPMAP_LEVELS
    }
    const auto mode = level == 0 ? OIIO::ImageOutput::Create : OIIO::ImageOutput::AppendMIPLevel;
    ASSERT_TRUE(out->open(path, spec, mode)) << out->geterror();
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, interleaved(levels[level]).data())) << out->geterror();
  }
  ASSERT_TRUE(out->close()) << out->geterror();
}

// Every level OpenEXR expects of a mip-mapped file, each one its own random image.
std::vector<Image> mip_levels(int width, int height, unsigned seed) {
  std::vector<Image> levels;
  for (int w = width, h = height;; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
    levels.push_back(random_bits_image(w, h, {"R", "G", "B"}, seed++));
    if (w == 1 && h == 1) break;
  }
  return levels;
}

TEST(ExrRead, TiledFileBitwise) {
  TempDir dir;
  const Image image = random_bits_image(70, 45, {"R", "G", "B"}, 40);  // 16x16 tiles: ragged right and bottom edges
  write_with_oiio(dir.file("tiled.exr"), "openexr", {image}, 16);
  ASSERT_FALSE(HasFatalFailure());
  ASSERT_EQ(OIIO::ImageInput::open(dir.file("tiled.exr"))->spec().tile_width, 16);  // it is tiled
  expect_bitwise_equal(image, read_image(dir.file("tiled.exr")));
}

TEST(ExrRead, MipMappedFileGivesLevelZero) {
  TempDir dir;
  const std::vector<Image> levels = mip_levels(70, 45, 41);
  ASSERT_EQ(levels.size(), 7u);  // 70x45, 35x22, 17x11, 8x5, 4x2, 2x1, 1x1
  write_with_oiio(dir.file("mip.exr"), "openexr", levels, 32);
  ASSERT_FALSE(HasFatalFailure());
  int stored = 0;
  for (auto in = OIIO::ImageInput::open(dir.file("mip.exr")); in->seek_subimage(0, stored);) ++stored;
  ASSERT_EQ(stored, 7);
  expect_bitwise_equal(levels[0], read_image(dir.file("mip.exr")));
}

TEST(ExrRead, MipMappedFileCutInsideTheSmallLevels) {
  TempDir dir;
  const std::string path = dir.file("mip_cut.exr");
  write_with_oiio(path, "openexr", mip_levels(128, 128, 42), 32);
  ASSERT_FALSE(HasFatalFailure());
  // Level 0 is 3/4 of the pixels: at 95% only (part of) the smaller levels is gone.
  cut_file(path, fs::file_size(path) * 95 / 100);
  EXPECT_TRUE(ReadFailsWith(path, "truncated"));
}

TEST(HdrRead, RoundTripThroughOpenImageIOExact) {
  // Values RGBE holds exactly: mantissas 0..255 under one exponent per pixel, the largest >= 128.
  Image image = Image::rgb(37, 19);  // wide enough for run-length encoded scanlines
  std::mt19937 rng(43);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    const int exponent = static_cast<int>(rng() % 24) - 12;
    const int largest = static_cast<int>(rng() % 3);
    for (int c = 0; c < 3; ++c) {
      const auto mantissa = c == largest ? 128 + rng() % 128 : rng() % 256;
      image.plane(c)[i] = std::ldexp(static_cast<float>(mantissa), exponent - 8);
    }
  }
  TempDir dir;
  write_with_oiio(dir.file("round.hdr"), "hdr", {image});
  ASSERT_FALSE(HasFatalFailure());
  const Image back = read_image(dir.file("round.hdr"));
  EXPECT_EQ(back.channel_names(), std::vector<std::string>({"R", "G", "B"}));
  expect_bitwise_equal(image, back);
}

TEST(HdrRead, RoundTripThroughOpenImageIOWithinRgbePrecision) {
  const Image image = random_image(64, 32, {"R", "G", "B"}, 44);
  TempDir dir;
  write_with_oiio(dir.file("any.hdr"), "hdr", {image});
  ASSERT_FALSE(HasFatalFailure());
  const Image back = read_image(dir.file("any.hdr"));
  ASSERT_EQ(back.width(), 64);
  ASSERT_EQ(back.height(), 32);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    // 8-bit mantissas under the largest channel's exponent: error below 2^-7 of that channel.
    const float largest = std::max({image.plane(0)[i], image.plane(1)[i], image.plane(2)[i]});
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(back.plane(c)[i], image.plane(c)[i], largest / 128.0f) << i << " " << c;
  }
}

// ---- bad inputs --------------------------------------------------------------------------------

TEST(ReadErrors, MissingFile) {
  TempDir dir;
  EXPECT_TRUE(ReadFailsWith(dir.file("nothing_here.png"), "does not exist"));
}

TEST(ReadErrors, FolderInsteadOfFile) {
  TempDir dir;
  fs::create_directory(dir.file("textures.png"));
  EXPECT_TRUE(ReadFailsWith(dir.file("textures.png"), "folder"));
}

TEST(ReadErrors, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can read any file";
  TempDir dir;
  write_png(Image::gray(2, 2), dir.file("locked.png"));
  fs::permissions(dir.file("locked.png"), fs::perms::none);
  EXPECT_TRUE(ReadFailsWith(dir.file("locked.png"), "cannot open"));
}

TEST(ReadErrors, EmptyFile) {
  TempDir dir;
  write_bytes(dir.file("empty.exr"), {});
  EXPECT_TRUE(ReadFailsWith(dir.file("empty.exr"), "empty"));
}

TEST(ReadErrors, TextFileNamedPng) {
  TempDir dir;
  testing::write_text(dir.file("notes.png"), "this is not an image\n");
  EXPECT_TRUE(ReadFailsWith(dir.file("notes.png"), "unknown image format"));
  EXPECT_TRUE(ReadFailsWith(dir.file("notes.png"), "text"));
  EXPECT_TRUE(ReadFailsWith(dir.file("notes.png"), "PNG, JPEG, OpenEXR"));  // says what is accepted
}

TEST(ReadErrors, GarbageBytesWithImageNames) {
  TempDir dir;
  std::mt19937 rng(30);
  Bytes garbage(2000);
  for (auto& b : garbage) b = static_cast<unsigned char>(rng());
  garbage[0] = 0x00;  // no accidental magic number
  for (const char* name : {"g.exr", "g.hdr", "g.jpg", "g.png"}) {
    write_bytes(dir.file(name), garbage);
    EXPECT_TRUE(ReadFailsWith(dir.file(name), "unknown image format")) << name;
  }
}

TEST(ReadErrors, OtherFormatsAreNamed) {
  TempDir dir;
  write_bytes(dir.file("scan.tif"), {'I', 'I', '*', 0, 8, 0, 0, 0});
  EXPECT_TRUE(ReadFailsWith(dir.file("scan.tif"), "TIFF"));
}

TEST(ReadErrors, TruncatedPng) {
  TempDir dir;
  const std::string path = dir.file("half.png");
  write_png(random_image(64, 48, {"R", "G", "B"}, 31), path);  // random: compresses poorly, many bytes
  cut_file(path, fs::file_size(path) / 2);
  EXPECT_TRUE(ReadFailsWith(path, "truncated"));
  cut_file(path, 20);  // inside the IHDR chunk
  EXPECT_TRUE(ReadFailsWith(path, "truncated"));
}

TEST(ReadErrors, PngWithBadCrcOrZeroSize) {
  TempDir dir;
  Bytes png = make_png(2, 2, 8, 0, {1, 2, 3, 4});
  Bytes crc_field = png;
  png[png.size() - 20] ^= 0x40;  // the IDAT data's zlib checksum (IEND is the last 12 bytes, IDAT's CRC 4 before)
  write_bytes(dir.file("adler.png"), png);
  EXPECT_TRUE(ReadFailsWith(dir.file("adler.png"), "corrupt PNG file"));
  EXPECT_TRUE(ReadFailsWith(dir.file("adler.png"), "compressed image data is damaged"));
  crc_field[crc_field.size() - 13] ^= 0x01;  // the IDAT chunk's CRC itself
  write_bytes(dir.file("crc.png"), crc_field);
  EXPECT_TRUE(ReadFailsWith(dir.file("crc.png"), "CRC mismatch"));

  write_bytes(dir.file("zero.png"), make_png(0, 2, 8, 0, {}));
  EXPECT_TRUE(ReadFailsWith(dir.file("zero.png"), "zero size"));
}

TEST(ReadErrors, TruncatedJpeg) {
  TempDir dir;
  const Bytes jpeg = small_jpeg();
  for (std::size_t n : {jpeg.size() - 2, jpeg.size() / 2, std::size_t{40}, std::size_t{3}}) {
    const std::string path = dir.file("cut" + std::to_string(n) + ".jpg");
    write_bytes(path, Bytes(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(n)));
    EXPECT_TRUE(ReadFailsWith(path, "truncated")) << n;
  }
}

// ---- writing -----------------------------------------------------------------------------------

TEST(Write, MissingFolderIsAnInputError) {
  TempDir dir;
  const std::string png = dir.file("no/such/folder/out.png");
  const std::string exr = dir.file("no/such/folder/out.exr");
  for (const std::string& path : {png, exr}) {
    try {
      if (path == png) write_png(Image::gray(2, 2), path);
      else write_exr(Image::gray(2, 2), path);
      ADD_FAILURE() << "no exception for " << path;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(std::string(e.what()).find("cannot write"), std::string::npos) << e.what();
    }
  }
}

TEST(Write, ProgrammerErrorsAreChecks) {
  TempDir dir;
  EXPECT_THROW(write_png(Image(2, 2, {"Y", "A"}), dir.file("two.png")), std::logic_error);
  EXPECT_THROW(write_png(Image::gray(2, 2), dir.file("b.png"), {.bit_depth = 12}), std::logic_error);
  EXPECT_THROW(write_exr(Image(2, 2, {"R", "R"}), dir.file("dup.exr")), std::logic_error);
  EXPECT_THROW(write_exr(Image::rgb(0, 3), dir.file("empty.exr")), std::logic_error);
  EXPECT_TRUE(files_in(dir.path()).empty());
}

TEST(WriteAtomically, TemporaryBesideTargetKeepsExtension) {
  TempDir dir;
  const std::string target = dir.file("result.png");
  std::string seen;
  write_atomically(target, [&](const std::string& temp) {
    seen = temp;
    testing::write_text(temp, "new");
  });
  const fs::path temp(seen);
  EXPECT_EQ(temp.parent_path(), dir.path());
  EXPECT_EQ(temp.filename().string().rfind(".result.tmp-", 0), 0u) << seen;
  EXPECT_EQ(temp.extension(), ".png");
  EXPECT_EQ(testing::read_text(target), "new");
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"result.png"}));
}

TEST(WriteAtomically, WriterExceptionKeepsOldFileAndLeavesNoTemporary) {
  TempDir dir;
  const std::string target = dir.file("map.exr");
  testing::write_text(target, "old contents");
  EXPECT_THROW(write_atomically(target,
                                [](const std::string& temp) {
                                  testing::write_text(temp, "half a fi");
                                  throw std::runtime_error("disk on fire");
                                }),
               std::runtime_error);
  EXPECT_EQ(testing::read_text(target), "old contents");
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"map.exr"}));

  // A writer that throws before creating anything is fine too, and the error is passed on as is.
  try {
    write_atomically(target, [](const std::string&) { throw InputError("x", "", "custom"); });
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.expected(), "custom");
  }
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"map.exr"}));
}

TEST(WriteAtomically, ConcurrentWritersGetDistinctTemporaries) {
  TempDir dir;
  std::mutex mutex;
  std::set<std::string> temps;
  std::vector<std::string> errors;  // an exception escaping a thread would end the whole run
  std::vector<std::thread> threads;
  constexpr int kThreads = 8, kWrites = 20;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kWrites; ++i) {
        try {
          write_atomically(dir.file("shared.txt"), [&](const std::string& temp) {
            {
              std::lock_guard<std::mutex> lock(mutex);
              temps.insert(temp);
            }
            testing::write_text(temp, std::to_string(t));
          });
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(mutex);
          errors.emplace_back(e.what());
        }
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_TRUE(errors.empty()) << errors.size() << " writes failed, e.g. " << errors.front();
  EXPECT_EQ(temps.size(), static_cast<std::size_t>(kThreads * kWrites));
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"shared.txt"}));
  EXPECT_EQ(testing::read_text(dir.file("shared.txt")).size(), 1u);
}


// A folder of outputs staged whole (stage_output_folder): files written in it are there at once
// (commands read back what they wrote), and the target changes only when the transaction commits.
TEST(StagedOutputFolder, LandsWholeOnCommitAndNotAtAllWithout) {
  TempDir dir;
  const std::string target = dir.file("gallery");
  {
    OutputTransaction outputs;
    const fs::path stage = stage_output_folder(target, "--out");
    EXPECT_EQ(stage.parent_path(), dir.path());
    EXPECT_EQ(stage.filename().string().rfind(".gallery.tmp-", 0), 0u) << stage;
    fs::create_directories(stage / "renders" / "a");
    write_text_atomically((stage / "renders" / "a" / "scene.json").string(), "{}");
    write_text_atomically((stage / "index.html").string(), "<html>");
    EXPECT_EQ(testing::read_text((stage / "index.html").string()), "<html>");  // readable before commit
    EXPECT_FALSE(fs::exists(target));
    // Not committed: the stage goes, and the target never appears.
  }
  EXPECT_TRUE(files_in(dir.path()).empty());
  {
    OutputTransaction outputs;
    const fs::path stage = stage_output_folder(target, "--out");
    fs::create_directories(stage / "renders" / "a");
    write_text_atomically((stage / "renders" / "a" / "scene.json").string(), "{}");
    write_text_atomically((stage / "index.html").string(), "<html>");
    outputs.commit();
  }
  EXPECT_EQ(testing::read_text(target + "/renders/a/scene.json"), "{}");
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"gallery"}));
}

TEST(StagedOutputFolder, MergesIntoAnExistingFolderKeepingOtherFiles) {
  TempDir dir;
  const std::string target = dir.file("out");
  fs::create_directories(target + "/sub");
  testing::write_text(target + "/mine.txt", "the user's");
  testing::write_text(target + "/sub/old.txt", "old");
  {
    OutputTransaction outputs;
    const fs::path stage = stage_output_folder(target + "/", "--out");  // a trailing slash names the same folder
    fs::create_directories(stage / "sub");
    write_text_atomically((stage / "sub" / "old.txt").string(), "new");
    write_text_atomically((stage / "new.txt").string(), "added");
    outputs.commit();
  }
  EXPECT_EQ(testing::read_text(target + "/mine.txt"), "the user's");
  EXPECT_EQ(testing::read_text(target + "/sub/old.txt"), "new");
  EXPECT_EQ(testing::read_text(target + "/new.txt"), "added");
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"out"}));
}

TEST(StagedOutputFolder, AClashIsRefusedBeforeAnythingMoves) {
  TempDir dir;
  const std::string target = dir.file("out");
  fs::create_directories(target + "/b.png");  // a folder where the command writes a file
  testing::write_text(target + "/a.txt", "old");
  try {
    OutputTransaction outputs;
    const fs::path stage = stage_output_folder(target, "--out");
    write_text_atomically((stage / "a.txt").string(), "new");
    write_text_atomically((stage / "b.png").string(), "picture");
    outputs.commit();
    ADD_FAILURE() << "the clash was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("this is a folder"), std::string::npos) << e.what();
  }
  EXPECT_EQ(testing::read_text(target + "/a.txt"), "old");
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>({"out"}));
}

TEST(StagedOutputFolder, FileTargetIsAnInputErrorNamingTheOption) {
  TempDir dir;
  testing::write_text(dir.file("f"), "x");
  OutputTransaction outputs;
  try {
    (void)stage_output_folder(dir.file("f"), "--figures");
    ADD_FAILURE() << "a file was taken for a folder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--figures");
    EXPECT_NE(e.expected().find("this is a file"), std::string::npos);
  }
  EXPECT_THROW((void)stage_output_folder("", "--out"), InputError);
}

TEST(ScratchFolder, UsableAtOnceAndRemovedWhenTheTransactionEnds) {
  std::string scratch;
  {
    OutputTransaction outputs;
    scratch = scratch_folder("test");
    write_text_atomically(scratch + "/probe.txt", "p");
    EXPECT_EQ(testing::read_text(scratch + "/probe.txt"), "p");
    outputs.commit();
  }
  EXPECT_FALSE(fs::exists(scratch));
}

}  // namespace
}  // namespace inkmat

// `inkmat tone IMAGE` end to end (apps/inkmat/tone_command.cpp): a ramp drawn in stipples and in
// lines with ink density following the tone, the settings beside the SVG making the same
// drawing again, --width-px, colour taken as Rec. 709 luminance, sRGB and linear files both
// read as the tone they show, and bad input: exit code 2, a message naming the file, no output.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::run_cli;
using testing::TempDir;
using testing::write_text;

constexpr int kRampWidth = 192, kRampHeight = 128;

/// Dark on the left (0.05) to light on the right (0.95), as 8-bit gray display values.
Image ramp() {
  Image image = Image::gray(kRampWidth, kRampHeight);
  for (int y = 0; y < kRampHeight; ++y)
    for (int x = 0; x < kRampWidth; ++x) image.at(x, y) = static_cast<float>(0.05 + 0.9 * x / (kRampWidth - 1));
  return image;
}

/// Mean darkness (1 - value) of the left, middle and right thirds of a drawing's PNG.
std::vector<double> darkness_by_thirds(const std::string& png) {
  const Image image = read_image(png);
  std::vector<double> sum(3, 0.0), count(3, 0.0);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const auto third = static_cast<std::size_t>(std::min(2, 3 * x / image.width()));
      sum[third] += 1.0 - static_cast<double>(image.at(x, y, 0));
      count[third] += 1.0;
    }
  for (std::size_t i = 0; i < 3; ++i) sum[i] /= count[i];
  return sum;
}

double mean_darkness(const std::string& png) {
  const Image image = read_image(png);
  double sum = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) sum += 1.0 - static_cast<double>(image.at(x, y, 0));
  return sum / static_cast<double>(image.pixel_count());
}

void expect_well_formed_svg(const std::string& path) {
  ASSERT_TRUE(fs::exists(path)) << path;
  std::string why;
  EXPECT_TRUE(testing::well_formed_xml(read_text(path), why)) << path << ": " << why;
}

class ToneCommand : public ::testing::Test {
 protected:
  TempDir dir;
  std::string ramp_png;
  void SetUp() override {
    ramp_png = dir.file("ramp.png");
    write_png(ramp(), ramp_png);
  }
  /// Runs `inkmat tone -q IMAGE -o NAME.svg --png NAME.png EXTRA` and expects success.
  void draw(const std::string& image, const std::string& name, const std::string& extra) {
    const auto r = run_cli("tone -q " + image + " -o " + dir.file(name + ".svg") + " --png " + dir.file(name + ".png") + " " + extra);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
};

TEST_F(ToneCommand, StipplesARampDarkToLightAndTheSettingsMakeItAgain) {
  ASSERT_NO_FATAL_FAILURE(draw(ramp_png, "s", "--style stipple --seed 5 --pdf " + dir.file("s.pdf")));
  expect_well_formed_svg(dir.file("s.svg"));
  EXPECT_TRUE(read_text(dir.file("s.pdf")).starts_with("%PDF-"));
  const Image png = read_image(dir.file("s.png"));
  EXPECT_EQ(png.width(), kRampWidth);  // one pixel per image pixel
  EXPECT_EQ(png.height(), kRampHeight);
  const std::vector<double> dark = darkness_by_thirds(dir.file("s.png"));
  EXPECT_GT(dark[0], dark[1] + 0.1) << dark[0] << " " << dark[1] << " " << dark[2];
  EXPECT_GT(dark[1], dark[2] + 0.1) << dark[0] << " " << dark[1] << " " << dark[2];

  const nlohmann::json settings = nlohmann::json::parse(read_text(dir.file("s.settings.json")));
  EXPECT_EQ(settings["command"], "tone");
  EXPECT_EQ(settings["source"], fs::absolute(ramp_png).string());
  EXPECT_EQ(settings["source_size"], nlohmann::json({kRampWidth, kRampHeight}));
  EXPECT_TRUE(settings["width_px"].is_null());
  EXPECT_EQ(settings["resolution"], nlohmann::json({kRampWidth, kRampHeight}));
  EXPECT_EQ(settings["style"]["marks"], "stipple");
  EXPECT_EQ(settings["style"]["seed"], 5);
  EXPECT_EQ(settings["style"]["contour"]["enabled"], false);  // the style as drawn: tone marks only
  EXPECT_GT(settings["stats"]["tone_marks"].get<int>(), 100);

  // The settings file alone (no --style, no --seed) gives the same drawing, byte for byte.
  const auto again = run_cli("tone -q " + ramp_png + " -o " + dir.file("again.svg") + " --settings " + dir.file("s.settings.json"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_text(dir.file("s.svg")), read_text(dir.file("again.svg")));
  // And another seed gives another drawing.
  const auto other = run_cli("tone -q " + ramp_png + " -o " + dir.file("other.svg") + " --style stipple --seed 6");
  ASSERT_EQ(other.exit_code, 0) << other.output;
  EXPECT_NE(read_text(dir.file("s.svg")), read_text(dir.file("other.svg")));
}

TEST_F(ToneCommand, HatchesARampDarkToLight) {
  ASSERT_NO_FATAL_FAILURE(draw(ramp_png, "h", "--style hatch"));
  expect_well_formed_svg(dir.file("h.svg"));
  EXPECT_NE(read_text(dir.file("h.svg")).find("<path"), std::string::npos);  // it draws lines
  const nlohmann::json settings = nlohmann::json::parse(read_text(dir.file("h.settings.json")));
  EXPECT_EQ(settings["style"]["marks"], "hatch");
  const std::vector<double> dark = darkness_by_thirds(dir.file("h.png"));
  EXPECT_GT(dark[0], dark[1]) << dark[0] << " " << dark[1] << " " << dark[2];
  EXPECT_GT(dark[1], dark[2]) << dark[0] << " " << dark[1] << " " << dark[2];
}

TEST_F(ToneCommand, WidthPxResamplesTheImageAndTheSettingsKeepIt) {
  ASSERT_NO_FATAL_FAILURE(draw(ramp_png, "w", "--width-px 96"));
  const Image png = read_image(dir.file("w.png"));
  EXPECT_EQ(png.width(), 96);
  EXPECT_EQ(png.height(), 64);  // the aspect ratio kept
  const nlohmann::json settings = nlohmann::json::parse(read_text(dir.file("w.settings.json")));
  EXPECT_EQ(settings["width_px"], 96);
  EXPECT_EQ(settings["source_size"], nlohmann::json({kRampWidth, kRampHeight}));
  EXPECT_EQ(settings["resolution"], nlohmann::json({96, 64}));
  const std::vector<double> dark = darkness_by_thirds(dir.file("w.png"));
  EXPECT_GT(dark[0], dark[1]);
  EXPECT_GT(dark[1], dark[2]);
  const auto again = run_cli("tone -q " + ramp_png + " -o " + dir.file("again.svg") + " --settings " + dir.file("w.settings.json"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(read_text(dir.file("w.svg")), read_text(dir.file("again.svg")));
  // Enlarging (linear interpolation) works too: a small image drawn with a pen wider than a pixel.
  ASSERT_NO_FATAL_FAILURE(draw(ramp_png, "big", "--width-px 288"));
  const Image big = read_image(dir.file("big.png"));
  EXPECT_EQ(big.width(), 288);
  EXPECT_EQ(big.height(), 192);
  const std::vector<double> big_dark = darkness_by_thirds(dir.file("big.png"));
  EXPECT_GT(big_dark[0], big_dark[1] + 0.1);
  EXPECT_GT(big_dark[1], big_dark[2] + 0.1);
}

TEST_F(ToneCommand, ColourIsTakenAsRec709LuminanceOfTheLinearRgb) {
  // Pure red: linear (1, 0, 0), luminance 0.2126. A linear gray EXR holding that luminance is
  // the same tone, so the same drawing, byte for byte.
  Image red = Image::rgb(96, 64, 0.0f);
  std::fill(red.plane(0), red.plane(0) + red.pixel_count(), 1.0f);
  write_png(red, dir.file("red_in.png"));
  write_exr(Image::gray(96, 64, static_cast<float>(0.2126 * srgb_to_linear(1.0))), dir.file("luminance.exr"));
  ASSERT_NO_FATAL_FAILURE(draw(dir.file("red_in.png"), "red", "--style stipple --dpi 100"));
  ASSERT_NO_FATAL_FAILURE(draw(dir.file("luminance.exr"), "lum", "--style stipple"));
  EXPECT_EQ(read_text(dir.file("red.svg")), read_text(dir.file("lum.svg")));
  // Displayed, that luminance is sRGB 0.4985, and an 8-bit gray PNG of it (127) inks the page
  // as much. (The red channel would leave the page white; the mean of the sRGB channels, 1/3,
  // would ink it much more.)
  write_png(Image::gray(96, 64, 127.0f / 255.0f), dir.file("gray_in.png"));
  ASSERT_NO_FATAL_FAILURE(draw(dir.file("gray_in.png"), "gray", "--style stipple --dpi 100"));
  const double from_red = mean_darkness(dir.file("red.png")), from_gray = mean_darkness(dir.file("gray.png"));
  EXPECT_GT(from_gray, 0.3);
  EXPECT_NEAR(from_red, from_gray, 0.01);
}

TEST_F(ToneCommand, MidGreyReadsMidGreyFromAnSrgbPngAndALinearExr) {
  // sRGB 128 shows mid-grey; so does linear 0.216 (its decoded value), once re-encoded.
  write_png(Image::gray(192, 128, 128.0f / 255.0f), dir.file("grey.png"));
  write_exr(Image::gray(192, 128, static_cast<float>(srgb_to_linear(128.0 / 255.0))), dir.file("grey.exr"));
  ASSERT_NO_FATAL_FAILURE(draw(dir.file("grey.png"), "png", "--style stipple --dpi 100"));
  ASSERT_NO_FATAL_FAILURE(draw(dir.file("grey.exr"), "exr", "--style stipple --dpi 100"));
  const double from_png = mean_darkness(dir.file("png.png")), from_exr = mean_darkness(dir.file("exr.png"));
  EXPECT_NEAR(from_png, 0.5, 0.1);
  EXPECT_NEAR(from_exr, from_png, 0.02);
}

TEST_F(ToneCommand, BadInputExitsWithCode2NamesTheFileAndWritesNothing) {
  write_text(dir.file("notanimage.png"), "this is text, not a PNG");
  const std::string png_bytes = read_text(ramp_png);
  write_text(dir.file("truncated.png"), png_bytes.substr(0, png_bytes.size() / 2));
  write_text(dir.file("empty.png"), "");
  write_text(dir.file("zero.hdr"), "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 4\n");
  write_text(dir.file("bad_width.json"), R"({"width_px": 3})");
  write_text(dir.file("bad_style.json"), R"({"style": {"marks": "crosshatch"}})");
  const std::string out = " -o " + dir.file("o.svg") + " --png " + dir.file("o.png");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tone " + dir.file("missing.png") + out, "missing.png"},
      {"tone " + dir.file("notanimage.png") + out, "notanimage.png"},
      {"tone " + dir.file("truncated.png") + out, "truncated.png"},
      {"tone " + dir.file("empty.png") + out, "empty.png"},
      {"tone " + dir.file("zero.hdr") + out, "zero size"},
      {"tone " + ramp_png + out + " --style crosshatch", "--style"},
      {"tone " + ramp_png + out + " --width-px 3", "--width-px"},
      {"tone " + ramp_png + out + " --settings " + dir.file("bad_width.json"), "width_px"},
      {"tone " + ramp_png + out + " --settings " + dir.file("bad_style.json"), "style.marks"},
      {"tone " + ramp_png + " -o " + dir.file("o.png"), "-o"},
      {"tone " + ramp_png + " -o " + dir.file("nofolder/o.svg"), "does not exist"},
      {"tone" + out, "image"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
    for (const char* f : {"o.svg", "o.png", "o.settings.json"}) EXPECT_FALSE(fs::exists(dir.file(f))) << args << ": " << f;
  }
}

}  // namespace
}  // namespace inkmat

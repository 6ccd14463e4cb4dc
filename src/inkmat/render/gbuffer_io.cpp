#include <algorithm>
#include <filesystem>
#include <limits>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/render/gbuffer.h>

namespace inkmat {

namespace {

// What a person sees when opening NAME.png (the .exr keeps the raw floats).
Image viewable(const std::string& name, const Image& img, const Image& mask) {
  const int w = img.width(), h = img.height();
  if (name == "normal_geometric" || name == "normal_shading") {
    Image out = Image::rgb(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (mask.at(x, y) > 0) out.set_rgb(x, y, (img.rgb_at(x, y) + Vec3{1, 1, 1}) * 0.5);
    return out;
  }
  if (name == "uv") {
    Image out = Image::rgb(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (mask.at(x, y) > 0) out.set_rgb(x, y, {img.at(x, y, 0), img.at(x, y, 1), 0});
    return out;
  }
  if (name == "depth") {
    // Normalised over the object: near is white, far is dark, background black.
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    for (std::size_t i = 0; i < img.pixel_count(); ++i)
      if (mask.data()[i] > 0) { lo = std::min(lo, img.data()[i]); hi = std::max(hi, img.data()[i]); }
    Image out = Image::gray(w, h);
    const float range = hi > lo ? hi - lo : 1.0f;
    for (std::size_t i = 0; i < img.pixel_count(); ++i)
      if (mask.data()[i] > 0) out.data()[i] = 1.0f - 0.8f * (img.data()[i] - lo) / range;
    return out;
  }
  return img;  // mask, tone, specular maps: already exposed values in [0,1] (clamped on write)
}

}  // namespace

void write_photoreal_png(const GBuffer& g, const std::string& path) {
  write_png(g.photoreal, path, {8, true});
}

void write_gbuffer(const GBuffer& g, const std::string& dir) {
  namespace fs = std::filesystem;
  const bool existed = fs::exists(dir);
  std::error_code ec;
  if (!existed && !fs::create_directories(dir, ec))
    throw InputError(dir, "", "cannot create the output folder: " + ec.message());
  if (!fs::is_directory(dir)) throw InputError(dir, "", "expected a folder, but a file of that name exists");
  std::vector<std::string> written;
  try {
    for (const auto& [name, img] : g.named()) {
      const std::string base = (fs::path(dir) / name).string();
      write_exr(*img, base + ".exr");
      written.push_back(base + ".exr");
      if (name == "photoreal") write_photoreal_png(g, base + ".png");
      else write_png(viewable(name, *img, g.mask), base + ".png");
      written.push_back(base + ".png");
    }
  } catch (...) {
    for (const auto& f : written) fs::remove(f, ec);
    if (!existed) fs::remove_all(dir, ec);
    throw;
  }
}

}  // namespace inkmat

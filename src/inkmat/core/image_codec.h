#pragma once
// The boundary between core/image_io.cpp and the OpenImageIO codec module
// (libinkmat_image_codec.so, from image_codec_oiio.cpp), which image_io loads with dlopen on the
// first image read or written. OpenImageIO brings ~260 shared libraries (FFmpeg, GDAL, DCMTK,
// OpenVDB ...); linked into every program they cost ~0.35 s of start-up and ~75 MB of memory
// per process, also for the many commands that touch no image file. Internal: not installed.
//
// The module uses no inkmat symbol: only these plain types, and InputError (header-only), which
// it throws with the file's path for every problem of the file.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace inkmat {

enum class ImageFormat { png, jpeg, exr, hdr, unknown };

/// The format's name in messages ("PNG", "Radiance .hdr"); inline, so the module needs no symbol.
inline const char* format_name(ImageFormat f) {
  switch (f) {
    case ImageFormat::png: return "PNG";
    case ImageFormat::jpeg: return "JPEG";
    case ImageFormat::exr: return "OpenEXR";
    case ImageFormat::hdr: return "Radiance .hdr";
    default: return "image";
  }
}

/// A decoded image: planar floats, channel c of (x, y) at data[(c * height + y) * width + x].
struct DecodedImage {
  int width = 0, height = 0;
  std::vector<std::string> channel_names;
  std::vector<float> data;
};

/// What to encode: `strip(y0, y1)` returns rows [y0, y1) interleaved in `sample` type.
struct EncodeSpec {
  enum class Sample { u8, u16, f32 };
  int width = 0, height = 0, channels = 0;
  Sample sample = Sample::u8;
  std::vector<std::string> channel_names;  // EXR: written, and their order recorded
};

struct ImageCodec {
  /// Reads the file at `path` (its format told from the content); a header larger than
  /// max_side_px / max_pixels, or whose decoding would take more than max_bytes, is refused
  /// before any pixel is decoded.
  DecodedImage (*read)(const std::string& path, ImageFormat format, int max_side_px, std::int64_t max_pixels,
                       std::int64_t max_bytes);
  /// Encodes into `temp_path` as `format` (png or exr); errors name `path`, the target.
  void (*write)(ImageFormat format, const std::string& temp_path, const std::string& path, const EncodeSpec& spec,
                const std::function<const void*(int y0, int y1)>& strip);
};

}  // namespace inkmat

/// The module's one exported symbol.
extern "C" const inkmat::ImageCodec* inkmat_image_codec();

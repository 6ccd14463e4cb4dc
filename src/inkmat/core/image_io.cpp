#include <inkmat/core/image_io.h>

#include <sys/statvfs.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include <dlfcn.h>

#include <inkmat/core/budget.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_codec.h>
#include <inkmat/core/input_file.h>
#include <inkmat/core/install_paths.h>
#include <inkmat/core/interrupt.h>

// Sanitizer builds (here, in the object every program that reads or writes an image links):
// fontconfig (behind cairo's toy font API) keeps a few hundred bytes of its
// configuration and resolved patterns for the life of the process where LeakSanitizer cannot
// see them, and reports them at exit from every program that drew text (the CLI included,
// whose exit code LSan would then change). They are allocated once, not per call. PLplot's
// cairo driver draws its text with pango, which caches fonts the same way.
#if defined(__SANITIZE_ADDRESS__)
#define INKMAT_LSAN_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define INKMAT_LSAN_HOOK 1
#endif
#endif
#ifdef INKMAT_LSAN_HOOK
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  // OpenImageIO 2.4 keeps the error string of a failed ImageInput read in storage it never
  // frees (seen reading a truncated PNG); the leak is the library's, once per failed read.
  return "leak:libfontconfig.so\nleak:libpango-1.0.so\nleak:libpangoft2-1.0.so\nleak:libOpenImageIO.so\n";
}
#endif

namespace inkmat {
namespace {

namespace fs = std::filesystem;

// Decoding and encoding is OpenImageIO's, in the codec module (core/image_codec.h) loaded on
// first use. What stays here: the file checks and the format detection that give the errors
// their wording, the conversion to and from Image's planar floats, and atomic writing.

constexpr const char* kAccepted = "accepted formats: PNG, JPEG, OpenEXR (.exr) and Radiance (.hdr)";

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path, "", what); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The first bytes of the file (magic numbers, a Radiance header), after the gate of
// core/input_file.h (missing, a folder, a FIFO, too large) and the checks whose messages
// OpenImageIO would word less plainly: unreadable, empty.
std::string read_head(const std::string& path) {
  check_input_file(path, kImageFileLimit);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path, "cannot open the file: " + errno_text(errno));
  std::string head(4096, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f));
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) fail(path, "cannot read the file: " + errno_text(err));
  if (head.empty()) fail(path, "the file is empty (0 bytes); expected an image");
  return head;
}

// OpenEXR (3.1) allocates a header attribute of a type it does not know, and a preview image,
// at the size the file claims before reading it: a 388-byte file that claims a 1.9 GB attribute
// (found by fuzz_exr) took 1.9 GB. So the header is walked first the way OpenEXR reads it —
// a known type's value at its own size whatever the file claims, a channel list up to its
// empty name, a preview by its width and height, anything else by the size given — and a size
// beyond what the file holds is refused. Nothing is allocated; values are skipped unread.
void check_exr_header(const std::string& path, const ImageSizeLimit& limit) {
  std::error_code ec;
  const auto file_size = static_cast<std::int64_t>(fs::file_size(path, ec));
  if (ec) return;  // the codec reports the file
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return;
  unsigned char version[8];
  if (std::fread(version, 1, 8, f.get()) != 8) return;
  const bool multipart = (version[5] & 0x10) != 0, long_names = (version[5] & 0x04) != 0;
  const std::size_t max_name = long_names ? 255 : 31;
  const auto corrupt = [&](const std::string& why) { fail(path, "corrupt OpenEXR header: " + why); };
  const auto left = [&] { return file_size - static_cast<std::int64_t>(std::ftell(f.get())); };
  const auto read_name = [&](std::string& name) {  // false at the end of the file
    name.clear();
    for (int c; (c = std::fgetc(f.get())) != 0;) {
      if (c == EOF) return false;
      if (name.size() >= max_name) corrupt("a name longer than " + std::to_string(max_name) + " bytes");
      name.push_back(static_cast<char>(c));
    }
    return true;
  };
  const auto read_u32 = [&](std::uint32_t& v) {
    unsigned char b[4];
    if (std::fread(b, 1, 4, f.get()) != 4) return false;
    v = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 | static_cast<std::uint32_t>(b[2]) << 16 |
        static_cast<std::uint32_t>(b[3]) << 24;
    return true;
  };
  const auto skip = [&](std::int64_t bytes, const std::string& what) {
    if (bytes < 0 || bytes > left())
      corrupt(what + " claims " + std::to_string(bytes) + " bytes, and the file has " + std::to_string(std::max<std::int64_t>(0, left())) + " left");
    return std::fseek(f.get(), static_cast<long>(bytes), SEEK_CUR) == 0;
  };
  // The types OpenEXR reads at their own size.
  static const std::pair<const char*, int> kFixed[] = {
      {"box2i", 16},  {"box2f", 16}, {"chromaticities", 32}, {"compression", 1}, {"double", 8}, {"envmap", 1},
      {"float", 4},   {"int", 4},    {"keycode", 28},        {"lineOrder", 1},   {"m33f", 36},  {"m44f", 64},
      {"m33d", 72},   {"m44d", 128}, {"rational", 8},        {"tiledesc", 9},    {"timecode", 8}, {"v2i", 8},
      {"v2f", 8},     {"v2d", 16},   {"v3i", 12},            {"v3f", 12},        {"v3d", 24},   {"deepImageState", 1}};
  constexpr int kMaxParts = 1000, kMaxAttributes = 100000, kMaxChannels = 100000;
  for (int part = 0; part < kMaxParts; ++part) {
    int attributes = 0;
    for (std::string name, type; read_name(name) && !name.empty(); ++attributes) {
      if (attributes >= kMaxAttributes) corrupt("more than 100000 attributes");
      std::uint32_t size_field = 0;
      if (!read_name(type) || !read_u32(size_field)) return;  // truncated: the codec says so
      const auto size = static_cast<std::int64_t>(static_cast<std::int32_t>(size_field));
      const std::string what = "the attribute '" + name + "' (" + type + ")";
      if (size < 0) corrupt(what + " has a negative size");
      int fixed = -1;
      for (const auto& [t, bytes] : kFixed)
        if (type == t) fixed = bytes;
      if (name == "dataWindow" && type == "box2i") {
        // OpenEXR sizes its line and tile buffers by the data window when it opens the file,
        // before OpenImageIO hands us the size: a 1.3 KB file claiming 2621448 x 8 pixels took
        // 500 MB (found by fuzz_exr). So the window is checked here, against the same limit.
        std::uint32_t box[4];
        for (std::uint32_t& v : box)
          if (!read_u32(v)) return;
        const std::int64_t w = std::int64_t{static_cast<std::int32_t>(box[2])} - static_cast<std::int32_t>(box[0]) + 1;
        const std::int64_t h = std::int64_t{static_cast<std::int32_t>(box[3])} - static_cast<std::int32_t>(box[1]) + 1;
        const std::string size_text = std::to_string(w) + "x" + std::to_string(h);
        if (w <= 0 || h <= 0) fail(path, "the OpenEXR image has zero size (" + size_text + ")");
        if (w > limit.max_side_px || h > limit.max_side_px)
          fail(path, "the OpenEXR image is " + size_text + ", larger than the " + std::to_string(limit.max_side_px) +
                         " pixels per side accepted here");
        if (w * h > limit.max_pixels)
          fail(path, "the OpenEXR image is " + size_text + ", more than the " + std::to_string(limit.max_pixels) +
                         " pixels accepted here");
      } else if (name == "tiles" && type == "tiledesc") {
        std::uint32_t tile_w = 0, tile_h = 0;
        if (!read_u32(tile_w) || !read_u32(tile_h) || !skip(1, what)) return;
        if (tile_w == 0 || tile_h == 0 || tile_w > 65536 || tile_h > 65536)
          corrupt("tiles of " + std::to_string(tile_w) + "x" + std::to_string(tile_h) + " pixels (expected 1 to 65536 a side)");
      } else if (fixed >= 0) {
        if (!skip(fixed, what)) return;
      } else if (type == "chlist") {
        std::string channel;
        for (int c = 0; read_name(channel) && !channel.empty(); ++c) {
          if (c >= kMaxChannels) corrupt(what + " lists more than 100000 channels");
          if (!skip(16, what)) return;
        }
      } else if (type == "preview") {
        std::uint32_t w = 0, h = 0;
        if (!read_u32(w) || !read_u32(h)) return;
        // Unsigned 32-bit sides: their product fits in 64 unsigned bits, not always in a signed
        // int64 (found by fuzz_jpeg, which reads whatever format the content is).
        const std::uint64_t pixels = std::uint64_t{w} * h;
        const std::string preview = what + " of " + std::to_string(w) + "x" + std::to_string(h) + " pixels";
        if (pixels > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / 4))
          corrupt(preview + " claims more bytes than any file holds");
        if (!skip(4 * static_cast<std::int64_t>(pixels), preview)) return;
      } else if (!skip(size, what)) {
        return;
      }
    }
    if (!multipart || attributes == 0) return;
  }
}

bool starts_with(const std::string& b, const char* magic, std::size_t n) {
  return b.size() >= n && std::memcmp(b.data(), magic, n) == 0;
}

using Format = ImageFormat;

Format detect_format(const std::string& b) {
  if (starts_with(b, "\x89PNG\r\n\x1a\n", 8)) return Format::png;
  if (starts_with(b, "\xff\xd8\xff", 3)) return Format::jpeg;
  if (starts_with(b, "\x76\x2f\x31\x01", 4)) return Format::exr;
  if (starts_with(b, "#?RADIANCE", 10) || starts_with(b, "#?RGBE", 6)) return Format::hdr;
  return Format::unknown;
}

// Names what an unaccepted file looks like, so the message says more than "unknown".
std::string describe_unknown(const std::string& b, const std::string& path) {
  std::string kind;
  if (starts_with(b, "II*\0", 4) || starts_with(b, "MM\0*", 4)) kind = "a TIFF file";
  else if (starts_with(b, "BM", 2)) kind = "a BMP file";
  else if (starts_with(b, "GIF8", 4)) kind = "a GIF file";
  else if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0 && std::memcmp(b.data() + 8, "WEBP", 4) == 0)
    kind = "a WebP file";
  else if (starts_with(b, "\x89PNG", 4)) kind = "a PNG file with a damaged signature";
  else if (starts_with(b, "\xff\xd8", 2)) kind = "a JPEG file with a damaged start";
  else {
    const std::size_t n = std::min<std::size_t>(b.size(), 512);
    const bool text = std::all_of(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n), [](char ch) {
      const auto c = static_cast<unsigned char>(ch);
      return c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7f) || c >= 0x80;
    });
    kind = text ? "text" : "unrecognised binary data";
  }
  const std::string ext = lower(fs::path(path).extension().string());
  std::string claimed;
  if (ext == ".png") claimed = " although the name ends in .png (no PNG signature)";
  else if (ext == ".jpg" || ext == ".jpeg") claimed = " although the name ends in " + ext + " (no JPEG start marker)";
  else if (ext == ".exr") claimed = " although the name ends in .exr (no OpenEXR magic number)";
  else if (ext == ".hdr" || ext == ".pic") claimed = " although the name ends in " + ext + " (no #?RADIANCE header)";
  return "unknown image format: the content is " + kind + claimed + "; " + kAccepted;
}


std::uint16_t quantise(float v, bool encode, double max) {
  double d = std::isnan(v) ? 0.0 : std::clamp(static_cast<double>(v), 0.0, 1.0);
  if (encode) d = linear_to_srgb(d);
  // d * max is in [0, max]: truncating d * max + 0.5 rounds half up, as std::lround does for
  // non-negative values, without its library call (a third of writing a PNG).
  return static_cast<std::uint16_t>(d * max + 0.5);
}

#ifndef INKMAT_CODEC_DIR
#define INKMAT_CODEC_DIR ""
#endif
constexpr const char* kCodecFile = "libinkmat_image_codec.so";

// The codec module, loaded once: from $INKMAT_IMAGE_CODEC if set, else from the installation's
// helper folders (core/install_paths.h), else from where the build put it. An installation problem, not the user's input:
// a failure is an internal error naming every place looked at.
const ImageCodec& codec() {
  static const ImageCodec* loaded = [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("INKMAT_IMAGE_CODEC"); env && *env) candidates.emplace_back(env);
    std::error_code ec;
    for (const fs::path& folder : helper_folders()) candidates.push_back((folder / kCodecFile).string());
    if (*INKMAT_CODEC_DIR) candidates.push_back((fs::path(INKMAT_CODEC_DIR) / kCodecFile).string());
    std::string tried;
    for (const std::string& path : candidates) {
      if (!fs::exists(path, ec)) {
        tried += "\n  " + path + ": not there";
        continue;
      }
      void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!module) {
        tried += "\n  " + path + ": " + ::dlerror();
        continue;
      }
      using Entry = const ImageCodec* (*)();
      if (auto entry = reinterpret_cast<Entry>(::dlsym(module, "inkmat_image_codec"))) return entry();
      tried += "\n  " + path + ": no inkmat_image_codec symbol";
    }
    throw std::runtime_error(std::string("cannot load the image codec module ") + kCodecFile +
                             " (set INKMAT_IMAGE_CODEC to its path); looked at:" + tried);
  }();
  return *loaded;
}

}  // namespace

Image read_image(const std::string& path, const ImageSizeLimit& limit) {
  const std::string head = read_head(path);
  const Format format = detect_format(head);
  if (format == Format::unknown) fail(path, describe_unknown(head, path));
  if (format == Format::hdr && head.find("FORMAT=32-bit_rle_xyze") != std::string::npos)
    fail(path, "unsupported Radiance .hdr file: XYZE data (only RGBE is read)");
  if (format == Format::exr) check_exr_header(path, limit);
  try {
    DecodedImage decoded = codec().read(path, format, limit.max_side_px, limit.max_pixels, resource_budget().memory_bytes);
    Image image(decoded.width, decoded.height, std::move(decoded.channel_names));
    if (decoded.data.size() != image.data().size()) fail(path, "the decoder returned " + std::to_string(decoded.data.size()) + " samples for a " + std::to_string(decoded.width) + "x" + std::to_string(decoded.height) + " image");
    std::copy(decoded.data.begin(), decoded.data.end(), image.data().begin());
    return image;
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(path, std::string("not enough memory to read the ") + format_name(format) + " image");
  } catch (const std::exception& e) {
    fail(path, std::string("corrupt or truncated ") + format_name(format) + " file: " + e.what());
  }
}

void write_png(const Image& image, const std::string& path, const PngWriteOptions& options) {
  INKMAT_CHECK(options.bit_depth == 8 || options.bit_depth == 16, "bit_depth " << options.bit_depth);
  INKMAT_CHECK(!image.empty(), image.width() << "x" << image.height());
  INKMAT_CHECK(image.channels() == 1 || image.channels() >= 3, image.channels() << " channels");
  const int out = image.channels() == 1 ? 1 : 3;
  const bool deep = options.bit_depth == 16;
  const double max = deep ? 65535.0 : 255.0;
  EncodeSpec spec;
  spec.width = image.width();
  spec.height = image.height();
  spec.channels = out;
  spec.sample = deep ? EncodeSpec::Sample::u16 : EncodeSpec::Sample::u8;
  std::vector<std::uint16_t> deep_strip;
  std::vector<unsigned char> strip;
  auto fill = [&](int y0, int y1) -> const void* {
    const std::size_t samples = static_cast<std::size_t>(y1 - y0) * static_cast<std::size_t>(image.width()) * out;
    if (deep) deep_strip.resize(samples);
    else strip.resize(samples);
    const std::size_t row = static_cast<std::size_t>(image.width());
    for (int k = 0; k < out; ++k) {  // plane by plane: each read in order
      const float* src = image.plane(k) + static_cast<std::size_t>(y0) * row;
      for (std::size_t p = 0, n = static_cast<std::size_t>(y1 - y0) * row; p < n; ++p) {
        const std::uint16_t q = quantise(src[p], options.encode_srgb, max);
        if (deep) deep_strip[p * out + k] = q;
        else strip[p * out + k] = static_cast<unsigned char>(q);
      }
    }
    return deep ? static_cast<const void*>(deep_strip.data()) : strip.data();
  };
  write_atomically(path, [&](const std::string& temp) { codec().write(Format::png, temp, path, spec, fill); });
}

void write_exr(const Image& image, const std::string& path) {
  INKMAT_CHECK(!image.empty(), image.width() << "x" << image.height());
  INKMAT_CHECK(image.channels() > 0, "no channels");
  const std::vector<std::string>& names = image.channel_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    INKMAT_CHECK(!names[i].empty(), "channel " << i << " has an empty name");
    INKMAT_CHECK(std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), names[i]) ==
                     names.begin() + static_cast<std::ptrdiff_t>(i),
                 "channel name \"" << names[i] << "\" repeats");
  }
  const int channels = image.channels();
  EncodeSpec spec;
  spec.width = image.width();
  spec.height = image.height();
  spec.channels = channels;
  spec.sample = EncodeSpec::Sample::f32;
  spec.channel_names = names;
  std::vector<float> strip;
  auto fill = [&](int y0, int y1) -> const void* {
    const std::size_t row = static_cast<std::size_t>(image.width()), n = static_cast<std::size_t>(y1 - y0) * row;
    const std::size_t stride = static_cast<std::size_t>(channels);
    strip.resize(n * stride);
    for (int c = 0; c < channels; ++c) {
      const float* plane = image.plane(c) + static_cast<std::size_t>(y0) * row;
      for (std::size_t i = 0; i < n; ++i) strip[i * stride + static_cast<std::size_t>(c)] = plane[i];
    }
    return strip.data();
  };
  write_atomically(path, [&](const std::string& temp) { codec().write(Format::exr, temp, path, spec, fill); });
}

namespace {

// The transaction in force (OutputTransaction), shared by all threads of the process.
struct PendingOutputs {
  std::mutex mutex;
  bool active = false;
  struct Pending {
    std::string temp, target;
    std::unique_ptr<RemoveOnInterrupt> guard;
  };
  std::vector<Pending> files;
  std::vector<std::string> created_folders;  // outermost first
  std::vector<std::unique_ptr<RemoveOnInterrupt>> created_folder_guards;
  struct StagedFolder {
    std::string stage, target;  // absolute, normalised; a scratch folder has no target
    std::unique_ptr<RemoveOnInterrupt> guard;
  };
  std::vector<StagedFolder> folders;
  /// Whether `absolute_path` lies inside a staged folder (its writes are not held back).
  bool in_staged_folder(const fs::path& absolute_path) const {
    for (const StagedFolder& f : folders) {
      const fs::path rel = absolute_path.lexically_relative(f.stage);
      if (!rel.empty() && *rel.begin() != "..") return true;
    }
    return false;
  }
};
PendingOutputs& pending_outputs() {
  static PendingOutputs p;
  return p;
}

}  // namespace

OutputTransaction::OutputTransaction() {
  PendingOutputs& p = pending_outputs();
  std::lock_guard<std::mutex> lock(p.mutex);
  INKMAT_CHECK(!p.active, "one OutputTransaction at a time");
  p.active = true;
}

OutputTransaction::~OutputTransaction() {
  discard_outputs();
  PendingOutputs& p = pending_outputs();
  std::lock_guard<std::mutex> lock(p.mutex);
  p.active = false;
}

void discard_outputs() {
  PendingOutputs& p = pending_outputs();
  std::lock_guard<std::mutex> lock(p.mutex);
  std::error_code ec;
  for (const PendingOutputs::Pending& f : p.files) fs::remove(f.temp, ec);
  for (const PendingOutputs::StagedFolder& f : p.folders) fs::remove_all(f.stage, ec);
  for (auto it = p.created_folders.rbegin(); it != p.created_folders.rend(); ++it) fs::remove_all(*it, ec);
  p.files.clear();
  p.folders.clear();
  p.created_folders.clear();
  p.created_folder_guards.clear();
}

void create_output_folder(const std::string& folder) {
  PendingOutputs& p = pending_outputs();
  std::error_code ec;
  // The outermost missing ancestor is what must go again.
  fs::path missing;
  for (fs::path f = fs::absolute(folder); !f.empty() && !fs::exists(f, ec); f = f.parent_path()) {
    missing = f;
    if (f == f.parent_path()) break;
  }
  fs::create_directories(folder);  // throws filesystem_error naming the path
  std::lock_guard<std::mutex> lock(p.mutex);
  if (!missing.empty() && p.active) {
    p.created_folders.push_back(missing.string());
    p.created_folder_guards.push_back(std::make_unique<RemoveOnInterrupt>(missing.string(), RemoveOnInterrupt::Kind::folder));
  }
}

std::string stage_output_folder(const std::string& target, const std::string& option) {
  PendingOutputs& p = pending_outputs();
  {
    std::lock_guard<std::mutex> lock(p.mutex);
    INKMAT_CHECK(p.active, "stage_output_folder needs an OutputTransaction");
  }
  if (target.empty()) throw InputError("", option, "expected an output folder");
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw InputError(target, option, "expected a folder, and this is a file");
  const fs::path absolute = fs::absolute(target).lexically_normal();
  // "out/" normalises to "out/" with an empty file name: the folder is its parent path then.
  const fs::path folder = absolute.has_filename() ? absolute : absolute.parent_path();
  create_output_folder(folder.parent_path().string());
  const fs::path stage = folder.parent_path() / ("." + folder.filename().string() + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(stage, ec);  // left by an earlier process of the same pid that was killed
  fs::create_directory(stage);  // throws filesystem_error naming the path
  std::lock_guard<std::mutex> lock(p.mutex);
  for (const PendingOutputs::StagedFolder& f : p.folders)
    if (f.target == folder.string()) throw InputError(target, option, "this command writes the folder twice");
  p.folders.push_back({stage.string(), folder.string(),
                       std::make_unique<RemoveOnInterrupt>(stage.string(), RemoveOnInterrupt::Kind::folder)});
  return stage.string();
}

std::string scratch_folder(const std::string& name) {
  PendingOutputs& p = pending_outputs();
  const fs::path folder = fs::temp_directory_path() / ("inkmat-" + name + "-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(folder, ec);
  fs::create_directories(folder);
  std::lock_guard<std::mutex> lock(p.mutex);
  INKMAT_CHECK(p.active, "scratch_folder needs an OutputTransaction");
  p.folders.push_back({folder.string(), "", std::make_unique<RemoveOnInterrupt>(folder.string(), RemoveOnInterrupt::Kind::folder)});
  return folder.string();
}

namespace {
/// Moves the files of `stage` into `target`, keeping target's other files; removes `stage`.
void merge_staged_folder(const fs::path& stage, const fs::path& target) {
  std::error_code ec;
  if (target.empty()) {  // a scratch folder
    fs::remove_all(stage, ec);
    return;
  }
  if (!fs::exists(target, ec)) {
    fs::rename(stage, target, ec);  // the common case: one atomic rename
    if (!ec) return;
  }
  if (!fs::is_directory(target, ec)) fail(target.string(), "cannot write: expected a folder, and this is a file");
  // Every clash is found before anything moves, so that a refused merge changes nothing.
  std::vector<std::pair<fs::path, fs::path>> moves;
  for (auto it = fs::recursive_directory_iterator(stage); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path to = target / it->path().lexically_relative(stage);
    const bool folder = it->is_directory();
    if (fs::exists(to, ec) && fs::is_directory(to, ec) != folder)
      fail(to.string(), folder ? "cannot write: expected a folder here, and this is a file"
                               : "cannot write: expected a file here, and this is a folder");
    if (!folder) moves.emplace_back(it->path(), to);
  }
  for (const auto& [from, to] : moves) {
    fs::create_directories(to.parent_path());
    fs::rename(from, to, ec);
    if (ec) fail(to.string(), "cannot write: moving it out of " + stage.filename().string() + " failed: " + ec.message());
  }
  fs::remove_all(stage, ec);
}
}  // namespace

void OutputTransaction::commit() { commit_outputs(); }

void commit_outputs() {
  PendingOutputs& p = pending_outputs();
  std::lock_guard<std::mutex> lock(p.mutex);
  for (PendingOutputs::Pending& f : p.files) {
    std::error_code ec;
    fs::rename(f.temp, f.target, ec);
    if (ec) fail(f.target, "cannot write: renaming the temporary " + fs::path(f.temp).filename().string() + " failed: " + ec.message());
    f.temp.clear();
  }
  p.files.clear();
  for (const PendingOutputs::StagedFolder& f : p.folders) merge_staged_folder(f.stage, f.target);
  p.folders.clear();
  p.created_folders.clear();  // kept: they hold the outputs now
  p.created_folder_guards.clear();
}

namespace {
// Why a write into `folder` failed, as far as the system can tell ("" when it cannot): the
// errno of the failure when it names a cause, else the file system's state.
std::string write_failure_reason(const fs::path& folder, int err) {
  switch (err) {
    case ENOSPC: case EDQUOT: case EROFS: case EACCES: case EPERM: case EIO: case EFBIG: case ENAMETOOLONG:
      return errno_text(err);
    default: break;
  }
  struct statvfs fsinfo{};
  const std::string dir = folder.empty() ? std::string(".") : folder.string();
  if (::statvfs(dir.c_str(), &fsinfo) == 0) {
    if (fsinfo.f_flag & ST_RDONLY) return errno_text(EROFS);
    if (fsinfo.f_bavail == 0 || fsinfo.f_favail == 0) return errno_text(ENOSPC) + " (the file system of " + dir + " is full)";
  }
  if (::access(dir.c_str(), W_OK) != 0) return errno_text(EACCES);
  return "";
}
}  // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string& temp_path)>& write) {
  // The temporary lives beside the target so that the rename stays within one file system and is
  // atomic: readers see the old file or the new one, never a partial one. pid + counter keep
  // temporaries of concurrent writers (threads or processes) apart.
  static std::atomic<unsigned long long> counter{0};
  const fs::path target(path);
  const fs::path folder = target.parent_path();
  std::error_code ec;
  if (!folder.empty() && !fs::is_directory(folder, ec))
    fail(path, "cannot write: the folder " + folder.string() + " does not exist");
  const fs::path temp = folder / ("." + target.stem().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(counter.fetch_add(1)) + target.extension().string());
  auto guard = std::make_unique<RemoveOnInterrupt>(temp.string());
  try {
    write(temp.string());
    PendingOutputs& pending = pending_outputs();
    {
      std::lock_guard<std::mutex> lock(pending.mutex);
      if (pending.active && !pending.in_staged_folder(fs::absolute(target).lexically_normal())) {
        const std::string absolute_target = fs::absolute(target).lexically_normal().string();
        for (const PendingOutputs::Pending& f : pending.files)
          if (f.target == absolute_target) fail(path, "this command writes the file twice (two outputs name the same path)");
        pending.files.push_back({temp.string(), absolute_target, std::move(guard)});
        return;
      }
    }
    fs::rename(temp, target, ec);
    if (ec) fail(path, "cannot write: renaming the temporary " + temp.filename().string() + " failed: " + ec.message());
  } catch (const InputError& e) {
    // Writers report that they failed; the system knows why (a full disk, no permission).
    const int err = errno;
    fs::remove(temp, ec);
    const std::string reason = write_failure_reason(folder, err);
    if (reason.empty() || e.expected().find(reason) != std::string::npos) throw;
    throw InputError(e.file(), e.where(), e.expected() + " (" + reason + ")");
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
}

void write_text_atomically(const std::string& path, const std::string& text) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) fail(path, "cannot write the file");
  });
}

double srgb_to_linear(double encoded) {
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double linear) {
  return linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

void decode_srgb(Image& image) {
  // Colour is channels 0..2; a gray (or gray+alpha) image has it in channel 0 only.
  const int colour = image.channels() >= 3 ? 3 : std::min(image.channels(), 1);
  for (int c = 0; c < colour; ++c) {
    float* p = image.plane(c);
    for (std::size_t i = 0; i < image.pixel_count(); ++i) p[i] = static_cast<float>(srgb_to_linear(p[i]));
  }
}

}  // namespace inkmat

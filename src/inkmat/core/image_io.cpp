#include <inkmat/core/image_io.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include <OpenImageIO/imageio.h>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>
#include <inkmat/core/interrupt.h>

namespace inkmat {
namespace {

namespace fs = std::filesystem;

// Decoding and encoding is OpenImageIO's. What stays here: the file checks and the format
// detection that give the errors their wording, the size limits checked before any pixel is
// allocated, the truncation checks OpenImageIO leaves to the caller (see read_with_oiio), and the
// conversion to and from Image's planar floats.

constexpr const char* kAccepted = "accepted formats: PNG, JPEG, OpenEXR (.exr) and Radiance (.hdr)";
// Limits against absurd headers: 2^20 per side, 2^30 pixels, and 2^32 samples (16 GiB as float).
constexpr std::int64_t kMaxChannels = 64;
// write_exr records the channel order here: OpenEXR itself stores channels sorted by name.
constexpr const char* kChannelOrderAttribute = "inkmatChannelOrder";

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

bool starts_with(const std::string& b, const char* magic, std::size_t n) {
  return b.size() >= n && std::memcmp(b.data(), magic, n) == 0;
}

enum class Format { png, jpeg, exr, hdr, unknown };

Format detect_format(const std::string& b) {
  if (starts_with(b, "\x89PNG\r\n\x1a\n", 8)) return Format::png;
  if (starts_with(b, "\xff\xd8\xff", 3)) return Format::jpeg;
  if (starts_with(b, "\x76\x2f\x31\x01", 4)) return Format::exr;
  if (starts_with(b, "#?RADIANCE", 10) || starts_with(b, "#?RGBE", 6)) return Format::hdr;
  return Format::unknown;
}

const char* format_name(Format f) {
  switch (f) {
    case Format::png: return "PNG";
    case Format::jpeg: return "JPEG";
    case Format::exr: return "OpenEXR";
    case Format::hdr: return "Radiance .hdr";
    default: return "image";
  }
}

// OpenImageIO's plugin for each format: chosen from the content, never from the file name.
const char* oiio_format(Format f) {
  switch (f) {
    case Format::png: return "png";
    case Format::jpeg: return "jpeg";
    case Format::exr: return "openexr";
    case Format::hdr: return "hdr";
    default: return "";
  }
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

void check_size(const std::string& path, const char* format, std::int64_t w, std::int64_t h, std::int64_t channels,
                const ImageSizeLimit& limit) {
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  if (w <= 0 || h <= 0) fail(path, std::string("the ") + format + " image has zero size (" + size + ")");
  if (w > limit.max_side_px || h > limit.max_side_px)
    fail(path, std::string("the ") + format + " image is " + size + ", larger than the " +
                   std::to_string(limit.max_side_px) + " pixels per side accepted here");
  if (w * h > limit.max_pixels)
    fail(path, std::string("the ") + format + " image is " + size + ", more than the " +
                   std::to_string(limit.max_pixels) + " pixels accepted here");
  if (channels > kMaxChannels)
    fail(path, std::string("the ") + format + " image has " + std::to_string(channels) + " channels (expected at most " +
                   std::to_string(kMaxChannels) + ")");
}

// OpenImageIO's messages come as several lines, often one problem told twice: one line,
// each distinct part once.
std::string one_line(const std::string& message) {
  std::vector<std::string> parts;
  std::istringstream lines(message);
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (line.empty() || line == "PNG library error") continue;  // says nothing beyond the line before
    if (std::none_of(parts.begin(), parts.end(), [&](const std::string& p) { return p.find(line) != std::string::npos; }))
      parts.push_back(line);
  }
  std::string joined;
  for (const std::string& p : parts) joined += (joined.empty() ? "" : "; ") + p;
  return joined.empty() ? "no reason given" : joined;
}

bool mentions(const std::string& message, std::initializer_list<const char*> words) {
  const std::string m = lower(message);
  return std::any_of(words.begin(), words.end(), [&](const char* w) { return m.find(w) != std::string::npos; });
}

// What the decoders say when the data stops early (libpng, libjpeg, OpenEXR, OpenImageIO's RGBE).
bool says_truncated(const std::string& message) {
  return mentions(message, {"end of file", "premature end", "unexpected end", "early end"});
}

// Turns a decoder's complaint into what is wrong with the file, followed by its own words.
[[noreturn]] void fail_decoding(const std::string& path, Format format, const std::string& message) {
  const std::string said = one_line(message);
  const std::string name = format_name(format);
  std::string what;
  if (says_truncated(said)) what = "truncated " + name + " file: it ends before its image data does";
  else if (mentions(said, {"crc error"})) what = "corrupt " + name + " file: CRC mismatch in one of its chunks";
  else if (format == Format::png && mentions(said, {"data check", "invalid distance", "invalid block", "invalid code",
                                                     "invalid stored", "too many length"}))
    what = "corrupt PNG file: its compressed image data is damaged (zlib: bad checksum or deflate stream)";
  else if (format == Format::png && mentions(said, {"ihdr"}))
    what = "corrupt PNG file: its header (IHDR chunk) is invalid: zero size, too large, or an unknown bit depth or colour type";
  else if (format == Format::exr && mentions(said, {"subsampled"}))
    what = "unsupported OpenEXR file: subsampled channels (luminance/chroma files among them)";
  else if (format == Format::hdr && mentions(said, {"image size specifier"}))
    what = "corrupt Radiance .hdr file: missing or unreadable resolution line (expected \"-Y H +X W\" after the blank line "
           "that ends the header)";
  else if (format == Format::hdr && mentions(said, {"format specifier"}))
    what = "corrupt Radiance .hdr file: no FORMAT=32-bit_rle_rgbe line in its header";
  else what = "corrupt or truncated " + name + " file";
  fail(path, what + " (OpenImageIO: " + said + ")");
}

// Which of the file's channels to read, under which names. EXR: the order write_exr recorded;
// else R,G,B; else Y; else every channel, sorted by name as OpenEXR stores them. Other formats:
// R,G,B or one gray Y; alpha is dropped.
struct ChannelChoice {
  std::vector<int> index;
  std::vector<std::string> names;
};

ChannelChoice choose_channels(const OIIO::ImageSpec& spec, Format format) {
  ChannelChoice choice;
  auto add = [&](const std::string& name, const std::string& as) {
    choice.index.push_back(spec.channelindex(name));
    choice.names.push_back(as);
  };
  if (format != Format::exr) {
    if (spec.nchannels >= 3) {
      choice.index = {0, 1, 2};
      choice.names = {"R", "G", "B"};
    } else {
      choice.index = {0};
      choice.names = {"Y"};
    }
    return choice;
  }
  std::vector<std::string> all(spec.channelnames.begin(), spec.channelnames.end());
  std::sort(all.begin(), all.end());
  if (const OIIO::ParamValue* order = spec.find_attribute(kChannelOrderAttribute);
      order && order->type().basetype == OIIO::TypeDesc::STRING) {
    std::vector<std::string> recorded;
    for (int i = 0; i < static_cast<int>(order->type().basevalues()); ++i)
      recorded.emplace_back(order->get_ustring_indexed(i).string());
    std::vector<std::string> sorted = recorded;
    std::sort(sorted.begin(), sorted.end());
    if (sorted == all) {  // else the file was edited since: fall through
      for (const std::string& name : recorded) add(name, name);
      return choice;
    }
  }
  auto has = [&](const char* name) { return spec.channelindex(name) >= 0; };
  if (has("R") && has("G") && has("B")) {
    for (const char* name : {"R", "G", "B"}) add(name, name);
  } else if (has("Y")) {
    add("Y", "Y");
  } else {
    for (const std::string& name : all) add(name, name);
  }
  return choice;
}

// Reads channels [first, end) of level 0 as T, in one call, and copies the chosen ones into
// planes. Integer samples are divided (not multiplied by 1/255) so that k/255 is the float nearest to it.
template <typename T>
bool read_planes(OIIO::ImageInput& input, OIIO::TypeDesc type, int first, int end, const ChannelChoice& choice,
                 float divisor, Image& image) {
  const std::size_t n = image.pixel_count(), stride = static_cast<std::size_t>(end - first);
  const std::unique_ptr<T[]> samples(new T[n * stride]);  // not zeroed: the read fills it all
  if (!input.read_image(0, 0, first, end, type, samples.get())) return false;
  for (std::size_t c = 0; c < choice.index.size(); ++c) {
    float* plane = image.plane(static_cast<int>(c));
    const T* s = samples.get() + (choice.index[c] - first);
    for (std::size_t i = 0; i < n; ++i) plane[i] = static_cast<float>(s[i * stride]) / divisor;
  }
  return true;
}

// Radiance files may store rows bottom-up or pixels right-to-left; OpenImageIO reports that as
// the TIFF/Exif "Orientation" instead of turning the pixels round.
void apply_hdr_orientation(const std::string& path, int orientation, Image& image) {
  if (orientation == 1) return;
  if (orientation < 1 || orientation > 4)
    fail(path, "unsupported Radiance .hdr orientation (rows stored as columns); expected -Y/+Y then +X/-X");
  const bool flip_x = orientation == 2 || orientation == 3, flip_y = orientation == 3 || orientation == 4;
  const int w = image.width(), h = image.height();
  for (int c = 0; c < image.channels(); ++c) {
    float* p = image.plane(c);
    for (int y = 0; y < h; ++y) {
      float* row = p + static_cast<std::ptrdiff_t>(y) * w;
      if (flip_x) std::reverse(row, row + w);
      if (flip_y && y < h / 2) std::swap_ranges(row, row + w, p + static_cast<std::ptrdiff_t>(h - 1 - y) * w);
    }
  }
}

Image read_with_oiio(const std::string& path, Format format, const ImageSizeLimit& limit) {
  std::unique_ptr<OIIO::ImageInput> input = OIIO::ImageInput::create(oiio_format(format));
  if (!input) fail(path, std::string("cannot read ") + format_name(format) + " files: " + one_line(OIIO::geterror()));
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // PNG: keep colour as stored, not multiplied by alpha
  OIIO::ImageSpec spec;
  if (!input->open(path, spec, config)) fail_decoding(path, format, input->geterror());

  if (spec.deep) fail(path, "unsupported OpenEXR file: deep data");
  if (spec.depth > 1) fail(path, std::string("unsupported ") + format_name(format) + " file: a volume (depth > 1)");
  const ChannelChoice choice = choose_channels(spec, format);
  if (choice.index.empty()) fail(path, "the OpenEXR file has no channels");
  check_size(path, format_name(format), spec.width, spec.height, static_cast<std::int64_t>(choice.index.size()), limit);

  // One read of the channel range that holds the chosen ones; 8/16-bit data as stored.
  const int first = *std::min_element(choice.index.begin(), choice.index.end());
  const int end = *std::max_element(choice.index.begin(), choice.index.end()) + 1;
  Image image(spec.width, spec.height, choice.names);
  const bool integer = format == Format::png || format == Format::jpeg;
  bool ok;
  if (integer && spec.format.size() == 2) ok = read_planes<std::uint16_t>(*input, OIIO::TypeDesc::UINT16, first, end, choice, 65535.0f, image);
  else if (integer) ok = read_planes<unsigned char>(*input, OIIO::TypeDesc::UINT8, first, end, choice, 255.0f, image);
  else ok = read_planes<float>(*input, OIIO::TypeDesc::FLOAT, first, end, choice, 1.0f, image);
  // A JPEG cut short decodes "successfully" (the rest grey) with only a warning; other warnings
  // (stray bytes between markers, say) leave the image whole, as libjpeg's callers usually allow.
  if (const std::string message = input->geterror(); !ok || says_truncated(message)) fail_decoding(path, format, message);

  if (format == Format::exr) {
    // OpenEXR reads level 0 without looking at the smaller mip-map levels, so a file cut inside
    // them would pass: reading them all (a third of level 0's pixels) notices.
    std::vector<unsigned char> level_buffer;
    for (int level = 1;; ++level) {
      const OIIO::ImageSpec dims = input->spec_dimensions(0, level);
      if (dims.format == OIIO::TypeDesc::UNKNOWN) break;
      level_buffer.resize(dims.image_bytes());
      if (!input->read_image(0, level, 0, dims.nchannels, OIIO::TypeDesc::UNKNOWN, level_buffer.data()))
        fail_decoding(path, format, "mip-map level " + std::to_string(level) + ": " + input->geterror());
    }
  }

  if (format == Format::hdr) apply_hdr_orientation(path, spec.get_int_attribute("Orientation", 1), image);
  return image;
}

// Encodes the rows that strip(y0, y1) interleaves (in spec.format) and returns, with `plugin`
// whatever the file name. Errors name `path` (the target, not the temporary).
void write_with_oiio(const char* plugin, const char* format, const std::string& temp, const std::string& path,
                     const OIIO::ImageSpec& spec, const std::function<const void*(int y0, int y1)>& strip) {
  std::unique_ptr<OIIO::ImageOutput> output = OIIO::ImageOutput::create(plugin);
  if (!output) fail(path, std::string("cannot write the ") + format + " file: " + one_line(OIIO::geterror()));
  auto failed = [&] { fail(path, std::string("cannot write the ") + format + " file: " + one_line(output->geterror())); };
  if (!output->open(temp, spec)) failed();
  constexpr int kStrip = 64;  // rows per call: a multiple of every OpenEXR chunk height
  for (int y0 = 0; y0 < spec.height; y0 += kStrip) {
    const int y1 = std::min(spec.height, y0 + kStrip);
    if (!output->write_scanlines(y0, y1, 0, spec.format, strip(y0, y1))) failed();
  }
  if (!output->close()) failed();
}

std::uint16_t quantise(float v, bool encode, double max) {
  double d = std::isnan(v) ? 0.0 : std::clamp(static_cast<double>(v), 0.0, 1.0);
  if (encode) d = linear_to_srgb(d);
  return static_cast<std::uint16_t>(std::lround(d * max));
}

}  // namespace

Image read_image(const std::string& path, const ImageSizeLimit& limit) {
  const std::string head = read_head(path);
  const Format format = detect_format(head);
  if (format == Format::unknown) fail(path, describe_unknown(head, path));
  if (format == Format::hdr && head.find("FORMAT=32-bit_rle_xyze") != std::string::npos)
    fail(path, "unsupported Radiance .hdr file: XYZE data (only RGBE is read)");
  try {
    return read_with_oiio(path, format, limit);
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
  OIIO::ImageSpec spec(image.width(), image.height(), out, deep ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
  // zlib level 1 and the "sub" filter, as the OpenCV encoder used before: 4x faster than
  // OpenImageIO's default (level 6) at 1024², for files about as large.
  spec.attribute("png:compressionLevel", 1);
  spec.attribute("png:filter", 0x10);  // PNG_FILTER_SUB
  std::vector<std::uint16_t> deep_strip;
  std::vector<unsigned char> strip;
  auto fill = [&](int y0, int y1) -> const void* {
    const std::size_t samples = static_cast<std::size_t>(y1 - y0) * static_cast<std::size_t>(image.width()) * out;
    if (deep) deep_strip.resize(samples);
    else strip.resize(samples);
    std::size_t i = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < image.width(); ++x)
        for (int k = 0; k < out; ++k, ++i) {
          const std::uint16_t q = quantise(image.at(x, y, k), options.encode_srgb, max);
          if (deep) deep_strip[i] = q;
          else strip[i] = static_cast<unsigned char>(q);
        }
    return deep ? static_cast<const void*>(deep_strip.data()) : strip.data();
  };
  write_atomically(path, [&](const std::string& temp) { write_with_oiio("png", "PNG", temp, path, spec, fill); });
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
  OIIO::ImageSpec spec(image.width(), image.height(), channels, OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.attribute("compression", "zip");
  std::vector<OIIO::ustring> order(names.begin(), names.end());
  spec.attribute(kChannelOrderAttribute, OIIO::TypeDesc(OIIO::TypeDesc::STRING, channels), order.data());
  spec.attribute("DateTime", "");  // else OpenImageIO stamps the time of writing: same image, same bytes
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
  write_atomically(path, [&](const std::string& temp) { write_with_oiio("openexr", "OpenEXR", temp, path, spec, fill); });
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
  PendingOutputs& p = pending_outputs();
  std::lock_guard<std::mutex> lock(p.mutex);
  std::error_code ec;
  for (const PendingOutputs::Pending& f : p.files) fs::remove(f.temp, ec);
  for (auto it = p.created_folders.rbegin(); it != p.created_folders.rend(); ++it) fs::remove_all(*it, ec);
  p.files.clear();
  p.created_folders.clear();
  p.active = false;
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
  if (!missing.empty() && p.active) p.created_folders.push_back(missing.string());
}

void OutputTransaction::commit() {
  PendingOutputs& p = pending_outputs();
  std::lock_guard<std::mutex> lock(p.mutex);
  for (PendingOutputs::Pending& f : p.files) {
    std::error_code ec;
    fs::rename(f.temp, f.target, ec);
    if (ec) fail(f.target, "cannot write: renaming the temporary " + fs::path(f.temp).filename().string() + " failed: " + ec.message());
    f.temp.clear();
  }
  p.files.clear();
  p.created_folders.clear();  // kept: they hold the outputs now
}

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
      if (pending.active) {
        const std::string absolute_target = fs::absolute(target).lexically_normal().string();
        for (const PendingOutputs::Pending& f : pending.files)
          if (f.target == absolute_target) fail(path, "this command writes the file twice (two outputs name the same path)");
        pending.files.push_back({temp.string(), absolute_target, std::move(guard)});
        return;
      }
    }
    fs::rename(temp, target, ec);
    if (ec) fail(path, "cannot write: renaming the temporary " + temp.filename().string() + " failed: " + ec.message());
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

// The OpenImageIO codec module (core/image_codec.h): decoding and encoding of PNG, JPEG,
// OpenEXR and Radiance files, and the wording of what goes wrong with a file. Built as
// libinkmat_image_codec.so and loaded by core/image_io.cpp on first use.
#include <inkmat/core/image_codec.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include <inkmat/core/error.h>

namespace inkmat {
namespace {

using Format = ImageFormat;

constexpr std::int64_t kMaxChannels = 64;
// write_exr records the channel order here: OpenEXR itself stores channels sorted by name.
constexpr const char* kChannelOrderAttribute = "inkmatChannelOrder";

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path, "", what); }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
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

struct ImageSizeLimit {
  int max_side_px;
  std::int64_t max_pixels;
  std::int64_t max_bytes;  // the memory budget (core/budget.h)
};

// Planar floats under construction (DecodedImage with the accessors the readers use).
struct Planes {
  DecodedImage& image;
  std::size_t pixel_count() const { return static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height); }
  float* plane(int c) { return image.data.data() + static_cast<std::size_t>(c) * pixel_count(); }
  int width() const { return image.width; }
  int height() const { return image.height; }
  int channels() const { return static_cast<int>(image.channel_names.size()); }
};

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
  // The decoded planes and the decoder's own float buffer: 8 bytes a sample.
  const double bytes = 8.0 * static_cast<double>(w) * static_cast<double>(h) * static_cast<double>(channels);
  if (bytes > static_cast<double>(limit.max_bytes))
    fail(path, std::string("the ") + format + " image is " + size + " with " + std::to_string(channels) +
                   " channel(s): decoding it takes about " + std::to_string(static_cast<long long>(bytes / (1 << 20))) +
                   " MiB, more than the memory budget of " + std::to_string(limit.max_bytes >> 20) +
                   " MiB (--max-memory)");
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
                 float divisor, Planes image) {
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
void apply_hdr_orientation(const std::string& path, int orientation, Planes image) {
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

DecodedImage read_with_oiio(const std::string& path, Format format, const ImageSizeLimit& limit) {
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
  DecodedImage decoded;
  decoded.width = spec.width;
  decoded.height = spec.height;
  decoded.channel_names = choice.names;
  decoded.data.resize(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height) * choice.names.size());
  const Planes image{decoded};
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
  return decoded;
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

// libpng and libjpeg print their own complaints on stderr as well as handing them to
// OpenImageIO, whose error text our message already carries: while a file is decoded, fd 2
// goes to a scratch file that is then dropped. One decode at a time holds it (others wait).
// Not in sanitizer builds: a sanitizer's or libFuzzer's report from inside a decode would be lost.
class QuietStderr {
 public:
#ifdef INKMAT_KEEP_STDERR
  QuietStderr() = default;
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;
};
#else
  QuietStderr() : lock_(mutex()) {
    std::fflush(stderr);
    scratch_ = std::tmpfile();
    saved_ = scratch_ ? ::dup(2) : -1;
    if (saved_ >= 0) ::dup2(::fileno(scratch_), 2);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
    if (scratch_) std::fclose(scratch_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::FILE* scratch_ = nullptr;
  int saved_ = -1;
};
#endif

DecodedImage read_file(const std::string& path, Format format, int max_side_px, std::int64_t max_pixels,
                       std::int64_t max_bytes) {
  const QuietStderr quiet;
  return read_with_oiio(path, format, ImageSizeLimit{max_side_px, max_pixels, max_bytes});
}

void write_file(Format format, const std::string& temp, const std::string& path, const EncodeSpec& e,
                const std::function<const void*(int y0, int y1)>& strip) {
  const OIIO::TypeDesc type = e.sample == EncodeSpec::Sample::u8    ? OIIO::TypeDesc::UINT8
                              : e.sample == EncodeSpec::Sample::u16 ? OIIO::TypeDesc::UINT16
                                                                    : OIIO::TypeDesc::FLOAT;
  OIIO::ImageSpec spec(e.width, e.height, e.channels, type);
  if (format == Format::png) {
    // zlib level 1 and the "sub" filter, as the OpenCV encoder used before: 4x faster than
    // OpenImageIO's default (level 6) at 1024², for files about as large.
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 0x10);  // PNG_FILTER_SUB
    write_with_oiio("png", "PNG", temp, path, spec, strip);
    return;
  }
  spec.channelnames = e.channel_names;
  spec.attribute("compression", "zip");
  std::vector<OIIO::ustring> order(e.channel_names.begin(), e.channel_names.end());
  spec.attribute(kChannelOrderAttribute, OIIO::TypeDesc(OIIO::TypeDesc::STRING, e.channels), order.data());
  spec.attribute("DateTime", "");  // else OpenImageIO stamps the time of writing: same image, same bytes
  write_with_oiio("openexr", "OpenEXR", temp, path, spec, strip);
}

constexpr ImageCodec kCodec{read_file, write_file};

}  // namespace
}  // namespace inkmat

extern "C" __attribute__((visibility("default"))) const inkmat::ImageCodec* inkmat_image_codec() {
  return &inkmat::kCodec;
}

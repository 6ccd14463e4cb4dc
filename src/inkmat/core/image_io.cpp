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
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include <inkmat/core/error.h>

// Third-party headers, with the two warnings their own code triggers under our flags silenced
// (OpenCV 4.6 adds values of different enum types, deprecated in C++20; OpenEXR's Rgba
// constructor shadows its members). CMake's imported targets make them system headers anyway;
// this keeps a plain -I build warning-free as well.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-enum-enum-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfPartType.h>
#include <ImfRgbaFile.h>
#include <ImfStringVectorAttribute.h>
#include <ImfTiledInputFile.h>
#include <ImfVersion.h>
#pragma GCC diagnostic pop

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

// Every decoder below validates the container structure itself before handing data to OpenCV:
// OpenCV decodes a truncated JPEG "successfully" (grey bottom, libjpeg warning on stderr) and
// reports truncated PNG/.hdr data only as an empty Mat plus noise on stderr, without a reason.

constexpr const char* kAccepted = "accepted formats: PNG, JPEG, OpenEXR (.exr) and Radiance (.hdr)";
// Limits against absurd headers (OpenCV's own limits are the same order): 2^20 per side, 2^30 pixels.
constexpr std::int64_t kMaxSide = std::int64_t{1} << 20;
constexpr std::int64_t kMaxPixels = std::int64_t{1} << 30;
// write_exr records the channel order here: OpenEXR itself stores channels sorted by name.
constexpr const char* kChannelOrderAttribute = "inkmatChannelOrder";

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw InputError(path, "", what); }

Bytes read_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) fail(path, "the file does not exist");
  if (st.type() == fs::file_type::directory) fail(path, "is a folder, not an image file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path, "cannot open the file: " + errno_text(errno));
  Bytes bytes;
  if (const auto size = fs::file_size(path, ec); !ec) bytes.reserve(static_cast<std::size_t>(size));
  unsigned char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) bytes.insert(bytes.end(), buffer, buffer + n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) fail(path, "cannot read the file: " + errno_text(err));
  return bytes;
}

bool starts_with(const Bytes& b, const char* magic, std::size_t n) {
  return b.size() >= n && std::memcmp(b.data(), magic, n) == 0;
}

enum class Format { png, jpeg, exr, hdr, unknown };

Format detect_format(const Bytes& b) {
  if (starts_with(b, "\x89PNG\r\n\x1a\n", 8)) return Format::png;
  if (starts_with(b, "\xff\xd8\xff", 3)) return Format::jpeg;
  if (starts_with(b, "\x76\x2f\x31\x01", 4)) return Format::exr;
  if (starts_with(b, "#?RADIANCE", 10) || starts_with(b, "#?RGBE", 6)) return Format::hdr;
  return Format::unknown;
}

// Names what an unaccepted file looks like, so the message says more than "unknown".
std::string describe_unknown(const Bytes& b, const std::string& path) {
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
    const bool text = std::all_of(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n), [](unsigned char c) {
      return c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7f) || c >= 0x80;
    });
    kind = text ? "text" : "unrecognised binary data";
  }
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::string claimed;
  if (ext == ".png") claimed = " although the name ends in .png (no PNG signature)";
  else if (ext == ".jpg" || ext == ".jpeg") claimed = " although the name ends in " + ext + " (no JPEG start marker)";
  else if (ext == ".exr") claimed = " although the name ends in .exr (no OpenEXR magic number)";
  else if (ext == ".hdr" || ext == ".pic") claimed = " although the name ends in " + ext + " (no #?RADIANCE header)";
  return "unknown image format: the content is " + kind + claimed + "; " + kAccepted;
}

void check_size(const std::string& path, const char* format, std::int64_t w, std::int64_t h) {
  if (w <= 0 || h <= 0)
    fail(path, std::string("the ") + format + " image has zero size (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  if (w > kMaxSide || h > kMaxSide || w * h > kMaxPixels)
    fail(path, std::string("the ") + format + " image is too large (" + std::to_string(w) + "x" + std::to_string(h) + ")");
}

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}
unsigned be16(const unsigned char* p) { return (unsigned{p[0]} << 8) | unsigned{p[1]}; }

std::uint32_t crc32(const unsigned char* p, std::size_t n) {
  static const auto table = [] {
    std::vector<std::uint32_t> t(256);
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xffffffffu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

// Walks the PNG chunks (lengths and CRCs) up to IEND, so that truncation and damage are reported
// here instead of by libpng on stderr. Returns whether the colour type is gray (with or without
// alpha): OpenCV expands gray+alpha to BGRA, and we want one "Y" channel for it.
bool validate_png(const Bytes& b, const std::string& path) {
  std::size_t pos = 8;
  bool seen_ihdr = false, seen_idat = false, gray = false;
  for (int index = 0;; ++index) {
    if (b.size() - pos < 12) fail(path, "truncated PNG file: it ends before the IEND chunk");
    const std::uint32_t length = be32(&b[pos]);
    const std::string type(reinterpret_cast<const char*>(&b[pos + 4]), 4);
    if (length > 0x7fffffffu) fail(path, "corrupt PNG file: chunk " + std::to_string(index) + " has an invalid length");
    if (b.size() - pos - 12 < length) fail(path, "truncated PNG file: the " + type + " chunk is cut off");
    if (crc32(&b[pos + 4], length + 4) != be32(&b[pos + 8 + length]))
      fail(path, "corrupt PNG file: CRC mismatch in the " + type + " chunk");
    const unsigned char* data = &b[pos + 8];
    if (index == 0) {
      if (type != "IHDR" || length != 13) fail(path, "corrupt PNG file: it does not start with an IHDR chunk");
      check_size(path, "PNG", be32(data), be32(data + 4));
      const unsigned color_type = data[9];
      gray = color_type == 0 || color_type == 4;
      seen_ihdr = true;
    }
    if (type == "IDAT") seen_idat = true;
    pos += 12 + length;
    if (type == "IEND") break;
  }
  if (!seen_ihdr || !seen_idat) fail(path, "corrupt PNG file: it has no image data (IDAT chunk)");
  return gray;
}

// Walks the JPEG markers: segments by their lengths, entropy-coded data by its byte stuffing,
// until the EOI marker. A file that ends first is truncated (libjpeg would only warn and fill
// the rest grey). Data after EOI (camera trailers, padding) is ignored.
void validate_jpeg(const Bytes& b, const std::string& path) {
  const std::size_t n = b.size();
  std::size_t pos = 2;
  bool seen_sof = false, seen_sos = false;
  for (;;) {
    const void* ff = pos < n ? std::memchr(&b[pos], 0xff, n - pos) : nullptr;
    if (!ff) break;
    pos = static_cast<std::size_t>(static_cast<const unsigned char*>(ff) - b.data());
    while (pos < n && b[pos] == 0xff) ++pos;  // fill bytes
    if (pos >= n) break;
    const unsigned marker = b[pos++];
    if (marker == 0xd9) {
      if (!seen_sof || !seen_sos) fail(path, "corrupt JPEG file: it ends before any image data");
      return;
    }
    if (marker == 0x00 || marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) continue;  // stuffing, TEM, RSTn
    if (n - pos < 2) break;
    const std::size_t length = be16(&b[pos]);
    if (length < 2) fail(path, "corrupt JPEG file: a marker segment has an invalid length");
    if (n - pos < length) break;
    const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (sof) {
      if (length < 8) fail(path, "corrupt JPEG file: the frame header is too short");
      check_size(path, "JPEG", be16(&b[pos + 5]), be16(&b[pos + 3]));
      seen_sof = true;
    }
    if (marker == 0xda) seen_sos = true;
    pos += length;
  }
  fail(path, "truncated JPEG file: it ends before the end-of-image marker (FF D9)");
}

// Converts an 8/16-bit or float Mat (BGR or BGRA order) into planar R,G,B or one Y channel.
template <typename T>
Image mat_to_image(const cv::Mat& m, bool gray, float divisor) {
  const bool one = gray || m.channels() < 3;
  Image image = one ? Image::gray(m.cols, m.rows) : Image::rgb(m.cols, m.rows);
  const int stride = m.channels();
  for (int y = 0; y < m.rows; ++y) {
    const T* row = m.ptr<T>(y);
    for (int x = 0; x < m.cols; ++x) {
      const T* px = row + static_cast<std::ptrdiff_t>(x) * stride;
      if (one) {
        image.at(x, y, 0) = static_cast<float>(px[0]) / divisor;
      } else {
        image.at(x, y, 0) = static_cast<float>(px[2]) / divisor;
        image.at(x, y, 1) = static_cast<float>(px[1]) / divisor;
        image.at(x, y, 2) = static_cast<float>(px[0]) / divisor;
      }
    }
  }
  return image;
}

Image decode_with_opencv(Bytes& bytes, const std::string& path, const char* format, bool gray) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    fail(path, std::string("the ") + format + " file is too large (over 2 GiB)");
  const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, bytes.data());
  const cv::Mat m = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (m.empty() || m.cols <= 0 || m.rows <= 0)
    fail(path, std::string("corrupt ") + format + " file: the decoder could not read its image data");
  switch (m.depth()) {
    // Division (not multiplication by 1/255) so that k/255 is the float nearest to it.
    case CV_8U: return mat_to_image<unsigned char>(m, gray, 255.0f);
    case CV_16U: return mat_to_image<std::uint16_t>(m, gray, 65535.0f);
    case CV_32F: return mat_to_image<float>(m, gray, 1.0f);
    default: fail(path, std::string("unsupported ") + format + " sample type");
  }
}

// ---- Radiance .hdr -----------------------------------------------------------------------------
// An own RGBE reader: OpenCV's fails on truncated data only with an empty Mat and a message on
// stderr. Values match OpenCV's rgbe2float bit for bit: mantissa * 2^(exponent - 136).

struct HdrReader {
  const Bytes& b;
  const std::string& path;
  std::size_t pos = 0;

  [[noreturn]] void truncated(const std::string& where) const {
    fail(path, "truncated Radiance .hdr file: it ends in " + where);
  }
  [[noreturn]] void corrupt(const std::string& what) const { fail(path, "corrupt Radiance .hdr file: " + what); }

  // One header line without its '\n'; the file must not end inside the header.
  std::string line() {
    const void* nl = pos < b.size() ? std::memchr(&b[pos], '\n', b.size() - pos) : nullptr;
    if (!nl) truncated("the header");
    const auto end = static_cast<std::size_t>(static_cast<const unsigned char*>(nl) - b.data());
    std::string s(reinterpret_cast<const char*>(&b[pos]), end - pos);
    pos = end + 1;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return s;
  }

  // Decodes one scanline of `width` RGBE pixels into rgbe[4*width].
  void scanline(int width, unsigned char* rgbe, int row, int rows) {
    const std::size_t n = b.size();
    const std::string where = "scanline " + std::to_string(row + 1) + " of " + std::to_string(rows);
    if (n - pos < 4) truncated(where);
    const unsigned char* h = &b[pos];
    if (width >= 8 && width <= 0x7fff && h[0] == 2 && h[1] == 2 && (h[2] & 0x80) == 0) {
      // New run-length encoding: each of the four components separately.
      if (static_cast<int>(be16(h + 2)) != width) corrupt("the width stored in " + where + " is wrong");
      pos += 4;
      for (int c = 0; c < 4; ++c) {
        for (int x = 0; x < width;) {
          if (pos >= n) truncated(where);
          const int count = b[pos++];
          if (count > 128) {
            const int run = count - 128;
            if (run > width - x) corrupt("a run overflows " + where);
            if (pos >= n) truncated(where);
            const unsigned char v = b[pos++];
            for (int k = 0; k < run; ++k) rgbe[4 * (x++) + c] = v;
          } else {
            if (count == 0 || count > width - x) corrupt("a bad literal count in " + where);
            if (n - pos < static_cast<std::size_t>(count)) truncated(where);
            for (int k = 0; k < count; ++k) rgbe[4 * (x++) + c] = b[pos++];
          }
        }
      }
      return;
    }
    // Flat pixels, with the old run-length form (1,1,1,n): repeat the previous pixel.
    int shift = 0;
    for (int x = 0; x < width;) {
      if (n - pos < 4) truncated(where);
      const unsigned char* p = &b[pos];
      pos += 4;
      if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
        if (x == 0 || shift > 16) corrupt("a bad old-style run in " + where);
        const long run = static_cast<long>(p[3]) << shift;
        if (run > width - x) corrupt("a run overflows " + where);
        for (long k = 0; k < run; ++k, ++x) std::memcpy(rgbe + 4 * x, rgbe + 4 * (x - 1), 4);
        shift += 8;
      } else {
        std::memcpy(rgbe + 4 * (x++), p, 4);
        shift = 0;
      }
    }
  }

  Image read() {
    line();  // "#?RADIANCE" or "#?RGBE", checked by detect_format
    for (;;) {
      const std::string s = line();
      if (s.empty()) break;
      if (s.rfind("FORMAT=", 0) == 0) {
        const std::string format = s.substr(7);
        if (format == "32-bit_rle_xyze") fail(path, "unsupported Radiance .hdr file: XYZE data (only RGBE is read)");
        if (format != "32-bit_rle_rgbe") corrupt("unknown FORMAT=" + format + " (expected 32-bit_rle_rgbe)");
      }
    }
    // Resolution line, e.g. "-Y 128 +X 256": rows from the top, pixels from the left.
    std::istringstream res(line());
    std::string first, second;
    long long rows = -1, cols = -1;
    if (!(res >> first >> rows >> second >> cols)) corrupt("missing or unreadable resolution line (expected \"-Y H +X W\")");
    if ((first != "-Y" && first != "+Y") || (second != "+X" && second != "-X"))
      fail(path, "unsupported Radiance .hdr orientation \"" + first + " " + second + "\" (expected -Y/+Y then +X/-X)");
    check_size(path, "Radiance .hdr", cols, rows);
    const int width = static_cast<int>(cols), height = static_cast<int>(rows);
    if (b.size() - pos < static_cast<std::size_t>(height) * 4) truncated("the pixel data");

    Image image = Image::rgb(width, height);
    std::vector<unsigned char> rgbe(static_cast<std::size_t>(width) * 4);
    for (int row = 0; row < height; ++row) {
      scanline(width, rgbe.data(), row, height);
      const int y = first == "-Y" ? row : height - 1 - row;
      for (int i = 0; i < width; ++i) {
        const int x = second == "+X" ? i : width - 1 - i;
        const unsigned char* p = &rgbe[4 * static_cast<std::size_t>(i)];
        const float f = p[3] ? std::ldexp(1.0f, int{p[3]} - 136) : 0.0f;
        for (int c = 0; c < 3; ++c) image.at(x, y, c) = static_cast<float>(p[c]) * f;
      }
    }
    return image;
  }
};

// ---- OpenEXR -----------------------------------------------------------------------------------

// Lets OpenEXR read the bytes read_file already holds (one read, one set of error messages).
class MemoryIStream final : public Imf::IStream {
 public:
  MemoryIStream(const std::string& name, const Bytes& bytes) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || pos_ > bytes_.size() || bytes_.size() - pos_ < static_cast<std::size_t>(n))
      throw Iex::InputExc("Unexpected end of file.");
    std::memcpy(c, bytes_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return pos_ < bytes_.size();
  }
  std::uint64_t tellg() override { return pos_; }
  void seekg(std::uint64_t pos) override { pos_ = static_cast<std::size_t>(pos); }

 private:
  const Bytes& bytes_;
  std::size_t pos_ = 0;
};

// OpenEXR stores integers little-endian.
std::uint64_t le(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Scan lines per chunk of each compression (the OpenEXR file format specification).
int lines_per_chunk(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION: case Imf::RLE_COMPRESSION: case Imf::ZIPS_COMPRESSION: return 1;
    case Imf::ZIP_COMPRESSION: case Imf::PXR24_COMPRESSION: return 16;
    case Imf::PIZ_COMPRESSION: case Imf::B44_COMPRESSION: case Imf::B44A_COMPRESSION: case Imf::DWAA_COMPRESSION: return 32;
    case Imf::DWAB_COMPRESSION: return 256;
    default: return 0;
  }
}

// OpenEXR notices a cut-off file only when it reads a missing chunk: a mip-mapped file whose
// smaller levels are gone still yields level 0 without complaint, and isComplete() looks only at
// the offset table (which sits before the pixels). So: every offset in the table must point past
// the table, and the chunk furthest into the file must end inside it. Single-part flat files
// only; the rest is left to OpenEXR's own reading errors.
void check_exr_length(const Bytes& bytes, const std::string& path) {
  if (bytes.size() < 8) fail(path, "truncated OpenEXR file: it ends inside the header");
  const int version = static_cast<int>(le(&bytes[4], 4));
  if (Imf::isMultiPart(version) || Imf::isNonImage(version)) return;
  MemoryIStream stream(path, bytes);
  stream.seekg(8);
  Imf::Header header;
  int header_version = version;
  header.readFrom(stream, header_version);
  const std::uint64_t table = stream.tellg();

  std::uint64_t chunks = 0;
  if (Imf::isTiled(version)) {
    MemoryIStream tiled_stream(path, bytes);
    Imf::TiledInputFile tiled(tiled_stream);
    if (tiled.levelMode() == Imf::RIPMAP_LEVELS) {
      for (int ly = 0; ly < tiled.numYLevels(); ++ly)
        for (int lx = 0; lx < tiled.numXLevels(); ++lx)
          chunks += static_cast<std::uint64_t>(tiled.numXTiles(lx)) * static_cast<std::uint64_t>(tiled.numYTiles(ly));
    } else {
      for (int l = 0; l < tiled.numLevels(); ++l)
        chunks += static_cast<std::uint64_t>(tiled.numXTiles(l)) * static_cast<std::uint64_t>(tiled.numYTiles(l));
    }
  } else {
    const int lines = lines_per_chunk(header.compression());
    if (lines == 0) return;
    const Imath::Box2i dw = header.dataWindow();
    const std::uint64_t h = static_cast<std::uint64_t>(std::int64_t{dw.max.y} - dw.min.y + 1);
    chunks = (h + static_cast<std::uint64_t>(lines) - 1) / static_cast<std::uint64_t>(lines);
  }
  const std::uint64_t size = bytes.size();
  if (table > size || (size - table) / 8 < chunks) fail(path, "truncated OpenEXR file: it ends inside the chunk offset table");
  const std::uint64_t first = table + 8 * chunks;
  std::uint64_t last = 0;
  for (std::uint64_t i = 0; i < chunks; ++i) {
    const std::uint64_t offset = le(&bytes[table + 8 * i], 8);
    const std::string chunk = "chunk " + std::to_string(i + 1) + " of " + std::to_string(chunks);
    if (offset >= size) fail(path, "truncated OpenEXR file: " + chunk + " lies beyond its end");
    if (offset < first) fail(path, "incomplete OpenEXR file: " + chunk + " was never written");
    last = std::max(last, offset);
  }
  // Chunk header: tile x, y, level x, level y (tiled) or the first line (scan lines), then the size.
  const std::uint64_t head = Imf::isTiled(version) ? 20 : 8;
  if (size - last < head || size - last - head < le(&bytes[last + head - 4], 4))
    fail(path, "truncated OpenEXR file: its last chunk of pixel data is cut off");
}

// Which channels to read, in which order: the order write_exr recorded; else R,G,B; else Y;
// else every channel under its own name (OpenEXR's alphabetical order).
std::vector<std::string> choose_exr_channels(const Imf::Header& header) {
  const Imf::ChannelList& list = header.channels();
  std::vector<std::string> all;
  for (auto it = list.begin(); it != list.end(); ++it) all.emplace_back(it.name());
  if (const auto* order = header.findTypedAttribute<Imf::StringVectorAttribute>(kChannelOrderAttribute)) {
    std::vector<std::string> recorded = order->value(), sorted = recorded;
    std::sort(sorted.begin(), sorted.end());
    if (sorted == all) return recorded;  // else the file was edited: fall through
  }
  auto has = [&](const char* name) { return list.findChannel(name) != nullptr; };
  if (has("R") && has("G") && has("B")) return {"R", "G", "B"};
  if (has("Y")) return {"Y"};
  return all;
}

Image read_exr(const Bytes& bytes, const std::string& path) {
  MemoryIStream stream(path, bytes);
  Imf::InputFile file(stream);
  const Imf::Header& header = file.header();
  if (header.hasType() && Imf::isDeepData(header.type())) fail(path, "unsupported OpenEXR file: deep data");
  const Imath::Box2i dw = header.dataWindow();
  const std::int64_t w = std::int64_t{dw.max.x} - dw.min.x + 1, h = std::int64_t{dw.max.y} - dw.min.y + 1;
  check_size(path, "OpenEXR", w, h);
  check_exr_length(bytes, path);

  const Imf::ChannelList& list = header.channels();
  if (list.findChannel("RY") && list.findChannel("BY") && list.findChannel("Y") && !list.findChannel("R")) {
    // Luminance/chroma file: the RGBA interface converts it to RGB (half precision is all it holds).
    MemoryIStream rgba_stream(path, bytes);
    Imf::RgbaInputFile rgba(rgba_stream);
    std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(w * h));
    rgba.setFrameBuffer(pixels.data() - dw.min.x - static_cast<std::ptrdiff_t>(dw.min.y) * w, 1, static_cast<std::size_t>(w));
    rgba.readPixels(dw.min.y, dw.max.y);
    Image image = Image::rgb(static_cast<int>(w), static_cast<int>(h));
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      image.plane(0)[i] = pixels[i].r;
      image.plane(1)[i] = pixels[i].g;
      image.plane(2)[i] = pixels[i].b;
    }
    return image;
  }

  const std::vector<std::string> names = choose_exr_channels(header);
  if (names.empty()) fail(path, "the OpenEXR file has no channels");
  for (const std::string& name : names) {
    const Imf::Channel& ch = list[name.c_str()];
    if (ch.xSampling != 1 || ch.ySampling != 1)
      fail(path, "unsupported OpenEXR file: channel \"" + name + "\" is subsampled");
  }
  Image image(static_cast<int>(w), static_cast<int>(h), names);
  Imf::FrameBuffer frame;
  for (int c = 0; c < image.channels(); ++c)
    frame.insert(names[static_cast<std::size_t>(c)],
                 Imf::Slice::Make(Imf::FLOAT, image.plane(c), dw, sizeof(float), static_cast<std::size_t>(w) * sizeof(float)));
  file.setFrameBuffer(frame);
  file.readPixels(dw.min.y, dw.max.y);  // level 0 of a tiled or mip-mapped file
  return image;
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

void write_bytes(const std::string& temp, const std::vector<unsigned char>& bytes, const std::string& path) {
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (!f) fail(path, "cannot write the file: " + errno_text(errno));
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) fail(path, "cannot write the file: " + errno_text(ok ? errno : err));
}

std::uint16_t quantise(float v, bool encode, double max) {
  double d = std::isnan(v) ? 0.0 : std::clamp(static_cast<double>(v), 0.0, 1.0);
  if (encode) d = linear_to_srgb(d);
  return static_cast<std::uint16_t>(std::lround(d * max));
}

}  // namespace

Image read_image(const std::string& path) {
  Bytes bytes = read_file(path);
  if (bytes.empty()) fail(path, "the file is empty (0 bytes); expected an image");
  const Format format = detect_format(bytes);
  if (format == Format::unknown) fail(path, describe_unknown(bytes, path));
  try {
    switch (format) {
      case Format::png: {
        const bool gray = validate_png(bytes, path);
        return decode_with_opencv(bytes, path, "PNG", gray);
      }
      case Format::jpeg:
        validate_jpeg(bytes, path);
        return decode_with_opencv(bytes, path, "JPEG", false);
      case Format::exr: return read_exr(bytes, path);
      case Format::hdr: return HdrReader{bytes, path}.read();
      case Format::unknown: break;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(path, std::string("not enough memory to read the ") + format_name(format) + " image");
  } catch (const std::exception& e) {  // Iex::BaseExc and cv::Exception derive from it
    fail(path, std::string("corrupt or truncated ") + format_name(format) + " file: " + e.what());
  }
  fail(path, describe_unknown(bytes, path));
}

void write_png(const Image& image, const std::string& path, const PngWriteOptions& options) {
  INKMAT_CHECK(options.bit_depth == 8 || options.bit_depth == 16, "bit_depth " << options.bit_depth);
  INKMAT_CHECK(!image.empty(), image.width() << "x" << image.height());
  INKMAT_CHECK(image.channels() == 1 || image.channels() >= 3, image.channels() << " channels");
  const int out = image.channels() == 1 ? 1 : 3;
  const bool deep = options.bit_depth == 16;
  const double max = deep ? 65535.0 : 255.0;
  cv::Mat mat(image.height(), image.width(), CV_MAKETYPE(deep ? CV_16U : CV_8U, out));
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      for (int k = 0; k < out; ++k) {
        const int src = out == 1 ? 0 : 2 - k;  // OpenCV stores B,G,R
        const std::uint16_t q = quantise(image.at(x, y, src), options.encode_srgb, max);
        if (deep) mat.ptr<std::uint16_t>(y)[x * out + k] = q;
        else mat.ptr<unsigned char>(y)[x * out + k] = static_cast<unsigned char>(q);
      }
    }
  }
  // Encoded in memory and written by us: the format does not depend on the file name, and a
  // failed write (disk full) is reported rather than lost inside cv::imwrite.
  std::vector<unsigned char> encoded;
  try {
    if (!cv::imencode(".png", mat, encoded)) fail(path, "cannot write the PNG file: encoding failed");
  } catch (const cv::Exception& e) {
    fail(path, std::string("cannot write the PNG file: ") + e.what());
  }
  write_atomically(path, [&](const std::string& temp) { write_bytes(temp, encoded, path); });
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
  write_atomically(path, [&](const std::string& temp) {
    try {
      Imf::Header header(image.width(), image.height());
      header.compression() = Imf::ZIP_COMPRESSION;
      for (const std::string& name : names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      header.insert(kChannelOrderAttribute, Imf::StringVectorAttribute(names));
      Imf::OutputFile file(temp.c_str(), header);
      Imf::FrameBuffer frame;
      const std::size_t row = static_cast<std::size_t>(image.width()) * sizeof(float);
      for (int c = 0; c < image.channels(); ++c) {
        // Slice wants a char*; OutputFile only reads through it.
        char* base = reinterpret_cast<char*>(const_cast<float*>(image.plane(c)));
        frame.insert(names[static_cast<std::size_t>(c)], Imf::Slice(Imf::FLOAT, base, sizeof(float), row));
      }
      file.setFrameBuffer(frame);
      file.writePixels(image.height());
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      fail(path, std::string("cannot write the OpenEXR file: ") + e.what());
    }
  });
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
  try {
    write(temp.string());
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

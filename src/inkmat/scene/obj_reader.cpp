// read_obj_text: our own OBJ reader (scene/mesh.h says why it is ours).
//
// Assimp's OBJ parser is lenient where we must not be (a coordinate it cannot parse becomes a
// prefix or 0, an index out of range is reported without its line) and slow where it counts:
// it parses every number as text twice and unindexes every face corner, which the mesh build
// must weld back (a 1M-triangle file: 0.4 s check + 0.8-1.4 s Assimp + 0.46 s welding, against
// 0.4 s here). So the strict line check that used to run before Assimp is the reader: every
// number and index is parsed, range-checked and kept, and the errors name the line. Only the
// material library (mtllib), a separate small file, goes to Assimp (mesh_import.cpp).
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <inkmat/core/error.h>
#include <inkmat/scene/mesh.h>

namespace inkmat {

namespace {

std::string line_where(std::size_t line) { return "line " + std::to_string(line); }

bool is_space(char c) { return c == ' ' || c == '\t'; }

/// Splits at spaces and tabs ('\r' is already trimmed). `out` is reused
/// from line to line so that large files do not allocate per line.
void split_fields(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
}

/// Strict decimal syntax: [+-] digits [. digits] [e [+-] digits], at least one mantissa digit.
/// (a lenient parser accepts a prefix such as "1.5abc" and turns "abc" into 0.)
bool is_decimal(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

bool looks_non_finite(std::string_view s) {
  std::string lower;
  for (char c : s) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (!lower.empty() && (lower[0] == '+' || lower[0] == '-')) lower.erase(0, 1);
  return lower.rfind("nan", 0) == 0 || lower.rfind("inf", 0) == 0;
}

/// One coordinate of a v/vn/vt line, strictly parsed. The ray tracer and the maps hold single
/// precision, so larger values would become infinite there. `max_magnitude` is the bound for
/// this kind of number.
double parse_number(const std::string& path, std::size_t line, std::string_view field,
                  double max_magnitude = static_cast<double>(std::numeric_limits<float>::max())) {
  const auto shown = [&] { return "'" + std::string(field) + "'"; };  // built only to throw
  if (!is_decimal(field)) {
    if (looks_non_finite(field)) throw InputError(path, line_where(line), "non-finite coordinate " + shown());
    throw InputError(path, line_where(line), "expected a number, found " + shown());
  }
  std::string_view digits = field;
  if (digits.front() == '+') digits.remove_prefix(1);  // from_chars takes no '+'
  double value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) {
    // Either overflow (non-finite) or an underflow to 0, which is harmless. The decimal
    // magnitude tells which: significant integer digits plus the exponent.
    long long magnitude = 0;
    std::size_t i = digits.front() == '-' ? 1 : 0;
    while (i < digits.size() && digits[i] == '0') ++i;
    while (i < digits.size() && digits[i] >= '0' && digits[i] <= '9') ++i, ++magnitude;
    if (const auto epos = digits.find_first_of("eE"); epos != std::string_view::npos) {
      long long e = 0;
      std::size_t k = epos + 1;
      const bool negative = digits[k] == '-';
      if (digits[k] == '+' || digits[k] == '-') ++k;
      for (; k < digits.size(); ++k) e = std::min<long long>(e * 10 + (digits[k] - '0'), 1000000);
      magnitude += negative ? -e : e;
    }
    if (magnitude > 0) throw InputError(path, line_where(line), "non-finite coordinate " + shown() + " (too large)");
    return 0;
  }
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    throw InputError(path, line_where(line), "expected a number, found " + shown());
  }
  if (!(std::fabs(value) <= static_cast<double>(std::numeric_limits<float>::max()))) {
    throw InputError(path, line_where(line),
                     "non-finite coordinate " + shown() + " (too large for single precision)");
  }
  if (!(std::fabs(value) <= max_magnitude)) {
    throw InputError(path, line_where(line),
                     "vertex coordinate " + shown() + " is too large (at most 1e18 in magnitude, the ray tracer's range)");
  }
  return value;
}

/// Largest positive index seen for one attribute kind, checked once the whole file is read,
/// because positive indices may refer forward (OBJ readers accept that).
struct ForwardRef {
  long long max_index = 0;
  std::size_t line = 0;
};

/// One index of an f-line corner: nonzero integer, negative = relative to the count so far.
/// Returns it zero-based.
std::uint32_t parse_index(const std::string& path, std::size_t line, std::string_view text, const char* kind,
                          std::size_t count_so_far, ForwardRef& forward) {
  const auto shown = [&] { return std::string(text); };  // built only to throw
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || ec == std::errc::invalid_argument || end != digits.data() + digits.size()) {
    throw InputError(path, line_where(line),
                     std::string("expected an integer ") + kind + " index, found '" + shown() + "'");
  }
  // Indices are held in 32 bits (a 1 GiB file cannot define 2^32 of anything).
  constexpr long long kMaxIndex = std::numeric_limits<std::uint32_t>::max() - 1;
  if (ec == std::errc::result_out_of_range || value == 0 || value > kMaxIndex) {
    throw InputError(path, line_where(line), std::string("face ") + kind + " index " + shown() + " is out of range");
  }
  const auto count = static_cast<long long>(count_so_far);
  if (value < 0) {
    if (value < -count) {  // (not -value: LLONG_MIN has no negation)
      throw InputError(path, line_where(line),
                       std::string("face ") + kind + " index " + shown() + " is out of range (only " +
                           std::to_string(count_so_far) + " defined so far)");
    }
    return static_cast<std::uint32_t>(count + value);
  }
  if (value > forward.max_index) {
    forward.max_index = value;
    forward.line = line;
  }
  return static_cast<std::uint32_t>(value - 1);
}

/// "v", "v/vt", "v//vn" or "v/vt/vn".
ObjText::Corner parse_corner(const std::string& path, std::size_t line, std::string_view corner, const ObjText& obj,
                             std::array<ForwardRef, 3>& forward) {
  std::array<std::string_view, 3> parts{};
  std::size_t n = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= corner.size(); ++i) {
    if (i == corner.size() || corner[i] == '/') {
      if (n == 3) {
        throw InputError(path, line_where(line), "bad face corner '" + std::string(corner) +
                                                     "' (expected v, v/vt, v//vn or v/vt/vn)");
      }
      parts[n++] = corner.substr(start, i - start);
      start = i + 1;
    }
  }
  if (corner.front() == '#') {
    throw InputError(path, line_where(line), "a comment after the corners of a face is not supported");
  }
  const bool ok_shape = !parts[0].empty() && !(n == 2 && parts[1].empty()) && !(n == 3 && parts[2].empty());
  if (!ok_shape) {
    throw InputError(path, line_where(line),
                     "bad face corner '" + std::string(corner) + "' (expected v, v/vt, v//vn or v/vt/vn)");
  }
  ObjText::Corner c;
  c.v = parse_index(path, line, parts[0], "vertex", obj.positions.size(), forward[0]);
  if (n >= 2 && !parts[1].empty()) c.vt = parse_index(path, line, parts[1], "texcoord", obj.us.size(), forward[1]);
  if (n == 3) c.vn = parse_index(path, line, parts[2], "normal", obj.normals.size(), forward[2]);
  return c;
}

/// The rest of a statement's line, without a trailing comment and the spaces around it.
std::string_view statement_argument(std::string_view rest) {
  if (const auto hash = rest.find('#'); hash != std::string_view::npos) rest = rest.substr(0, hash);
  while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
  while (!rest.empty() && is_space(rest.back())) rest.remove_suffix(1);
  return rest;
}

}  // namespace

ObjText read_obj_text(const std::string& path, const std::string& text) {
  ObjText obj;
  if (text.size() >= 2 && ((text[0] == '\xff' && text[1] == '\xfe') || (text[0] == '\xfe' && text[1] == '\xff'))) {
    throw InputError(path, "", "is UTF-16 text; an OBJ file is read as UTF-8 (ASCII): save it as UTF-8");
  }
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw InputError(path, line_where(static_cast<std::size_t>(line)), "a NUL byte: an OBJ file is text");
  }
  // A rough count of each statement, so that the arrays grow once (a line is at least ~20
  // bytes for a vertex).
  obj.positions.reserve(text.size() / 64);
  obj.corners.reserve(text.size() / 16);
  std::array<ForwardRef, 3> forward{};  // vertex, texcoord, normal
  std::vector<std::string_view> fields;
  std::vector<ObjText::Corner> polygon;
  std::uint32_t group = 0;  // faces before any usemtl: group 0, the file's default material
  obj.usemtl_lines.emplace_back();
  std::vector<std::string> group_names{""};
  std::size_t line_no = 0;
  std::size_t pos = text.rfind("\xef\xbb\xbf", 0) == 0 ? 3 : 0;  // a UTF-8 byte order mark
  while (pos < text.size()) {
    // Lines end at "\n", "\r\n" or "\r".
    std::size_t end = pos;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    std::string_view line(text.data() + pos, end - pos);
    pos = end;
    if (pos < text.size()) {
      if (text[pos] == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') ++pos;
      ++pos;
    }
    ++line_no;

    std::size_t first = 0;
    while (first < line.size() && is_space(line[first])) ++first;
    line.remove_prefix(first);
    if (line.empty() || line[0] == '#') continue;

    const auto keyword_is = [&](std::string_view kw) {
      return line.size() > kw.size() && line.substr(0, kw.size()) == kw && is_space(line[kw.size()]);
    };
    if (keyword_is("v") || keyword_is("vn") || keyword_is("vt")) {
      const bool is_v = keyword_is("v");
      const bool is_vn = keyword_is("vn");
      std::string_view rest = line.substr(is_v ? 2 : 3);
      if (const auto hash = rest.find('#'); hash != std::string_view::npos) rest = rest.substr(0, hash);
      split_fields(rest, fields);
      // v: x y z [w] or x y z r g b (the common colour extension); vn: x y z; vt: u [v [w]].
      const std::size_t lo = is_v ? 3 : (is_vn ? 3 : 1);
      const std::size_t hi = is_v ? 7 : 3;
      if (fields.size() < lo || fields.size() > hi) {
        const char* kw = is_v ? "v" : (is_vn ? "vn" : "vt");
        const char* expect = is_v ? "3 coordinates" : (is_vn ? "3 components" : "1 to 3 texture coordinates");
        throw InputError(path, line_where(line_no), std::string("'") + kw + "' line needs " + expect +
                                                        ", found " + std::to_string(fields.size()));
      }
      std::array<double, 3> x{};
      for (std::size_t k = 0; k < fields.size(); ++k) {  // a v line's x y z are positions (r g b after them are not)
        const double value = is_v && k < 3 ? parse_number(path, line_no, fields[k], kMaxPositionMagnitude)
                                           : parse_number(path, line_no, fields[k]);
        if (k < 3) x[k] = value;
      }
      if (is_v) obj.positions.push_back({x[0], x[1], x[2]});
      else if (is_vn) obj.normals.push_back({x[0], x[1], x[2]});
      else obj.us.push_back(x[0]), obj.vs.push_back(x[1]);
    } else if (keyword_is("f")) {
      split_fields(line.substr(2), fields);
      if (fields.size() < 3) {
        throw InputError(path, line_where(line_no),
                         "a face needs at least 3 vertices, found " + std::to_string(fields.size()));
      }
      polygon.clear();
      for (const auto f : fields) {
        const ObjText::Corner c = parse_corner(path, line_no, f, obj, forward);
        obj.every_corner_has_uv = obj.every_corner_has_uv && c.vt != ObjText::kNone;
        obj.every_corner_has_normal = obj.every_corner_has_normal && c.vn != ObjText::kNone;
        polygon.push_back(c);
      }
      // A polygon as a fan from its first corner (exact for convex ones, which exporters write;
      // a concave polygon's fan may fold over), as for every other format (mesh_import.cpp).
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        obj.corners.push_back(polygon[0]);
        obj.corners.push_back(polygon[k]);
        obj.corners.push_back(polygon[k + 1]);
        obj.triangle_groups.push_back(group);
      }
    } else if (keyword_is("usemtl")) {
      const std::string name(statement_argument(line.substr(6)));
      const auto known = std::find(group_names.begin() + 1, group_names.end(), name);
      group = static_cast<std::uint32_t>(known - group_names.begin());
      if (known == group_names.end()) group_names.push_back(name), obj.usemtl_lines.push_back("usemtl " + name);
    } else if (keyword_is("mtllib")) {
      obj.material_libraries.append(line).append("\n");
    }
    // Every other statement (o, g, s, l, p, ...) does not concern us.
  }
  const std::array<std::pair<std::size_t, const char*>, 3> totals{
      {{obj.positions.size(), "vertex"}, {obj.us.size(), "texcoord"}, {obj.normals.size(), "normal"}}};
  for (std::size_t k = 0; k < 3; ++k) {
    if (forward[k].max_index > static_cast<long long>(totals[k].first)) {
      throw InputError(path, line_where(forward[k].line),
                       std::string("face ") + totals[k].second + " index " + std::to_string(forward[k].max_index) +
                           " is out of range (the file defines " + std::to_string(totals[k].first) + ")");
    }
  }
  if (obj.corners.empty()) throw InputError(path, "", "the mesh has no triangles (the file has no 'f' line)");
  return obj;
}

}  // namespace inkmat

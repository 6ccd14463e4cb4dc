// The docs texts of settings_table.h and its generated blocks.
#include <inkmat/core/settings_table.h>

#include <sstream>

#include <inkmat/core/error.h>
#include <inkmat/core/vec.h>

namespace inkmat {

namespace {

// Six significant digits, as a person writes them; the bounds the tables use in radians read
// as multiples of π.
std::string docs_number(double v) {
  if (v == kPi) return "π";
  if (v == kPi / 2) return "π/2";
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string begin_marker(const std::string& name) { return "<!-- BEGIN generated: " + name + " -->\n"; }
std::string end_marker(const std::string& name) { return "<!-- END generated: " + name + " -->"; }

// [start of the content, end of the content) of the block, or throws.
std::pair<std::size_t, std::size_t> block_span(const std::string& text, const std::string& name, const std::string& file) {
  const std::string begin = begin_marker(name), end = end_marker(name);
  const std::size_t b = text.find(begin);
  const std::size_t e = b == std::string::npos ? b : text.find(end, b + begin.size());
  if (e == std::string::npos)
    throw InputError(file, name, "expected a generated block '" + begin.substr(0, begin.size() - 1) + "' ... '" + end + "'");
  return {b + begin.size(), e};
}

}  // namespace

std::string docs_number_type(const NumberRange& r) {
  const bool no_min = r.min <= -1e299, no_max = r.max >= 1e299;
  if (no_min && no_max) return "number";
  if (no_max) return std::string("number ") + (r.min_exclusive ? "> " : "≥ ") + docs_number(r.min);
  if (no_min) return std::string("number ") + (r.max_exclusive ? "< " : "≤ ") + docs_number(r.max);
  if (!r.min_exclusive && !r.max_exclusive) return "number " + docs_number(r.min) + ".." + docs_number(r.max);
  return std::string("number in ") + (r.min_exclusive ? "(" : "[") + docs_number(r.min) + ", " + docs_number(r.max) +
         (r.max_exclusive ? ")" : "]");
}

std::string docs_integer_type(int min, int max) { return "integer " + std::to_string(min) + ".." + std::to_string(max); }

std::string docs_enum_type(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += "`\"" + names[i] + "\"`";
  }
  return s;
}

std::string docs_default(const nlohmann::json& value) {
  std::string s = "`";
  if (value.is_string()) s.append("\"").append(value.get<std::string>()).append("\"");
  else if (value.is_number_float()) s += docs_number(value.get<double>());
  else s += value.dump();
  return s + "`";
}

std::string docs_cell(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (c == '|') s += '\\';
    s += c;
  }
  return s;
}

std::string generated_block(const std::string& text, const std::string& name, const std::string& file) {
  const auto [b, e] = block_span(text, name, file);
  return text.substr(b, e - b);
}

std::string replace_generated_block(const std::string& text, const std::string& name, const std::string& content,
                                    const std::string& file) {
  const auto [b, e] = block_span(text, name, file);
  return text.substr(0, b) + content + text.substr(e);
}

}  // namespace inkmat

#include <inkmat/core/json_reader.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <functional>
#include <set>
#include <sstream>
#include <vector>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>

namespace inkmat {

namespace {

std::string line_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') { ++line; column = 1; } else { ++column; }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Finds where the parser gave up: nlohmann reports a number too large for a double
// (e.g. 1e999) as out_of_range without a position, but hands the position to a SAX handler.
struct ErrorLocator : nlohmann::json::json_sax_t {
  std::size_t position = 0;
  std::string token;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t pos, const std::string& last_token, const nlohmann::detail::exception&) override {
    position = pos;
    token = last_token;
    return false;
  }
};

// What JSON allows and a hostile document exploits, refused while parsing: nesting deeper than
// kMaxJsonDepth (every later walk of the document recurses) and a key given twice in one object
// (nlohmann keeps the last silently, so a bad first value would go unseen). Tracks the path of
// the value being parsed for the message.
class StrictJsonCheck {
 public:
  explicit StrictJsonCheck(const std::string& file_label) : file_(file_label) {}

  bool operator()(int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (depth >= kMaxJsonDepth)
          throw InputError(file_, path(), "the document nests deeper than " + std::to_string(kMaxJsonDepth) +
                                              " levels (expected at most " + std::to_string(kMaxJsonDepth) + ")");
        frames_.push_back({event == Event::object_start, {}, {}, 0});
        break;
      case Event::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second)
          throw InputError(file_, path(), "the key \"" + f.key + "\" appears twice in one object (expected each key once)");
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        next_element();
        break;
      case Event::value: next_element(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;  // objects: the keys so far
    std::string key;             // objects: the current key
    std::size_t index;           // arrays: the current element
  };
  void next_element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.object) {
        if (f.key.empty()) continue;
        if (!p.empty()) p += '.';
        p += f.key;
      } else {
        p += "[" + std::to_string(f.index) + "]";
      }
      if (p.size() > 200) return p + "...";
    }
    return p;
  }
  std::string file_;
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& file_label) {
  try {
    StrictJsonCheck check(file_label);
    return nlohmann::json::parse(text, std::ref(check));
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into a line and column a person can find.
    const std::size_t offset = e.byte == 0 ? 0 : e.byte - 1;
    std::string detail = e.what();
    const auto pos = detail.find("syntax error");
    if (pos != std::string::npos) detail = detail.substr(pos);
    throw InputError(file_label, line_column(text, offset), "malformed JSON: " + detail);
  } catch (const nlohmann::json::out_of_range&) {
    // A number literal that overflows a double (JSON has no infinity): point at its start.
    ErrorLocator locator;
    nlohmann::json::sax_parse(text, &locator);
    const std::size_t start = locator.position >= locator.token.size() ? locator.position - locator.token.size() : 0;
    throw InputError(file_label, line_column(text, start),
                     "malformed JSON: the number " + locator.token + " does not fit in a double (expected a finite number)");
  }
}

nlohmann::json parse_json_file(const std::string& path) {
  return parse_json_text(read_input_file(path, kJsonFileLimit), path);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) { best_d = d; best = c; }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string NumberRange::describe() const {
  auto fmt = [](double x) { std::ostringstream os; os << x; return os.str(); };
  const bool no_min = min <= -1e299, no_max = max >= 1e299;
  if (no_min && no_max) return "a finite number";
  if (no_max && min == 0) return min_exclusive ? "a positive number" : "a non-negative number";
  if (no_max) return std::string("a number ") + (min_exclusive ? "> " : ">= ") + fmt(min);
  if (no_min) return std::string("a number ") + (max_exclusive ? "< " : "<= ") + fmt(max);
  return std::string("a number in ") + (min_exclusive ? "(" : "[") + fmt(min) + ", " + fmt(max) +
         (max_exclusive ? ")" : "]");
}

std::string describe_json(const nlohmann::json& value) {
  if (value.is_object()) return "an object";
  if (value.is_array()) return "an array of " + std::to_string(value.size());
  if (value.is_null()) return "null";
  std::string s = value.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

JsonNode::JsonNode(const nlohmann::json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)),
      known_(std::make_shared<std::set<std::string>>()) {}

void JsonNode::fail(const std::string& expected) const {
  throw InputError(file_, path_.empty() ? "(top level)" : path_, expected);
}

std::string JsonNode::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void JsonNode::require_object() const {
  if (!value_->is_object()) fail("expected an object, got " + describe_json(*value_));
}

bool JsonNode::has(const std::string& key) const {
  require_object();
  known_->insert(key);
  return value_->contains(key);
}

JsonNode JsonNode::at(const std::string& key) const {
  if (!has(key)) {
    // A misspelt required key would otherwise never reach finish()'s did-you-mean. Keys read
    // later are not known yet, so only a close spelling counts (not any short key).
    std::string msg = "missing required key '" + key + "'";
    const std::size_t limit = key.size() <= 3 ? 1 : std::max<std::size_t>(2, key.size() / 3);
    for (const auto& item : value_->items())
      if (!known_->count(item.key()) && edit_distance(item.key(), key) <= limit) {
        msg += " (found '" + item.key() + "': did you mean '" + key + "'?)";
        break;
      }
    fail(msg);
  }
  return JsonNode((*value_)[key], file_, child_path(key));
}

std::optional<JsonNode> JsonNode::get(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return JsonNode((*value_)[key], file_, child_path(key));
}

void JsonNode::finish() const {
  require_object();
  std::vector<std::string> known(known_->begin(), known_->end());
  for (const auto& item : value_->items()) {
    if (known_->count(item.key())) continue;
    std::string msg = "unknown key '" + item.key() + "'";
    const std::string suggestion = closest_match(item.key(), known);
    if (!suggestion.empty()) msg += " (did you mean '" + suggestion + "'?)";
    else {
      msg += "; expected one of:";
      for (const auto& k : known) msg += " " + k;
    }
    fail(msg);
  }
}

double JsonNode::as_number(const NumberRange& range) const {
  if (!value_->is_number()) fail("expected " + range.describe() + ", got " + describe_json(*value_));
  const double v = value_->get<double>();
  if (!range.contains(v)) {
    // Beyond the implicit bound of an open-ended range: say the bound, not only the kind.
    const bool implicit = std::isfinite(v) && ((v > range.max && range.max >= 1e299) || (v < range.min && range.min <= -1e299));
    fail("expected " + range.describe() + (implicit ? " (of magnitude at most 1e+300)" : "") + ", got " + describe_json(*value_));
  }
  return v;
}

int JsonNode::as_int(int min, int max) const {
  const std::string want = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!value_->is_number()) fail("expected " + want + ", got " + describe_json(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v) || v != std::floor(v) || v < min || v > max) fail("expected " + want + ", got " + describe_json(*value_));
  return static_cast<int>(v);
}

std::uint64_t JsonNode::as_uint64() const {
  if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
  if (value_->is_number_integer() && value_->get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(value_->get<std::int64_t>());
  fail("expected a non-negative integer, got " + describe_json(*value_));
}

bool JsonNode::as_bool() const {
  if (!value_->is_boolean()) fail("expected true or false, got " + describe_json(*value_));
  return value_->get<bool>();
}

std::string JsonNode::as_string() const {
  if (!value_->is_string()) fail("expected a string, got " + describe_json(*value_));
  return value_->get<std::string>();
}

std::string JsonNode::as_enum(std::initializer_list<const char*> choices) const {
  return as_enum(std::vector<std::string>(choices.begin(), choices.end()));
}

std::string JsonNode::as_enum(const std::vector<std::string>& names) const {
  std::string list;
  for (const std::string& c : names) list += (list.empty() ? "" : ", ") + std::string("\"") + c + "\"";
  if (!value_->is_string()) fail("expected one of " + list + ", got " + describe_json(*value_));
  const std::string s = value_->get<std::string>();
  if (std::find(names.begin(), names.end(), s) != names.end()) return s;
  std::string msg = "expected one of " + list + ", got \"" + s + "\"";
  const std::string suggestion = closest_match(s, names);
  if (!suggestion.empty()) msg += " (did you mean \"" + suggestion + "\"?)";
  fail(msg);
}

Vec3 JsonNode::as_vec3() const {
  if (!value_->is_array() || value_->size() != 3) fail("expected an array of 3 numbers [x, y, z], got " + describe_json(*value_));
  double v[3];
  for (std::size_t i = 0; i < 3; ++i) v[i] = element(i).as_number();
  return {v[0], v[1], v[2]};
}

Vec3 JsonNode::as_direction() const {
  const Vec3 v = as_vec3();
  const double l = length(v);
  if (!(l > 1e-12) || !std::isfinite(l)) fail("expected a direction of non-zero length, got " + describe_json(*value_));
  return v / l;
}

Vec3 JsonNode::as_color(const NumberRange& range) const {
  if (value_->is_number()) {
    const double v = as_number(range);
    return {v, v, v};
  }
  if (!value_->is_array() || value_->size() != 3)
    fail("expected " + range.describe() + " or an array of 3 such numbers [r, g, b], got " + describe_json(*value_));
  return {element(0).as_number(range), element(1).as_number(range), element(2).as_number(range)};
}

std::size_t JsonNode::size() const {
  if (!value_->is_array()) fail("expected an array, got " + describe_json(*value_));
  return value_->size();
}

JsonNode JsonNode::element(std::size_t i) const {
  return JsonNode((*value_)[i], file_, path_ + "[" + std::to_string(i) + "]");
}

std::vector<JsonNode> JsonNode::elements() const {
  std::vector<JsonNode> out;
  for (std::size_t i = 0; i < size(); ++i) out.push_back(element(i));
  return out;
}

double JsonNode::number_or(const std::string& key, double fallback, const NumberRange& range) const {
  const auto n = get(key);
  return n ? n->as_number(range) : fallback;
}
int JsonNode::int_or(const std::string& key, int fallback, int min, int max) const {
  const auto n = get(key);
  return n ? n->as_int(min, max) : fallback;
}
bool JsonNode::bool_or(const std::string& key, bool fallback) const {
  const auto n = get(key);
  return n ? n->as_bool() : fallback;
}
std::string JsonNode::string_or(const std::string& key, const std::string& fallback) const {
  const auto n = get(key);
  return n ? n->as_string() : fallback;
}
std::string JsonNode::enum_or(const std::string& key, const std::string& fallback,
                              std::initializer_list<const char*> choices) const {
  const auto n = get(key);
  return n ? n->as_enum(choices) : fallback;
}
Vec3 JsonNode::vec3_or(const std::string& key, const Vec3& fallback) const {
  const auto n = get(key);
  return n ? n->as_vec3() : fallback;
}
Vec3 JsonNode::color_or(const std::string& key, const Vec3& fallback, const NumberRange& range) const {
  const auto n = get(key);
  return n ? n->as_color(range) : fallback;
}

}  // namespace inkmat

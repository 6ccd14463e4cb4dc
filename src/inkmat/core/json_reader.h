#pragma once
// Reading user JSON with exact error locations (STYLE practice 4: no silently ignored keys).
//
// A JsonNode is a view on one value of a document, together with the file it came from and
// its JSON path (e.g. `material.brdf.lobes[0].n`). Reading a key through an object node
// records it as known; finish() then rejects every key that was never asked for, with a
// did-you-mean suggestion. Every conversion failure throws InputError(file, path, expected).
#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/core/vec.h>

namespace inkmat {

/// The deepest nesting a document may have (inkmat's own files need 6).
inline constexpr int kMaxJsonDepth = 64;

/// Parses a JSON file (through core/input_file.h's gate: a regular file of at most 64 MiB).
/// Malformed JSON gives InputError with line and column; nesting deeper than kMaxJsonDepth and
/// a key twice in one object give InputError with the JSON path.
nlohmann::json parse_json_file(const std::string& path);
nlohmann::json parse_json_text(const std::string& text, const std::string& file_label);

/// Levenshtein distance (for did-you-mean suggestions).
std::size_t edit_distance(const std::string& a, const std::string& b);
/// The closest candidate within a small edit distance, or "".
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

struct NumberRange {
  double min = -1e300, max = 1e300;
  bool min_exclusive = false, max_exclusive = false;
  static NumberRange any() { return {}; }
  static NumberRange positive() { return {0, 1e300, true, false}; }
  static NumberRange non_negative() { return {0, 1e300, false, false}; }
  static NumberRange unit() { return {0, 1, false, false}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  bool contains(double v) const;
  std::string describe() const;  // "a positive number", "a number in [0, 1]", ...
};

class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string file, std::string path);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const nlohmann::json& raw() const { return *value_; }
  [[noreturn]] void fail(const std::string& expected) const;

  // --- object access ---------------------------------------------------------------
  bool is_object() const { return value_->is_object(); }
  void require_object() const;
  bool has(const std::string& key) const;  // also records the key as known
  JsonNode at(const std::string& key) const;  // required member
  std::optional<JsonNode> get(const std::string& key) const;  // optional member
  /// Rejects members never asked for (and nulls are not special: an unknown key is an error).
  void finish() const;

  // --- conversions of this value -------------------------------------------------------
  double as_number(const NumberRange& range = NumberRange::any()) const;
  int as_int(int min, int max) const;
  std::uint64_t as_uint64() const;
  bool as_bool() const;
  std::string as_string() const;
  std::string as_enum(std::initializer_list<const char*> choices) const;
  std::string as_enum(const std::vector<std::string>& choices) const;
  Vec3 as_vec3() const;                          // [x, y, z], finite
  Vec3 as_direction() const;                     // [x, y, z], finite, non-zero length; normalised
  /// A number (all channels equal) or [r, g, b], each within `range`.
  Vec3 as_color(const NumberRange& range) const;
  std::size_t size() const;  // array length (requires an array)
  JsonNode element(std::size_t i) const;
  std::vector<JsonNode> elements() const;  // requires an array

  // --- shortcuts: optional member with a default ------------------------------------
  double number_or(const std::string& key, double fallback, const NumberRange& range = NumberRange::any()) const;
  int int_or(const std::string& key, int fallback, int min, int max) const;
  bool bool_or(const std::string& key, bool fallback) const;
  std::string string_or(const std::string& key, const std::string& fallback) const;
  std::string enum_or(const std::string& key, const std::string& fallback,
                      std::initializer_list<const char*> choices) const;
  Vec3 vec3_or(const std::string& key, const Vec3& fallback) const;
  Vec3 color_or(const std::string& key, const Vec3& fallback, const NumberRange& range) const;

 private:
  std::string child_path(const std::string& key) const;
  const nlohmann::json* value_;
  std::string file_, path_;
  std::shared_ptr<std::set<std::string>> known_;
};

/// Short rendering of a JSON value for messages ("-3", "\"abc\"", "an object", ...).
std::string describe_json(const nlohmann::json& value);

}  // namespace inkmat

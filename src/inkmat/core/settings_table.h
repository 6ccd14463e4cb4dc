#pragma once
// One table per settings section (a scene's `style`, its `analysis`): every field of a settings
// struct listed once — its JSON key, kind and range, unit and doc — and from that one list come
// reading with validation (JsonNode's messages: file, JSON path, what was expected; unknown keys
// rejected with a did-you-mean), writing back to JSON, and the section's table in docs/SCENE.md.
//
//   SettingsTable<Style> t;
//   t.number("page.width_mm", member(&Style::page, &Page::width_mm), NumberRange::closed(0, 1e4), "...", "mm");
//   t.read(node, style);        // overrides the keys present; the rest keep style's values
//   t.write(style);             // every field, nested objects by the keys' dots
//   t.markdown_table();         // | key | type | default | meaning |, defaults from Style{}
//
// A field reaches its value through a pointer to a member (&Style::seed) or one level down
// (member(&Style::page, &Page::width_mm)). Checks across fields stay explicit code after read().
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/core/json_reader.h>

namespace inkmat {

/// A member of a member: member(&Style::page, &Page::width_mm) reaches style.page.width_mm.
template <typename Outer, typename Inner, typename V>
struct NestedMember {
  Inner Outer::*outer;
  V Inner::*inner;
  template <typename O>
  auto& operator()(O& o) const { return (o.*outer).*inner; }
};
template <typename Outer, typename Inner, typename V>
NestedMember<Outer, Inner, V> member(Inner Outer::*outer, V Inner::*inner) { return {outer, inner}; }

/// An enum's JSON names: (value, name), every enumerator once.
template <typename E>
using EnumNames = std::vector<std::pair<E, std::string>>;

/// JSON value = stored value x per / times (e.g. degrees in JSON, radians inside: {kPi, 180}).
/// Reading computes json x times / per in that order, as hand-written code did.
struct FieldScale {
  double times = 1, per = 1;
};

// Docs texts of the kinds (settings_table.cpp).
std::string docs_number_type(const NumberRange& range);  // "number 0..1", "number in (0, π/2)", "number ≥ 0"
std::string docs_integer_type(int min, int max);          // "integer 1..3"
std::string docs_enum_type(const std::vector<std::string>& names);  // "`\"a\"`, `\"b\"` or `\"c\"`"
std::string docs_default(const nlohmann::json& value);    // "`0.25`", "`\"auto\"`", "`true`"
std::string docs_cell(const std::string& text);           // escapes '|' for a table cell

/// The marked block "<!-- BEGIN generated: NAME -->\n...<!-- END generated: NAME -->" of a
/// document, and the document with that block's content replaced. A missing block throws
/// InputError naming `file`.
std::string generated_block(const std::string& text, const std::string& name, const std::string& file);
std::string replace_generated_block(const std::string& text, const std::string& name, const std::string& content,
                                    const std::string& file);

template <typename T>
class SettingsTable {
 public:
  struct Field {
    std::string key;          // dots name nested objects: "hatch.layout"
    std::string type;         // the docs' type column
    std::string unit;         // appended to the type in the docs; "" for none
    std::string doc;          // the docs' meaning column
    std::string default_doc;  // the docs' default column when T{}'s value is not it; else ""
    std::function<void(const JsonNode&, T&)> read;
    std::function<nlohmann::json(const T&)> write;
  };

  const std::vector<Field>& fields() const { return fields_; }

  // --- building the table -------------------------------------------------------------------
  template <typename Access>
  void number(std::string key, Access access, NumberRange range, std::string doc, std::string unit = "",
              FieldScale scale = {}) {
    add({std::move(key), docs_number_type(range), std::move(unit), std::move(doc), "",
         [=](const JsonNode& v, T& t) { ref(t, access) = v.as_number(range) * scale.times / scale.per; },
         [=](const T& t) { return nlohmann::json(ref(t, access) * scale.per / scale.times); }});
  }
  /// A number, or `word` standing for the value `word_value` ("auto" for 0).
  template <typename Access>
  void number_or_word(std::string key, Access access, NumberRange range, const char* word, double word_value,
                      std::string doc, std::string unit = "") {
    add({std::move(key), std::string("`\"") + word + "\"` or " + docs_number_type(range), std::move(unit),
         std::move(doc), "",
         [=](const JsonNode& v, T& t) {
           if (v.raw().is_string()) {
             v.as_enum({word});
             ref(t, access) = word_value;
           } else {
             ref(t, access) = v.as_number(range);
           }
         },
         [=](const T& t) { return ref(t, access) == word_value ? nlohmann::json(word) : nlohmann::json(ref(t, access)); }});
  }
  template <typename Access>
  void integer(std::string key, Access access, int min, int max, std::string doc, std::string unit = "") {
    add({std::move(key), docs_integer_type(min, max), std::move(unit), std::move(doc), "",
         [=](const JsonNode& v, T& t) { ref(t, access) = v.as_int(min, max); },
         [=](const T& t) { return nlohmann::json(ref(t, access)); }});
  }
  template <typename Access>
  void uint64(std::string key, Access access, std::string doc, std::string default_doc = "") {
    add({std::move(key), "integer ≥ 0", "", std::move(doc), std::move(default_doc),
         [=](const JsonNode& v, T& t) { ref(t, access) = v.as_uint64(); },
         [=](const T& t) { return nlohmann::json(static_cast<std::uint64_t>(ref(t, access))); }});
  }
  template <typename Access>
  void boolean(std::string key, Access access, std::string doc) {
    add({std::move(key), "boolean", "", std::move(doc), "", [=](const JsonNode& v, T& t) { ref(t, access) = v.as_bool(); },
         [=](const T& t) { return nlohmann::json(static_cast<bool>(ref(t, access))); }});
  }
  /// A string, checked by `check` (which returns "" for a good value, else what was expected);
  /// `type` is the docs' type column ("SVG colour").
  template <typename Access>
  void text(std::string key, Access access, std::string type, std::function<std::string(const std::string&)> check,
            std::string doc) {
    add({std::move(key), std::move(type), "", std::move(doc), "",
         [=](const JsonNode& v, T& t) {
           const std::string value = v.as_string();
           if (const std::string expected = check(value); !expected.empty())
             v.fail(expected + ", got \"" + value.substr(0, 80) + "\"");
           ref(t, access) = value;
         },
         [=](const T& t) { return nlohmann::json(ref(t, access)); }});
  }
  /// An enum written as one of `names` (value, name).
  template <typename Access, typename E = std::remove_cvref_t<decltype(std::declval<Access>()(std::declval<T&>()))>>
  void enumeration(std::string key, Access access, EnumNames<E> names, std::string doc) {
    std::vector<std::string> words;
    for (const auto& n : names) words.push_back(n.second);
    add({std::move(key), docs_enum_type(words), "", std::move(doc), "",
         [=](const JsonNode& v, T& t) {
           const std::string word = v.as_enum(words);
           for (const auto& [value, name] : names)
             if (name == word) ref(t, access) = value;
         },
         [=](const T& t) {
           for (const auto& [value, name] : names)
             if (value == ref(t, access)) return nlohmann::json(name);
           return nlohmann::json(nullptr);  // unreachable: every enumerator is named
         }});
  }
  /// The same for a direct member (a pointer to member is no callable).
  template <typename E>
  void enumeration(std::string key, E T::*access, EnumNames<E> names, std::string doc) {
    enumeration(std::move(key), [access](auto& t) -> auto& { return t.*access; }, std::move(names), std::move(doc));
  }

  // --- using it -------------------------------------------------------------------------------
  /// Reads the keys present in the object `node` onto `out`; wrong kinds, values out of range
  /// and unknown keys (at every level) throw InputError naming the JSON path.
  void read(const JsonNode& node, T& out) const { read_level(node, "", out); }
  void read(const nlohmann::json& json, const std::string& file, const std::string& path, T& out) const {
    read(JsonNode(json, file, path), out);
  }
  /// Every field, in the form read() takes: read(write(t)) == t (up to the scale's rounding).
  nlohmann::json write(const T& t) const {
    nlohmann::json j = nlohmann::json::object();
    for (const Field& f : fields_) j[json_pointer(f.key)] = f.write(t);
    return j;
  }
  /// The docs' table: key, type (with unit), default (T{}'s), meaning; one row per field.
  std::string markdown_table() const {
    const T defaults{};
    std::string s = "| key | type | default | meaning |\n|---|---|---|---|\n";
    for (const Field& f : fields_) {
      const std::string type = f.unit.empty() ? f.type : f.type + " (" + f.unit + ")";
      const std::string def = f.default_doc.empty() ? docs_default(f.write(defaults)) : f.default_doc;
      s += "| `" + f.key + "` | " + docs_cell(type) + " | " + docs_cell(def) + " | " + docs_cell(f.doc) + " |\n";
    }
    return s;
  }

 private:
  template <typename O, typename Access>
  static decltype(auto) ref(O& t, const Access& access) {
    if constexpr (std::is_member_object_pointer_v<Access>) return (t.*access);
    else return access(t);
  }
  static nlohmann::json::json_pointer json_pointer(std::string key) {
    for (char& c : key)
      if (c == '.') c = '/';
    return nlohmann::json::json_pointer("/" + key);
  }
  void add(Field f) { fields_.push_back(std::move(f)); }

  // One object level: its own keys and, once each, the groups below it ("texture" for
  // "texture.marks"), in the order of the table; then unknown keys at this level are rejected.
  void read_level(const JsonNode& node, const std::string& prefix, T& out) const {
    node.require_object();
    std::vector<std::string> groups;
    for (const Field& f : fields_) {
      if (f.key.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string rest = f.key.substr(prefix.size());
      const std::size_t dot = rest.find('.');
      if (dot == std::string::npos) {
        if (const auto v = node.get(rest)) f.read(*v, out);
        continue;
      }
      const std::string group = rest.substr(0, dot);
      bool seen = false;
      for (const std::string& g : groups) seen = seen || g == group;
      if (seen) continue;
      groups.push_back(group);
      if (const auto child = node.get(group)) read_level(*child, prefix + group + ".", out);
    }
    node.finish();
  }

  std::vector<Field> fields_;
};

}  // namespace inkmat

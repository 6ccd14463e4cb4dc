// The `style` section (style.h, docs/SCENE.md).
#include <inkmat/ink/style.h>

#include <optional>

#include <inkmat/core/json_reader.h>

namespace inkmat {

namespace {

template <typename E>
struct EnumNames {
  E value;
  const char* name;
};

constexpr EnumNames<InkStyle::Marks> kMarks[] = {{InkStyle::Marks::stipple, "stipple"}, {InkStyle::Marks::hatch, "hatch"}};
constexpr EnumNames<InkStyle::Direction> kDirections[] = {{InkStyle::Direction::vertical, "vertical"},
                                                          {InkStyle::Direction::horizontal, "horizontal"}};
constexpr EnumNames<InkStyle::HatchLayout> kLayouts[] = {{InkStyle::HatchLayout::flow, "flow"},
                                                          {InkStyle::HatchLayout::aligned, "aligned"}};
constexpr EnumNames<InkStyle::GlossMethod> kGloss[] = {{InkStyle::GlossMethod::swap, "swap"},
                                                       {InkStyle::GlossMethod::threshold, "threshold"},
                                                       {InkStyle::GlossMethod::plain, "plain"},
                                                       {InkStyle::GlossMethod::none, "none"}};
constexpr EnumNames<InkStyle::Demarcation> kDemarcation[] = {{InkStyle::Demarcation::automatic, "auto"},
                                                             {InkStyle::Demarcation::always, "always"},
                                                             {InkStyle::Demarcation::never, "never"}};
constexpr EnumNames<InkStyle::TextureMarks> kTextureMarks[] = {{InkStyle::TextureMarks::automatic, "auto"},
                                                               {InkStyle::TextureMarks::lines, "lines"},
                                                               {InkStyle::TextureMarks::dots, "dots"}};

template <typename E, std::size_t N>
const char* name_of(const EnumNames<E> (&table)[N], E v) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return "?";
}

template <typename E, std::size_t N>
void read_enum(const JsonNode& n, const char* key, const EnumNames<E> (&table)[N], E& out) {
  const auto v = n.get(key);
  if (!v) return;
  if (!v->raw().is_string()) v->fail("expected a string");
  const std::string s = v->raw().get<std::string>();
  for (const auto& e : table)
    if (s == e.name) {
      out = e.value;
      return;
    }
  std::string choices;
  for (const auto& e : table) choices += std::string(choices.empty() ? "" : ", ") + "\"" + e.name + "\"";
  v->fail("expected one of " + choices + ", got " + describe_json(v->raw()));
}

void read_number(const JsonNode& n, const char* key, double& out, const NumberRange& range) {
  if (const auto v = n.get(key)) out = v->as_number(range);
}

}  // namespace

const char* to_string(InkStyle::Marks m) { return name_of(kMarks, m); }
const char* to_string(InkStyle::Direction d) { return name_of(kDirections, d); }
const char* to_string(InkStyle::HatchLayout l) { return name_of(kLayouts, l); }

InkStyle parse_style(const nlohmann::json& style, const std::string& file, const std::string& path, std::uint64_t seed) {
  InkStyle s;
  s.seed = seed;
  const JsonNode n(style, file, path);
  n.require_object();
  read_enum(n, "marks", kMarks, s.marks);
  if (const auto seed_node = n.get("seed")) s.seed = seed_node->as_uint64();

  if (const auto page = n.get("page")) {
    page->require_object();
    read_number(*page, "width_mm", s.page.width_mm, NumberRange::closed(0, 10000));
    read_number(*page, "pen_width_mm", s.page.pen_width_mm, NumberRange{0.01, 20, false, false});
    page->finish();
  }
  if (const auto hatch = n.get("hatch")) {
    hatch->require_object();
    read_enum(*hatch, "layout", kLayouts, s.hatch_layout);
    read_enum(*hatch, "direction", kDirections, s.hatch_direction);
    read_number(*hatch, "spacing_fraction", s.hatch_spacing_fraction, NumberRange{0, 1, true, false});
    s.hatch_families = hatch->int_or("families", s.hatch_families, 1, 3);
    read_number(*hatch, "cross_angle_deg", s.hatch_cross_angle_deg, NumberRange::closed(20, 90));
    read_number(*hatch, "taper_mm", s.hatch_taper_mm, NumberRange::closed(0, 100));
    read_number(*hatch, "stagger", s.hatch_stagger, NumberRange::unit());
    hatch->finish();
  }
  if (const auto texture = n.get("texture")) {
    texture->require_object();
    s.texture = texture->bool_or("enabled", s.texture);
    read_enum(*texture, "marks", kTextureMarks, s.texture_marks);
    if (const auto scale = texture->get("scale")) {
      if (scale->raw().is_string()) {
        scale->as_enum({"auto"});
        s.texture_scale = 0;
      } else {
        s.texture_scale = scale->as_number(NumberRange{0, 1000, true, false});
      }
    }
    read_number(*texture, "warp_fraction", s.warp_fraction, NumberRange::closed(0, 100));
    if (const auto p = texture->get("prototype")) {
      p->require_object();
      PrototypeOptions& o = s.prototype;
      read_number(*p, "length_fraction", o.length_fraction, NumberRange::closed(0, 1));
      read_number(*p, "angle_tolerance_rad", o.angle_tolerance_rad, NumberRange{0, 1.5707963267948966, true, false});
      read_number(*p, "turn_window_px", o.turn_window_px, NumberRange{0, 1000, true, false});
      read_number(*p, "split_turn_rad", o.split_turn_rad, NumberRange{0, 3.141592653589793, true, false});
      read_number(*p, "straight_turn_rad", o.straight_turn_rad, NumberRange{0, 3.141592653589793, true, false});
      read_number(*p, "min_straightness", o.min_straightness, NumberRange::unit());
      o.fallback_count = p->int_or("fallback_count", o.fallback_count, 0, 100000);
      p->finish();
    }
    texture->finish();
  }
  if (const auto gloss = n.get("gloss")) {
    gloss->require_object();
    read_enum(*gloss, "method", kGloss, s.gloss);
    read_number(*gloss, "highlight_threshold", s.highlight_threshold, NumberRange::non_negative());
    read_number(*gloss, "highlight_softness", s.highlight_softness, NumberRange::unit());
    read_number(*gloss, "p_sharp", s.p_sharp, NumberRange::non_negative());
    read_enum(*gloss, "demarcation", kDemarcation, s.demarcation);
    gloss->finish();
  }
  if (const auto combine = n.get("combine")) {
    combine->require_object();
    read_number(*combine, "texture_gap", s.texture_gap, NumberRange::closed(0, 10));
    combine->finish();
  }
  if (const auto contour = n.get("contour")) {
    contour->require_object();
    s.contour = contour->bool_or("enabled", s.contour);
    contour->finish();
  }
  if (const auto sk = n.get("sketchy")) {
    sk->require_object();
    s.sketchy_strokes = sk->int_or("strokes", s.sketchy_strokes, 1, 20);
    read_number(*sk, "jitter_mm", s.sketchy_jitter_mm, NumberRange::closed(0, 100));
    read_number(*sk, "wobble_mm", s.sketchy_wobble_mm, NumberRange{0, 10000, true, false});
    read_number(*sk, "overshoot_mm", s.sketchy_overshoot_mm, NumberRange::closed(0, 1000));
    read_number(*sk, "max_stroke_mm", s.sketchy_max_stroke_mm, NumberRange{0, 100000, true, false});
    sk->finish();
  }
  n.finish();
  return s;
}

nlohmann::json style_to_json(const InkStyle& s) {
  nlohmann::json j;
  j["marks"] = name_of(kMarks, s.marks);
  j["seed"] = s.seed;
  j["page"] = {{"width_mm", s.page.width_mm}, {"pen_width_mm", s.page.pen_width_mm}};
  j["hatch"] = {{"layout", name_of(kLayouts, s.hatch_layout)},
                {"direction", name_of(kDirections, s.hatch_direction)},
                {"spacing_fraction", s.hatch_spacing_fraction},
                {"families", s.hatch_families},
                {"cross_angle_deg", s.hatch_cross_angle_deg},
                {"taper_mm", s.hatch_taper_mm},
                {"stagger", s.hatch_stagger}};
  const PrototypeOptions& o = s.prototype;
  j["texture"] = {{"enabled", s.texture},
                  {"marks", name_of(kTextureMarks, s.texture_marks)},
                  {"warp_fraction", s.warp_fraction},
                  {"prototype",
                   {{"length_fraction", o.length_fraction},
                    {"angle_tolerance_rad", o.angle_tolerance_rad},
                    {"turn_window_px", o.turn_window_px},
                    {"split_turn_rad", o.split_turn_rad},
                    {"straight_turn_rad", o.straight_turn_rad},
                    {"min_straightness", o.min_straightness},
                    {"fallback_count", o.fallback_count}}}};
  if (s.texture_scale > 0) j["texture"]["scale"] = s.texture_scale;
  else j["texture"]["scale"] = "auto";
  j["gloss"] = {{"method", name_of(kGloss, s.gloss)},
                {"highlight_threshold", s.highlight_threshold},
                {"highlight_softness", s.highlight_softness},
                {"p_sharp", s.p_sharp},
                {"demarcation", name_of(kDemarcation, s.demarcation)}};
  j["combine"] = {{"texture_gap", s.texture_gap}};
  j["contour"] = {{"enabled", s.contour}};
  j["sketchy"] = {{"strokes", s.sketchy_strokes},
                  {"jitter_mm", s.sketchy_jitter_mm},
                  {"wobble_mm", s.sketchy_wobble_mm},
                  {"overshoot_mm", s.sketchy_overshoot_mm},
                  {"max_stroke_mm", s.sketchy_max_stroke_mm}};
  return j;
}

}  // namespace inkmat

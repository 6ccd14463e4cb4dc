// The `style` section (style.h, docs/SCENE.md): its field table, which parse_style and
// style_to_json read and write through.
#include <inkmat/ink/style.h>

#include <inkmat/core/error.h>
#include <inkmat/core/vec.h>

namespace inkmat {

namespace {

const EnumNames<InkStyle::Marks> kMarks = {{InkStyle::Marks::stipple, "stipple"}, {InkStyle::Marks::hatch, "hatch"}};
const EnumNames<InkStyle::HatchLayout> kLayouts = {{InkStyle::HatchLayout::flow, "flow"},
                                                   {InkStyle::HatchLayout::aligned, "aligned"}};
const EnumNames<InkStyle::Direction> kDirections = {{InkStyle::Direction::vertical, "vertical"},
                                                    {InkStyle::Direction::horizontal, "horizontal"}};
const EnumNames<InkStyle::TextureMarks> kTextureMarks = {{InkStyle::TextureMarks::automatic, "auto"},
                                                         {InkStyle::TextureMarks::lines, "lines"},
                                                         {InkStyle::TextureMarks::dots, "dots"}};
const EnumNames<InkStyle::GlossMethod> kGloss = {{InkStyle::GlossMethod::swap, "swap"},
                                                 {InkStyle::GlossMethod::threshold, "threshold"},
                                                 {InkStyle::GlossMethod::plain, "plain"},
                                                 {InkStyle::GlossMethod::none, "none"}};
const EnumNames<InkStyle::Demarcation> kDemarcation = {{InkStyle::Demarcation::automatic, "auto"},
                                                       {InkStyle::Demarcation::always, "always"},
                                                       {InkStyle::Demarcation::never, "never"}};

using Page = PageSettings;
const EnumNames<Page::Paper> kPapers = {{Page::Paper::none, "none"},     {Page::Paper::a5, "A5"},
                                        {Page::Paper::a4, "A4"},         {Page::Paper::a3, "A3"},
                                        {Page::Paper::a2, "A2"},         {Page::Paper::letter, "letter"},
                                        {Page::Paper::legal, "legal"},   {Page::Paper::tabloid, "tabloid"},
                                        {Page::Paper::custom, "custom"}};
const EnumNames<Page::Orientation> kOrientations = {{Page::Orientation::automatic, "auto"},
                                                    {Page::Orientation::portrait, "portrait"},
                                                    {Page::Orientation::landscape, "landscape"}};
const EnumNames<PlotterSettings::Dots> kDots = {{PlotterSettings::Dots::point, "point"},
                                                {PlotterSettings::Dots::circle, "circle"}};
const EnumNames<PlotterSettings::Lift> kLifts = {{PlotterSettings::Lift::servo, "servo"}, {PlotterSettings::Lift::z, "z"}};
const EnumNames<PlotterSettings::Origin> kOrigins = {{PlotterSettings::Origin::bottom_left, "bottom-left"},
                                                     {PlotterSettings::Origin::top_left, "top-left"}};
const EnumNames<PlotterSettings::YAxis> kYAxes = {{PlotterSettings::YAxis::up, "up"}, {PlotterSettings::YAxis::down, "down"}};

/// "#rgb" or "#rrggbb".
std::string check_svg_colour(const std::string& c) {
  const bool hex = (c.size() == 4 || c.size() == 7) && c[0] == '#' &&
                   c.find_first_not_of("0123456789abcdefABCDEF", 1) == std::string::npos;
  return hex ? "" : "an SVG colour \"#rgb\" or \"#rrggbb\"";
}

/// One G-code command line for the pen: printable ASCII, no comment or line break.
std::string check_gcode_line(const std::string& c) {
  if (c.empty() || c.size() > 80) return "a G-code command of 1 to 80 characters";
  for (const char ch : c)
    if (ch < 32 || ch > 126 || ch == ';' || ch == '(' || ch == ')' || ch == '%')
      return "a G-code command (printable ASCII, no ';', '(', ')' or '%')";
  return "";
}

template <typename E>
const char* name_of(const EnumNames<E>& names, E value) {
  for (const auto& [v, name] : names)
    if (v == value) return name.c_str();
  return "?";
}

}  // namespace

const SettingsTable<InkStyle>& style_table() {
  using S = InkStyle;
  using P = PrototypeOptions;
  static const SettingsTable<S> table = [] {
    SettingsTable<S> t;
    t.enumeration("marks", &S::marks, kMarks,
        "the tone marks (§5.3): blue-noise stipples, or hatching lines (`hatch.layout`)");
    t.uint64("seed", &S::seed,
        "the marks' randomness", "the scene's `seed`");
    t.number("page.width_mm", member(&S::page, &PageSettings::width_mm), NumberRange::closed(0, 10000),
        "the drawing's width on paper; `0`: the larger side is 200 mm. The height follows the view", "mm");
    t.number("page.pen_width_mm", member(&S::page, &PageSettings::pen_width_mm), NumberRange::closed(0.01, 20),
        "the one pen: width of every stroke and diameter of every stipple", "mm");
    t.enumeration("page.paper", member(&S::page, &Page::paper), kPapers,
        "the sheet: `none`, the page is the drawing itself; a named size (portrait or landscape by "
        "`orientation`); or `custom`, `paper_width_mm` × `paper_height_mm`. On a sheet the drawing "
        "lies inside the margins, `width_mm` wide (or as large as fits, with `fit`)");
    t.number("page.paper_width_mm", member(&S::page, &Page::paper_width_mm), NumberRange::closed(0, 10000),
        "`custom` paper only: the sheet's width", "mm");
    t.number("page.paper_height_mm", member(&S::page, &Page::paper_height_mm), NumberRange::closed(0, 10000),
        "`custom` paper only: the sheet's height", "mm");
    t.enumeration("page.orientation", member(&S::page, &Page::orientation), kOrientations,
        "`auto`: a named sheet turned to the drawing's own orientation (a custom one as given)");
    t.number("page.margin_mm", member(&S::page, &Page::margin_mm), NumberRange::closed(0, 1000),
        "on a sheet: the blank border the drawing stays inside", "mm");
    t.boolean("page.fit", member(&S::page, &Page::fit),
        "on a sheet: scale the drawing to the largest size inside the margins (`width_mm` is then ignored)");
    t.boolean("page.center", member(&S::page, &Page::center),
        "on a sheet: centre the drawing; `false`: at the top-left margin");
    const std::vector<std::string>& layers = drawing_layer_ids();
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const std::string key = "pens." + layers[i];
      const auto pen = [i](auto& st) -> auto& { return st.page.pens[i]; };
      t.integer(key + ".number", [pen](auto& st) -> auto& { return pen(st).number; }, 1, 8,
          "the " + layers[i] + " layer's pen: its HPGL pen `SP n`, its SVG layer (layers of one pen share "
          "it), and a G-code pen change where the number changes");
      t.number(key + ".width_mm", [pen](auto& st) -> auto& { return pen(st).width_mm; }, NumberRange::closed(0, 20),
          "its width (SVG stroke, PNG, PDF, G-code circles); `0`: `page.pen_width_mm`. The engine places "
          "every mark by `page.pen_width_mm`", "mm");
      t.text(key + ".color", [pen](auto& st) -> auto& { return pen(st).color; }, "SVG colour", check_svg_colour,
          "its colour in the SVG, PNG and PDF");
    }
    using PS = PlotterSettings;
    t.boolean("plotter.optimize", member(&S::plotter, &PS::optimize),
        "reorder and reverse each layer's marks and join strokes whose ends meet, to cut pen-up travel "
        "(output/plot_paths.h); the marks stay the same. `--no-optimize` keeps the engine's order");
    t.number("plotter.merge_tolerance_mm", member(&S::plotter, &PS::merge_tolerance_mm), NumberRange::closed(0, 10),
        "strokes of a layer whose ends lie this close are drawn as one (vpype's `linemerge`)", "mm");
    t.enumeration("plotter.dots", member(&S::plotter, &PS::dots), kDots,
        "how a plotter draws a dot: `point`, the pen lowered and raised at the point; `circle`, a circle "
        "of the pen's diameter drawn round it (G-code and HPGL; the SVG keeps discs)");
    t.number_or_word("plotter.step_mm", member(&S::plotter, &PS::step_mm), NumberRange::closed(0, 1), "auto",
        PS::kPlotterStepAuto,
        "the plotter's step: every point of every mark is put on this grid of the sheet before any output, "
        "so that the SVG and PNG show where the plotter draws; `auto`: 0.025 mm (the HP 7475A's unit) when "
        "`--hpgl` is written, else none; `0`: none. `drawing.settings.json` records the value used", "mm");
    t.number("plotter.pen_down_speed_mm_s", member(&S::plotter, &PS::pen_down_speed_mm_s), NumberRange{0, 10000, true, false},
        "the plot-time model: drawing speed (AxiDraw's default, 25% of its 380 mm/s)", "mm/s");
    t.number("plotter.pen_up_speed_mm_s", member(&S::plotter, &PS::pen_up_speed_mm_s), NumberRange{0, 10000, true, false},
        "travel speed with the pen up (AxiDraw's 75%)", "mm/s");
    t.number("plotter.acceleration_mm_s2", member(&S::plotter, &PS::acceleration_mm_s2), NumberRange{0, 1e6, true, false},
        "every move accelerates and brakes at this (a trapezoidal profile)", "mm/s²");
    t.number("plotter.pen_lift_s", member(&S::plotter, &PS::pen_lift_s), NumberRange::closed(0, 60),
        "the time of one pen lift, raising and lowering together", "s");
    t.enumeration("plotter.gcode.lift", member(&S::plotter, &PS::gcode_lift), kLifts,
        "how G-code moves the pen: `servo`, the `pen_up` and `pen_down` commands; `z`, a Z move");
    t.text("plotter.gcode.pen_up", member(&S::plotter, &PS::gcode_pen_up), "G-code line", check_gcode_line,
        "`servo`: the command that raises the pen");
    t.text("plotter.gcode.pen_down", member(&S::plotter, &PS::gcode_pen_down), "G-code line", check_gcode_line,
        "`servo`: the command that lowers the pen");
    t.number("plotter.gcode.z_up_mm", member(&S::plotter, &PS::gcode_z_up_mm), NumberRange::closed(-1000, 1000),
        "`z`: the pen's height when raised", "mm");
    t.number("plotter.gcode.z_down_mm", member(&S::plotter, &PS::gcode_z_down_mm), NumberRange::closed(-1000, 1000),
        "`z`: its height when drawing", "mm");
    t.number("plotter.gcode.dwell_s", member(&S::plotter, &PS::gcode_dwell_s), NumberRange::closed(0, 10),
        "a `G4` pause after each raise and lower, for a servo to settle; `0`: none", "s");
    t.enumeration("plotter.gcode.origin", member(&S::plotter, &PS::gcode_origin), kOrigins,
        "the sheet's corner at the machine's (0, 0)");
    t.enumeration("plotter.gcode.y_axis", member(&S::plotter, &PS::gcode_y_axis), kYAxes,
        "the direction of the machine's +y on the sheet");
    t.enumeration("hatch.layout", &S::hatch_layout, kLayouts,
        "`flow`: long lines along a direction field that follows the material's dominant orientation "
        "(carried on the surface through uv) or, without one, the form and the shading, evenly "
        "spaced, in up to three crossing families for dark tones (ARCHITECTURE, stage 4, \"Flow "
        "hatching\"). `aligned`: the paper's Fig. 12, every line vertical or horizontal, translated "
        "copies of a prototype chain (byte-identical to the drawings before `flow` existed, for the "
        "same seed)");
    t.enumeration("hatch.direction", &S::hatch_direction, kDirections,
        "`aligned` only: how every tone line is aligned");
    t.number("hatch.spacing_fraction", &S::hatch_spacing_fraction, NumberRange{0, 1, true, false},
        "`aligned` only: f in ω_dist = f × R × τ(tone), the least distance between tone lines; τ is "
        "the tone normalised by the pen (ARCHITECTURE, stage 4), so that the lines' ink reproduces "
        "the tone");
    t.integer("hatch.families", &S::hatch_families, 1, 3,
        "`flow` only: how many crossing families may be laid. One family stops getting denser at "
        "lines 2.5 pens apart (coverage 0.4); the second then starts, then the third; past all three "
        "the first darkens on towards black. With 1 the one family darkens to black alone");
    t.number("hatch.cross_angle_deg", &S::hatch_cross_angle_deg, NumberRange::closed(20, 90),
        "`flow` only: the second family's angle to the first (counter-clockwise as displayed); the "
        "third halves the wider angle the two leave (125° for 70°)", "degrees");
    t.number("hatch.taper_mm", &S::hatch_taper_mm, NumberRange::closed(0, 100),
        "`flow` only: a line's end inside the object (not at its edge) breaks over this length into "
        "dashes whose gaps grow towards the tip, as a pen lifting off; `0`: ends are plain", "mm");
    t.number("hatch.stagger", &S::hatch_stagger, NumberRange::unit(),
        "`flow` only: the spread of the lines' priorities. Where a family fades out (into paper "
        "white, or into the family before it) its lines are laid at its fade spacing (12 pens for the "
        "first family, 8 for the others) and each is drawn only where the family's coverage exceeds "
        "its priority × the fade coverage: with `1` the ends spread over the whole fade, with `0` "
        "they all lie on one tone");
    t.boolean("texture.enabled", &S::texture,
        "draw the texture marks of §5.2 (needs feature lines: a normal or diffuse map)");
    t.enumeration("texture.marks", &S::texture_marks, kTextureMarks,
        "texture marks as strokes (`auto`) or as dots along the lines");
    t.number_or_word("texture.scale", &S::texture_scale, NumberRange{0, 1000, true, false}, "auto", 0,
        "drawing pixels per material-texture pixel; `auto`: measured from the view's uv where the "
        "surface faces the camera");
    t.number("texture.warp_fraction", &S::warp_fraction, NumberRange::closed(0, 100),
        "ω_warp / R for the warp α = ω_warp (|nz|(1 − |nz|))² (the paper's \"2.5\", read as 0.25 R: "
        "see ARCHITECTURE)");
    t.number("texture.prototype.length_fraction", member(&S::prototype, &P::length_fraction), NumberRange::closed(0, 1),
        "ω_length / R (§5.1)");
    t.number("texture.prototype.angle_tolerance_rad", member(&S::prototype, &P::angle_tolerance_rad), NumberRange{0, kPi / 2, true, false},
        "ω_angle (§5.1); the default is 0.01π", "radians");
    t.number("texture.prototype.turn_window_px", member(&S::prototype, &P::turn_window_px), NumberRange{0, 1000, true, false},
        "drawing pixels over which a line's turning is summed when splitting it (at most ω_length / "
        "4, with the sampling step shrunk alongside, so small drawings split lines as large ones do)", "drawing px");
    t.number("texture.prototype.split_turn_rad", member(&S::prototype, &P::split_turn_rad), NumberRange{0, kPi, true, false},
        "turning within the window that counts as a corner", "radians");
    t.number("texture.prototype.straight_turn_rad", member(&S::prototype, &P::straight_turn_rad), NumberRange{0, kPi, true, false},
        "turning within the window below which a run is straight", "radians");
    t.number("texture.prototype.min_straightness", member(&S::prototype, &P::min_straightness), NumberRange::unit(),
        "chord / length of a kept oriented segment");
    t.integer("texture.prototype.fallback_count", member(&S::prototype, &P::fallback_count), 0, 100000,
        "when no segment matches a dominant orientation, this many best-aligned long ones are kept");
    t.enumeration("gloss.method", &S::gloss, kGloss,
        "`swap`: the paper's gloss-preserving placement; `threshold`: marks removed where the "
        "textured highlight exceeds the threshold; `plain`: standard stippling of the full textured "
        "tone (the paper's Fig. 10d); `none`: no highlight");
    t.number("gloss.highlight_threshold", &S::highlight_threshold, NumberRange::non_negative(),
        "a mark is a highlight mark where the untextured highlight's **local contrast** exceeds this: "
        "K = min(L − B, S), S the untextured specular, L = diffuse tone + S (exposed luminance, as "
        "the tone), B the median of L over a window of 0.12 × the view's size round the mark (over "
        "the surrounding surface alone inside an island of specular; docs/ARCHITECTURE.md stage 5). "
        "It sets the size of the drawn highlights: nothing below it is highlight, a faint highlight "
        "shows its bright core, a strong one most of its extent. Where the specular stands out, the "
        "rest of it is drawn as tone (the target is tone − K)");
    t.number("gloss.highlight_softness", &S::highlight_softness, NumberRange::unit(),
        "each mark's own threshold is spread uniformly over 1 … (1 + this) × `highlight_threshold`, "
        "so a highlight's edge is a band where marks thin out: wide for a broad lobe (soft "
        "highlight), narrow for a sharp one (crisp); 0 gives hard-edged highlights");
    t.number("gloss.p_sharp", &S::p_sharp, NumberRange::non_negative(),
        "highlights are demarcated when the specular sharpness exceeds this (Phong n ≈ 500 on a flat "
        "surface), along the contrast's iso-line at 1 + softness/2 × the threshold (the hole's "
        "visible edge)");
    t.enumeration("gloss.demarcation", &S::demarcation, kDemarcation,
        "`auto`: above `p_sharp`; with `auto` and `always`, a **small highlight** on a light tone is "
        "outlined at any sharpness (below)");
    t.number("combine.texture_gap", &S::texture_gap, NumberRange::closed(0, 10),
        "§5.4: tone marks keep pen + texture_gap × (their own spacing at that tone, at most 8 pens) "
        "from texture marks");
    t.boolean("contour.enabled", &S::contour,
        "draw the object's outline");
    t.boolean("contour.material_boundaries", &S::material_boundaries,
        "with the outline, a line between the parts of a model of several materials");
    t.integer("sketchy.strokes", &S::sketchy_strokes, 1, 20,
        "strokes per contour or demarcation curve");
    t.number("sketchy.jitter_mm", &S::sketchy_jitter_mm, NumberRange::closed(0, 100),
        "sideways wobble of each stroke", "mm");
    t.number("sketchy.wobble_mm", &S::sketchy_wobble_mm, NumberRange{0, 10000, true, false},
        "wavelength of that wobble", "mm");
    t.number("sketchy.overshoot_mm", &S::sketchy_overshoot_mm, NumberRange::closed(0, 1000),
        "ends over- or undershoot by up to this", "mm");
    t.number("sketchy.max_stroke_mm", &S::sketchy_max_stroke_mm, NumberRange{0, 100000, true, false},
        "long curves are drawn as overlapping strokes of at most this", "mm");
    return t;
  }();
  return table;
}

const char* to_string(InkStyle::Marks m) { return name_of(kMarks, m); }
const char* to_string(InkStyle::Direction d) { return name_of(kDirections, d); }
const char* to_string(InkStyle::HatchLayout l) { return name_of(kLayouts, l); }

InkStyle parse_style(const nlohmann::json& style, const std::string& file, const std::string& path, std::uint64_t seed) {
  InkStyle s;
  s.seed = seed;  // unless the style gives its own
  style_table().read(style, file, path, s);
  // What one key alone cannot say.
  const auto at = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (s.page.paper == PageSettings::Paper::custom && !(s.page.paper_width_mm > 0 && s.page.paper_height_mm > 0))
    throw InputError(file, at("page.paper"), "custom paper with page.paper_width_mm and page.paper_height_mm above 0");
  if (s.plotter.gcode_lift == PlotterSettings::Lift::z && !(s.plotter.gcode_z_up_mm > s.plotter.gcode_z_down_mm))
    throw InputError(file, at("plotter.gcode.z_up_mm"), "a raised height above plotter.gcode.z_down_mm");
  return s;
}

nlohmann::json style_to_json(const InkStyle& s) { return style_table().write(s); }

DrawSettings parse_draw_settings(const nlohmann::json& root, const std::string& file) {
  constexpr int kMinSide = 16, kMaxSide = 8192;  // as render's --resolution and tone's --width-px
  const JsonNode n(root, file, "");
  n.require_object();
  DrawSettings out;
  if (const std::optional<JsonNode> style = n.get("style")) {
    style->require_object();
    parse_style(style->raw(), file, "style", 1);
    out.style = style->raw();
  }
  if (const std::optional<JsonNode> res = n.get("resolution")) {
    if (!res->raw().is_array() || res->size() != 2) res->fail("expected [width, height], got " + describe_json(res->raw()));
    out.resolution = std::pair{res->element(0).as_int(kMinSide, kMaxSide), res->element(1).as_int(kMinSide, kMaxSide)};
  }
  if (const std::optional<JsonNode> w = n.get("width_px"); w && !w->raw().is_null()) out.width_px = w->as_int(kMinSide, kMaxSide);
  return out;
}

}  // namespace inkmat

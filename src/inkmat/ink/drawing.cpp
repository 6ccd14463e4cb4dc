// The drawing on paper (drawing.h): sheet sizes and where the drawing lies on the sheet.
#include <inkmat/ink/drawing.h>

#include <cmath>
#include <cstdio>

#include <inkmat/core/error.h>

namespace inkmat {

std::pair<double, double> paper_size_mm(const PageSettings& page) {
  using P = PageSettings::Paper;
  switch (page.paper) {
    case P::none: return {0, 0};
    case P::a5: return {148, 210};
    case P::a4: return {210, 297};
    case P::a3: return {297, 420};
    case P::a2: return {420, 594};
    case P::letter: return {215.9, 279.4};
    case P::legal: return {215.9, 355.6};
    case P::tabloid: return {279.4, 431.8};
    case P::custom: return {page.paper_width_mm, page.paper_height_mm};
  }
  return {0, 0};
}

PageLayout page_layout(int width, int height, const PageSettings& page) {
  const int w = std::max(1, width), h = std::max(1, height);
  const int side = std::max(w, h);
  PageLayout layout;
  if (page.paper == PageSettings::Paper::none) {
    const double width_mm = page.width_mm > 0 ? page.width_mm : 200.0 * w / side;
    layout.mm_per_px = width_mm / w;
    layout.sheet_width_mm = width_mm;
    layout.sheet_height_mm = h * layout.mm_per_px;
    return layout;
  }
  auto [sheet_w, sheet_h] = paper_size_mm(page);
  // Named sizes turn to the drawing's own orientation unless told; a custom sheet is taken as
  // given unless told.
  using O = PageSettings::Orientation;
  O orientation = page.orientation;
  if (orientation == O::automatic && page.paper != PageSettings::Paper::custom) orientation = w > h ? O::landscape : O::portrait;
  if ((orientation == O::landscape && sheet_w < sheet_h) || (orientation == O::portrait && sheet_w > sheet_h))
    std::swap(sheet_w, sheet_h);
  layout.sheet_width_mm = sheet_w;
  layout.sheet_height_mm = sheet_h;
  const double room_w = sheet_w - 2 * page.margin_mm, room_h = sheet_h - 2 * page.margin_mm;
  if (!(room_w > 0 && room_h > 0)) {
    char got[128];
    std::snprintf(got, sizeof got, "margins that leave room on the %.1f x %.1f mm sheet, got %g mm", sheet_w, sheet_h,
                  page.margin_mm);
    throw InputError("", "style.page.margin_mm", got);
  }
  if (page.fit) {
    layout.mm_per_px = std::min(room_w / w, room_h / h);
  } else {
    const double width_mm = page.width_mm > 0 ? page.width_mm : 200.0 * w / side;
    layout.mm_per_px = width_mm / w;
    const double drawn_w = w * layout.mm_per_px, drawn_h = h * layout.mm_per_px;
    if (drawn_w > room_w + 1e-9 || drawn_h > room_h + 1e-9) {
      char got[200];
      std::snprintf(got, sizeof got,
                    "a drawing that fits inside the margins (%.1f x %.1f mm), got %.1f x %.1f mm: lower the width "
                    "or set style.page.fit",
                    room_w, room_h, drawn_w, drawn_h);
      throw InputError("", "style.page.width_mm", got);
    }
  }
  const double drawn_w = w * layout.mm_per_px, drawn_h = h * layout.mm_per_px;
  layout.offset_x_mm = page.center ? 0.5 * (sheet_w - drawn_w) : page.margin_mm;
  layout.offset_y_mm = page.center ? 0.5 * (sheet_h - drawn_h) : page.margin_mm;
  return layout;
}

const Pen& layer_pen(const PageSettings& page, const std::string& layer_id) {
  const std::vector<std::string>& ids = drawing_layer_ids();
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == layer_id) return page.pens[i];
  return page.pens[0];
}

}  // namespace inkmat

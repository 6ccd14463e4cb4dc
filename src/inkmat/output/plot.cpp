// Pen-plotter output (plot.h): the plan in sheet millimetres, its report, G-code and HPGL.
#include <inkmat/output/plot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <inkmat/core/error.h>
#include <inkmat/output/fixed_number.h>
#include <inkmat/output/plot_paths.h>

namespace inkmat {

namespace {

bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }


/// A circle of `radius` round `c` as a closed path (first point repeated), fine enough that
/// the chord error stays under 1% of the radius.
std::vector<Vec2> circle_path(const Vec2& c, double radius) {
  const int n = std::clamp(static_cast<int>(std::ceil(kPi / std::acos(0.99))), 8, 64);
  std::vector<Vec2> path;
  path.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * kPi * (k % n) / n;
    path.push_back({c.x + radius * std::cos(a), c.y + radius * std::sin(a)});
  }
  return path;
}

}  // namespace

Drawing plot_order(const Drawing& d, const PageSettings& page, const PlotterSettings& plotter) {
  if (!plotter.optimize) return d;
  const PageLayout L = page_layout(d.width, d.height, page);
  PathOptimizeOptions o;
  o.merge_tolerance_px = plotter.merge_tolerance_mm / L.mm_per_px;
  o.start = {-L.offset_x_mm / L.mm_per_px, -L.offset_y_mm / L.mm_per_px};  // the sheet's corner, in drawing pixels
  return optimize_paths(d, o);
}

PlotPlan plan_plot(const Drawing& d, const PageSettings& page, const PlotterSettings& plotter) {
  PlotPlan plan;
  plan.layout = page_layout(d.width, d.height, page);
  const PageLayout& L = plan.layout;
  for (const DrawingLayer& layer : d.layers) {
    PlotLayer out;
    out.id = layer.id;
    out.pen = layer_pen(page, layer.id);
    out.pen.width_mm = layer_pen_width_mm(page, layer.id);
    for (const Polyline& s : layer.strokes) {
      std::vector<Vec2> path;
      path.reserve(s.points.size() + 1);
      for (const Vec2& p : s.points)
        if (finite(p)) path.push_back(L.to_sheet(p));
      if (path.empty()) continue;
      if (s.closed && path.size() > 1) path.push_back(path.front());
      out.paths.push_back(std::move(path));
    }
    const double dot_radius = 0.5 * page.pen_width_mm;
    for (const Vec2& p : layer.dots) {
      if (!finite(p)) continue;
      if (plotter.dots == PlotterSettings::Dots::circle) out.paths.push_back(circle_path(L.to_sheet(p), dot_radius));
      else out.paths.push_back({L.to_sheet(p)});
    }
    plan.layers.push_back(std::move(out));
  }
  return plan;
}

PlotMotion& PlotMotion::operator+=(const PlotMotion& o) {
  pen_down_mm += o.pen_down_mm;
  pen_up_mm += o.pen_up_mm;
  lifts += o.lifts;
  seconds += o.seconds;
  return *this;
}

double move_seconds(double length_mm, double speed_mm_s, double acceleration_mm_s2) {
  if (!(length_mm > 0)) return 0;
  // Accelerating to v takes v/a seconds over v²/2a; a move shorter than v²/a never reaches v.
  const double ramp_mm = speed_mm_s * speed_mm_s / acceleration_mm_s2;
  if (length_mm >= ramp_mm) return length_mm / speed_mm_s + speed_mm_s / acceleration_mm_s2;
  return 2 * std::sqrt(length_mm / acceleration_mm_s2);
}

PlotReport plot_report(const PlotPlan& plan, const PlotterSettings& plotter) {
  PlotReport report;
  Vec2 pen{0, 0};
  for (const PlotLayer& layer : plan.layers) {
    PlotMotion m;
    for (const std::vector<Vec2>& path : layer.paths) {
      const double up = length(path.front() - pen);
      double down = 0;
      for (std::size_t i = 1; i < path.size(); ++i) down += length(path[i] - path[i - 1]);
      m.pen_up_mm += up;
      m.pen_down_mm += down;
      m.lifts += 1;
      m.seconds += move_seconds(up, plotter.pen_up_speed_mm_s, plotter.acceleration_mm_s2) +
                   move_seconds(down, plotter.pen_down_speed_mm_s, plotter.acceleration_mm_s2) + plotter.pen_lift_s;
      pen = path.back();
    }
    report.total += m;
    report.layers.emplace_back(layer.id, m);
  }
  return report;
}

double resolved_plotter_step_mm(const PlotterSettings& plotter, bool writes_hpgl) {
  if (plotter.step_mm != PlotterSettings::kPlotterStepAuto) return plotter.step_mm;
  return writes_hpgl ? 1 / kHpglUnitsPerMm : 0;
}

void snap_to_plotter_step(Drawing& d, const PageSettings& page, double step_mm) {
  if (!(step_mm > 0)) return;
  const PageLayout L = page_layout(d.width, d.height, page);
  const double h = L.sheet_height_mm;
  // Through sheet millimetres and back; HPGL's y runs up from the bottom edge, so y is rounded
  // as a height above it. A point that is not finite is left as it is (plan_plot skips it).
  const auto snap = [&](Vec2& p) {
    if (!finite(p)) return;
    const Vec2 mm = L.to_sheet(p);
    p = L.to_drawing({std::round(mm.x / step_mm) * step_mm, h - std::round((h - mm.y) / step_mm) * step_mm});
  };
  for (DrawingLayer& layer : d.layers) {
    for (Polyline& stroke : layer.strokes)
      for (Vec2& p : stroke.points) snap(p);
    for (Vec2& p : layer.dots) snap(p);
  }
}

PlotReport reorder_for_plotting(Drawing& d, const PageSettings& page, const PlotterSettings& plotter) {
  snap_to_plotter_step(d, page, resolved_plotter_step_mm(plotter, false));
  PlotReport engine_order = plot_report(plan_plot(d, page, plotter), plotter);
  if (plotter.optimize) d = plot_order(d, page, plotter);
  return engine_order;
}

namespace {
nlohmann::json motion_json(const PlotMotion& m) {
  const auto r3 = [](double v) { return std::round(v * 1000) / 1000; };
  return {{"pen_down_mm", r3(m.pen_down_mm)}, {"pen_up_mm", r3(m.pen_up_mm)}, {"lifts", m.lifts}, {"seconds", r3(m.seconds)}};
}
}  // namespace

nlohmann::json plot_report_json(const PlotReport& report) {
  nlohmann::json layers = nlohmann::json::object();
  for (const auto& [id, m] : report.layers) layers[id] = motion_json(m);
  return {{"layers", layers}, {"total", motion_json(report.total)}};
}

std::string plot_report_line(const PlotMotion& m) {
  const long long s = std::llround(m.seconds);
  char time[48];
  if (s >= 3600) std::snprintf(time, sizeof time, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  else std::snprintf(time, sizeof time, "%lld min %02lld s", s / 60, s % 60);
  char line[160];
  std::snprintf(line, sizeof line, "pen-down %.0f mm, pen-up %.0f mm, %lld lifts, %s", m.pen_down_mm, m.pen_up_mm, m.lifts, time);
  return line;
}

std::string plan_to_gcode(const PlotPlan& plan, const PlotterSettings& plotter, const std::vector<std::size_t>& layer_indices) {
  std::vector<std::size_t> chosen = layer_indices;
  if (chosen.empty())
    for (std::size_t i = 0; i < plan.layers.size(); ++i) chosen.push_back(i);
  PlotPlan part;  // the layers of this file, for its header's report
  part.layout = plan.layout;
  for (std::size_t i : chosen) part.layers.push_back(plan.layers.at(i));
  const PlotReport report = plot_report(part, plotter);
  const double sheet_h = plan.layout.sheet_height_mm;

  std::string out;
  out.reserve(1 << 20);
  const auto xy = [&](const Vec2& p) {
    // Sheet y (down from the top) to the machine's: from the chosen corner, along the chosen axis.
    const double from_top = p.y;
    const double up_from_origin = plotter.gcode_origin == PlotterSettings::Origin::bottom_left ? sheet_h - from_top : -from_top;
    const double y = plotter.gcode_y_axis == PlotterSettings::YAxis::up ? up_from_origin : -up_from_origin;
    std::string s = "X";
    append_fixed_number(s, p.x);
    s += " Y";
    append_fixed_number(s, y);
    return s;
  };
  const std::string down_feed = " F" + fixed_number(plotter.pen_down_speed_mm_s * 60);
  const std::string dwell = plotter.gcode_dwell_s > 0 ? "G4 P" + fixed_number(plotter.gcode_dwell_s) + "\n" : "";
  const bool z = plotter.gcode_lift == PlotterSettings::Lift::z;
  const std::string pen_up = (z ? "G0 Z" + fixed_number(plotter.gcode_z_up_mm) : plotter.gcode_pen_up) + "\n" + dwell;
  const std::string pen_down =
      (z ? "G1 Z" + fixed_number(plotter.gcode_z_down_mm) + " F" + fixed_number(plotter.pen_down_speed_mm_s * 60) : plotter.gcode_pen_down) +
      "\n" + dwell;

  out += "; inkmat G-code (GRBL): millimetres, absolute coordinates\n";
  out += "; sheet " + fixed_number(plan.layout.sheet_width_mm) + " x " + fixed_number(sheet_h) + " mm, origin " +
         (plotter.gcode_origin == PlotterSettings::Origin::bottom_left ? "bottom-left" : "top-left") + ", y " +
         (plotter.gcode_y_axis == PlotterSettings::YAxis::up ? "up" : "down") + "\n";
  for (const PlotLayer& layer : part.layers)
    out += "; layer " + layer.id + ": pen " + std::to_string(layer.pen.number) + ", " + fixed_number(layer.pen.width_mm) + " mm, " +
           layer.pen.color + "\n";
  for (const auto& [id, m] : report.layers) out += "; " + id + ": " + plot_report_line(m) + "\n";
  out += "; total: " + plot_report_line(report.total) + "\n";
  out += "G21\nG90\n" + pen_up;
  int current_pen = -1;
  for (const PlotLayer& layer : part.layers) {
    if (layer.paths.empty()) continue;
    if (current_pen >= 0 && layer.pen.number != current_pen) {
      out += "G0 " + xy({0, 0}) + "\n";
      out += "; change to pen " + std::to_string(layer.pen.number) + " (" + layer.id + ", " + fixed_number(layer.pen.width_mm) +
             " mm, " + layer.pen.color + "), then resume\nM0\n";
    }
    current_pen = layer.pen.number;
    out += "; layer " + layer.id + "\n";
    for (const std::vector<Vec2>& path : layer.paths) {
      out += "G0 " + xy(path.front()) + "\n";
      out += pen_down;
      for (std::size_t i = 1; i < path.size(); ++i) {
        out += "G1 " + xy(path[i]);
        if (i == 1) out += down_feed;  // modal: once per path
        out += '\n';
      }
      out += pen_up;
    }
  }
  out += "G0 " + xy({0, 0}) + "\n";
  return out;
}

std::string plan_to_hpgl(const PlotPlan& plan) {
  const double sheet_h = plan.layout.sheet_height_mm;
  const auto xy = [&](const Vec2& p) {
    return std::to_string(std::llround(p.x * kHpglUnitsPerMm)) + "," + std::to_string(std::llround((sheet_h - p.y) * kHpglUnitsPerMm));
  };
  std::string out = "IN;\n";
  for (const PlotLayer& layer : plan.layers) {
    if (layer.paths.empty()) continue;
    out += "SP" + std::to_string(layer.pen.number) + ";\n";
    for (const std::vector<Vec2>& path : layer.paths) {
      out += "PU" + xy(path.front()) + ";PD";
      if (path.size() == 1) out += xy(path.front());  // a dot: lowered where it stands
      for (std::size_t i = 1; i < path.size(); ++i) {
        if (i > 1) out += ',';
        out += xy(path[i]);
      }
      out += ";\n";
    }
  }
  out += "PU0,0;SP0;\n";
  return out;
}


}  // namespace inkmat

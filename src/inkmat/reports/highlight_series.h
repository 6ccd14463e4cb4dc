#pragma once
// The highlight series of issue 17 (docs/BENCHMARKS.md "Highlights"): a sphere of Ngan lobes
// under one sun and a dim studio, each drawn through the whole pipeline and its drawn
// highlights matched against its photoreal image's (ink/highlight_quality.h).
//
//   input:  the lobe (n, rho_s), the diffuse albedo, the view size, the style's marks
//   output: per case, the match (recall, precision, hole and demarcated areas) and the counts
#include <string>
#include <vector>

#include <inkmat/reports/highlight_quality.h>
#include <inkmat/ink/style.h>

namespace inkmat {

struct HighlightCase {
  double n = 300, rho_s = 0.1, rho_d = 0.5;
  bool lambertian = false;  // no lobe at all (rho_s and n ignored)
};

/// A dim room's light probe with four small windows of different size and brightness, as a
/// lat-long OpenEXR file (256 x 128): room 0.1 above the horizon and 0.05 below; windows
/// (longitude, elevation, width x height in degrees, radiance) at (-35, 30, 7 x 10, 4),
/// (25, 38, 5 x 7, 2.5), (42, 8, 6 x 4, 1.5), (-12, -4, 4 x 4, 1). Their reflections are the
/// photoreal highlights besides the sun's, bright ones and faint ones.
void write_window_probe(const std::string& path);

/// The scene JSON of one case: an orthographic unit sphere, the lobe, a sun from the upper
/// left (irradiance 3), the probe at `probe_file` (write_window_probe; "" for the built-in
/// studio) at intensity 0.3, a fixed exposure of 1.4 (so that a stronger lobe is brighter).
std::string highlight_case_scene(const HighlightCase& c, int size, const std::string& probe_file);

struct HighlightCaseResult {
  HighlightCase c;
  HighlightMatch match;
  double photoreal_brightest_excess = 0;  // the brightest spot's excess over its median
  int highlight_marks = 0;
  bool demarcation = false;
};

/// Renders, analyses and draws the case with `style` (its marks and layout), and measures it:
/// photoreal highlights by a 61 px median and regions of 20 px at 512² (both scaled with the
/// view), counted where the photoreal's own specular adds the excess; drawn holes within 8 pens
/// of their removed mark; demarcation closed by half a pen; matched within 4 px.
/// With `figure_png`, also writes a picture: the photoreal image, the drawing, and the match
/// (photoreal highlights red, drawn highlight green, both yellow).
HighlightCaseResult run_highlight_case(const HighlightCase& c, int size, const std::string& probe_file,
                                       const InkStyle& style, const std::string& figure_png = "");

/// The same for a scene given as JSON text (a built-in preset under the default sky, say).
HighlightCaseResult run_highlight_scene(const std::string& scene_json, const InkStyle& style,
                                        const std::string& figure_png = "");

/// The series of the issue: n = 300, 600, 1000, 2000, 3000 at rho_s 0.1, and rho_s = 0.03, 0.06,
/// 0.12, 0.25 at n = 300.
std::vector<HighlightCase> highlight_series();

}  // namespace inkmat

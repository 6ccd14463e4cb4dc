// The gallery's HTML pages (gallery_pages.h).
#include <inkmat/reports/gallery_pages.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <inkmat/core/image_io.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/vec.h>
#include <inkmat/material/presets.h>

namespace inkmat {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double v, const char* format = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

const char* kStyle = R"(
body { font: 15px/1.45 "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 0 auto; max-width: 1500px; padding: 0 24px 48px; color: #222; }
header { border-bottom: 1px solid #ccc; margin-bottom: 18px; }
nav a { margin-right: 14px; }
h1 { font-weight: 600; margin: 18px 0 4px; } h2 { font-weight: 600; margin-top: 28px; }
table.materials { border-collapse: collapse; width: 100%; }
table.materials td, table.materials th { border-top: 1px solid #ddd; padding: 8px 6px; vertical-align: top; text-align: left; }
table.materials th { font-weight: 600; font-size: 13px; color: #555; }
img { display: block; background: #fff; }
.thumb img { width: 180px; height: auto; }
.small img { width: 120px; height: auto; }
.name a { font-weight: 600; font-size: 16px; }
.class { color: #777; font-size: 13px; text-transform: uppercase; letter-spacing: 0.05em; }
.desc { color: #444; font-size: 13px; max-width: 220px; }
dl.params { display: grid; grid-template-columns: auto auto; gap: 1px 10px; margin: 0; font-size: 13px; }
dl.params dt { color: #666; } dl.params dd { margin: 0; font-variant-numeric: tabular-nums; }
.grid { display: flex; flex-wrap: wrap; gap: 18px; }
figure { margin: 0; } figcaption { font-size: 13px; color: #444; margin-top: 4px; max-width: 360px; }
.pair { display: flex; gap: 6px; }
.pair img, .grid img { width: 240px; height: auto; }
.large img { width: 420px; }
table.strip td { vertical-align: top; font-size: 13px; padding: 4px; } table.strip img { width: 220px; height: auto; }
pre { background: #f6f6f6; padding: 10px; overflow-x: auto; font-size: 12px; }
.notice { background: #fee; border: 1px solid #c66; padding: 8px; }
.muted { color: #777; font-size: 13px; }
.contents a { margin-right: 6px; } .contents .class { margin-left: 4px; }
)";

const char* kImageCheck = R"(<script>
// Marks how many images loaded, for the reader and for the gallery's browser test.
window.addEventListener('load', function () {
  var images = document.images, broken = [];
  for (var i = 0; i < images.length; ++i)
    if (!images[i].complete || images[i].naturalWidth === 0) broken.push(images[i].getAttribute('src'));
  document.body.setAttribute('data-images-loaded', String(images.length - broken.length));
  document.body.setAttribute('data-images-broken', String(broken.length));
  if (broken.length) {
    var n = document.getElementById('broken');
    n.textContent = broken.length + ' image(s) did not load: ' + broken.join(', ');
    n.hidden = false;
  }
});
</script>)";

std::string page(const std::string& title, const std::string& body) {
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escape(title)
    << " — inkmat gallery</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<header>\n<h1>" << escape(title)
    << "</h1>\n<nav><a href=\"index.html\">All materials</a><a href=\"fig01.html\">Fig. 1 — a set of materials</a>"
    << "<a href=\"fig11.html\">Fig. 11 — illumination</a><a href=\"fig13.html\">Fig. 13 — rising gloss</a>"
    << "<a href=\"fig14.html\">Fig. 14 — photoreal and drawing</a><a href=\"fig15.html\">Fig. 15 — shape on meshes</a></nav>\n"
    << "<p id=\"broken\" class=\"notice\" hidden></p>\n</header>\n"
    << body << "\n" << kImageCheck << "\n</body>\n</html>\n";
  return s.str();
}

std::string render_file(const GalleryRender& r, const std::string& file) { return "renders/" + r.job.id + "/" + file; }

/// An image linked to itself (or to `link`), with an alt text.
std::string image(const std::string& src, const std::string& alt, const std::string& link = "") {
  return "<a href=\"" + escape(link.empty() ? src : link) + "\"><img src=\"" + escape(src) + "\" alt=\"" + escape(alt) + "\"></a>";
}

std::string material_class(const std::string& name) {
  const MaterialPreset* p = find_material_preset(name);
  return p ? p->material_class : "";
}
std::string material_description(const std::string& name) {
  const MaterialPreset* p = find_material_preset(name);
  return p ? p->description : "";
}

/// The parameters of §4 and the mark counts of §5 as a definition list.
std::string parameter_list(const json& p) {
  std::ostringstream s;
  s << "<dl class=\"params\">";
  const auto row = [&](const std::string& k, const std::string& v) { s << "<dt>" << escape(k) << "</dt><dd>" << escape(v) << "</dd>"; };
  row("specular contrast", number(p.at("specular_contrast").get<double>(), "%.4f"));
  row("specular sharpness", number(p.at("specular_sharpness").get<double>(), "%.1f"));
  row("roughness", p.at("roughness_px").is_null() ? std::string("none (flat)") : number(p.at("roughness_px").get<double>(), "%.2f") + " px");
  std::string orientations;
  for (const json& o : p.at("dominant_orientations_rad"))
    orientations += (orientations.empty() ? "" : ", ") + number(o.get<double>() * 180 / kPi, "%.0f") + "°";
  row("orientations", orientations.empty() ? "none" : orientations);
  row("feature lines", std::to_string(p.at("feature_lines").size()));
  for (const char* style : {"stipple", "hatch"}) {
    if (!p.contains(style)) continue;
    const json& st = p.at(style);
    row(std::string(style) + " marks", std::to_string(st.at("tone_marks").get<int>()) + " tone, " +
                                           std::to_string(st.at("texture_marks").get<int>()) + " texture (" +
                                           number(100 * st.at("texture_coverage").get<double>(), "%.0f") + "% ink)");
    if (std::string(style) == "stipple")
      row("highlight", std::to_string(st.at("highlight_marks").get<int>()) + " removed, " + std::to_string(st.at("swaps").get<int>()) +
                           " swapped" + (st.at("demarcation").get<bool>() ? ", demarcated" : ""));
  }
  row("render time", number(p.at("seconds").get<double>(), "%.2f") + " s");
  s << "</dl>";
  return s.str();
}

std::string figure_caption(const std::string& file) {
  static const std::map<std::string, std::string> captions = {
      {"fig4_tone_specular.png", "Fig. 4: tone, textured and untextured specular maps (§4.1)"},
      {"fig6_sh_band_energy.png", "Fig. 6: SH band energy of the normals before and after the lobe, the 99% cutoff (§4.2)"},
      {"fig7_orientations.png", "Fig. 7 (top): intensity, orientation image and histogram with its peaks (§4.3)"},
      {"fig7_roughness.png", "Fig. 7 (bottom): the gradient spectrum, omega_max and the roughness (§4.3)"},
      {"fig8_feature_lines.png", "Fig. 8: feature lines over the material's intensity (§4.3)"},
      {"tone.png", "tone map"},
      {"specular_textured.png", "specular map, textured"},
      {"specular_untextured.png", "specular map, untextured"}};
  const auto it = captions.find(file);
  return it == captions.end() ? file : it->second;
}

const GalleryRender* find_render(const std::vector<GalleryRender>& renders, const std::string& id) {
  for (const GalleryRender& r : renders)
    if (r.job.id == id) return &r;
  return nullptr;
}

std::string index_page(const std::vector<GalleryRender>& renders, const GalleryOptions& o, const GalleryReport& report) {
  std::ostringstream b;
  int materials = 0;
  for (const GalleryRender& r : renders) materials += r.job.group == "material";
  b << "<p>Every built-in material (<code>inkmat materials</code>) on the default scene's sphere under the built-in sky, "
    << o.resolution << "×" << o.resolution << " pixels: the photoreal render, the stipple and the hatch drawing, the "
    << "abstraction's maps, and the parameters measured from the material (paper §4) with the marks the engine drew (§5). "
    << "Click a name for all of a material's pictures and the scene that re-renders it.</p>\n"
    << "<p class=\"muted\">" << materials << " materials, " << report.renders << " renders in " << number(report.seconds, "%.1f")
    << " s (" << number(report.render_seconds, "%.1f") << " s of rendering, " << o.concurrent_renders << " at a time, "
    << thread_count() << " threads shared).</p>\n";
  // Materials grouped by class in the order of the paper's Fig. 3 (stable within a class), and
  // a contents line, so a reader can jump to the material they want.
  const std::vector<std::string> class_order = {"stone", "fabric", "organic", "synthetic", "metal"};
  const auto rank = [&](const std::string& cls) {
    return static_cast<std::size_t>(std::find(class_order.begin(), class_order.end(), cls) - class_order.begin());
  };
  std::vector<const GalleryRender*> rows;
  for (const GalleryRender& r : renders)
    if (r.job.group == "material") rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(), [&](const GalleryRender* x, const GalleryRender* y) {
    return rank(material_class(x->job.id)) < rank(material_class(y->job.id));
  });
  b << "<p class=\"contents\">";
  std::string current;
  for (const GalleryRender* r : rows) {
    const std::string cls = material_class(r->job.id);
    if (cls != current) b << (current.empty() ? "" : "&nbsp; ") << "<span class=\"class\">" << escape(cls) << "</span> ";
    current = cls;
    b << "<a href=\"#" << escape(r->job.id) << "\">" << escape(r->job.id) << "</a> ";
  }
  b << "</p>\n";
  b << "<table class=\"materials\">\n<tr><th>material</th><th>photoreal</th><th>stipples</th><th>hatching</th>"
    << "<th>tone · specular · feature lines</th><th>measured</th></tr>\n";
  for (const GalleryRender* row : rows) {
    const GalleryRender& r = *row;
    const std::string& n = r.job.id;
    b << "<tr id=\"" << escape(n) << "\"><td class=\"name\"><a href=\"" << escape(n) << ".html\">" << escape(n) << "</a><div class=\"class\">"
      << escape(material_class(n)) << "</div><p class=\"desc\">" << escape(material_description(n)) << "</p><p class=\"desc\">"
      << escape(r.parameters.at("brdf").get<std::string>()) << "</p></td>\n"
      << "<td class=\"thumb\">" << image(render_file(r, "photoreal.png"), n + ", photoreal") << "</td>\n"
      << "<td class=\"thumb\">" << image(render_file(r, "stipple.png"), n + ", stipples", render_file(r, "stipple.svg")) << "</td>\n"
      << "<td class=\"thumb\">" << image(render_file(r, "hatch.png"), n + ", hatching", render_file(r, "hatch.svg")) << "</td>\n"
      << "<td class=\"small\">" << image(render_file(r, "tone.png"), n + ", tone map")
      << image(render_file(r, "specular_textured.png"), n + ", specular map") << image(render_file(r, "fig8_feature_lines.png"), n + ", feature lines")
      << "</td>\n<td>" << parameter_list(r.parameters) << "</td></tr>\n";
  }
  b << "</table>\n";
  return page("inkmat — material gallery", b.str());
}

std::string material_page(const GalleryRender& r) {
  std::ostringstream b;
  const std::string& n = r.job.id;
  b << "<p><span class=\"class\">" << escape(material_class(n)) << "</span> — " << escape(material_description(n)) << "</p>\n"
    << "<p>" << escape(r.parameters.at("brdf").get<std::string>()) << "</p>\n<div class=\"grid large\">\n";
  for (const auto& [file, caption] : {std::pair<std::string, std::string>{"photoreal.png", "photoreal"}, {"stipple.png", "stipples"}, {"hatch.png", "hatching"}}) {
    const std::string svg = file == "photoreal.png" ? "" : render_file(r, file.substr(0, file.size() - 4) + ".svg");
    b << "<figure>" << image(render_file(r, file), n + ", " + caption, svg) << "<figcaption>" << caption
      << (svg.empty() ? "" : " (click for the SVG)") << "</figcaption></figure>\n";
  }
  b << "</div>\n<h2>Measured</h2>\n" << parameter_list(r.parameters) << "\n<h2>The abstraction (paper §4)</h2>\n<div class=\"grid\">\n";
  for (const std::string& f : r.figures)
    b << "<figure>" << image(render_file(r, f), figure_caption(f)) << "<figcaption>" << escape(figure_caption(f)) << "</figcaption></figure>\n";
  b << "</div>\n<h2>Re-render it</h2>\n<pre>inkmat render " << escape(render_file(r, "scene.json")) << " -o " << escape(n)
    << ".svg --png " << escape(n) << ".png [--style hatch]</pre>\n<pre>" << escape(r.job.scene.dump(2)) << "</pre>\n";
  return page(n, b.str());
}

/// A figure cell: the render's photoreal image and/or drawings side by side, and a caption.
std::string cell(const GalleryRender& r, const std::vector<std::string>& files, const std::string& caption) {
  std::ostringstream b;
  b << "<figure><div class=\"pair\">";
  for (const std::string& f : files) b << image(render_file(r, f), r.job.title + ", " + f);
  b << "</div><figcaption>" << caption << "</figcaption></figure>\n";
  return b.str();
}

std::string gloss_caption(const GalleryRender& r) {
  return "contrast " + number(r.parameters.at("specular_contrast").get<double>(), "%.3f") + ", sharpness " +
         number(r.parameters.at("specular_sharpness").get<double>(), "%.1f");
}

std::string fig01_page(const std::vector<GalleryRender>& renders) {
  // Each material in the marks an illustrator would choose: lines for grain, weave and
  // scratches, stipples for smooth and speckled surfaces.
  const std::vector<std::pair<std::string, std::string>> picks = {
      {"polished-metal", "stipple"}, {"oak", "hatch"},    {"granite", "stipple"},      {"burlap", "hatch"},
      {"brushed-metal", "hatch"},    {"leather", "stipple"}, {"walnut", "hatch"}, {"smooth-plastic", "stipple"}};
  std::ostringstream b;
  b << "<p>Pen-and-ink renderings generated automatically from physically defined materials: the drawings show texture, "
       "tone and gloss (paper Fig. 1).</p>\n<div class=\"grid\">\n";
  for (const auto& [name, style] : picks)
    if (const GalleryRender* r = find_render(renders, name))
      b << cell(*r, {style + ".png"}, "<a href=\"" + escape(name) + ".html\">" + escape(name) + "</a>, " + (style == "hatch" ? "hatching" : "stipples"));
  b << "</div>\n";
  return page("Fig. 1 — a set of materials", b.str());
}

std::string group_page(const std::vector<GalleryRender>& renders, const std::string& group, const std::string& title,
                       const std::string& intro, bool with_hatch) {
  std::ostringstream b;
  b << "<p>" << intro << "</p>\n<div class=\"grid\">\n";
  for (const GalleryRender& r : renders) {
    if (r.job.group != group) continue;
    std::vector<std::string> files = {"photoreal.png", "stipple.png"};
    if (with_hatch && r.job.hatch) files.push_back("hatch.png");
    std::string caption = "<b>" + escape(r.job.title) + "</b>: " + gloss_caption(r);
    if (r.parameters.contains("stipple")) {
      const json& st = r.parameters.at("stipple");
      caption += st.at("demarcation").get<bool>() ? ", highlight demarcated" : "";
      caption += ", " + std::to_string(st.at("highlight_marks").get<int>()) + " highlight marks removed";
    }
    b << cell(r, files, caption);
  }
  b << "</div>\n";
  return page(title, b.str());
}

/// One column per render, drawings over photoreal images, as the paper lays out its series.
std::string strip_page(const std::vector<GalleryRender>& renders, const std::string& group, const std::string& title,
                       const std::string& intro) {
  std::vector<const GalleryRender*> row;
  for (const GalleryRender& r : renders)
    if (r.job.group == group) row.push_back(&r);
  std::ostringstream b;
  b << "<p>" << intro << "</p>\n<table class=\"strip\">\n<tr>";
  for (const GalleryRender* r : row) b << "<td>" << image(render_file(*r, "stipple.png"), r->job.title + ", stipples", render_file(*r, "stipple.svg")) << "</td>";
  b << "</tr>\n<tr>";
  for (const GalleryRender* r : row) b << "<td>" << image(render_file(*r, "photoreal.png"), r->job.title + ", photoreal") << "</td>";
  b << "</tr>\n<tr>";
  for (const GalleryRender* r : row) {
    const json& st = r->parameters.at("stipple");
    b << "<td><b>" << escape(r->job.title) << "</b><br>sharpness " << number(r->parameters.at("specular_sharpness").get<double>(), "%.1f")
      << "<br>" << st.at("highlight_marks").get<int>() << " highlight marks removed" << (st.at("demarcation").get<bool>() ? "<br>demarcated" : "")
      << "</td>";
  }
  b << "</tr>\n</table>\n";
  return page(title, b.str());
}

std::string fig14_page(const std::vector<GalleryRender>& renders) {
  const std::vector<std::string> eight = {"polished-metal", "brushed-metal", "smooth-plastic", "rough-rubber",
                                          "oak",            "granite",       "burlap",         "leather"};
  std::ostringstream b;
  b << "<p>Photoreal renderings beside their drawings for eight materials (paper Fig. 14, where viewers matched drawings to "
       "photographs): gloss and texture should be enough to tell which is which.</p>\n<div class=\"grid\">\n";
  char letter = 'a';
  for (const std::string& name : eight) {
    const GalleryRender* r = find_render(renders, name);
    if (!r) continue;
    b << cell(*r, {"photoreal.png", "hatch.png", "stipple.png"},
              std::string("(") + letter++ + ") <a href=\"" + escape(name) + ".html\">" + escape(name) + "</a>: " + gloss_caption(*r));
  }
  b << "</div>\n";
  return page("Fig. 14 — photoreal and drawing", b.str());
}

}  // namespace

std::vector<std::string> write_gallery_pages(const std::vector<GalleryRender>& renders, const GalleryOptions& o,
                                             const GalleryReport& report) {
  const fs::path dir(o.out_dir);
  std::vector<std::pair<std::string, std::string>> pages;
  pages.emplace_back("index.html", index_page(renders, o, report));
  pages.emplace_back("fig01.html", fig01_page(renders));
  pages.emplace_back("fig11.html", group_page(renders, "fig11", "Fig. 11 — one glossy material, different light",
                                              "One smooth glossy material (Lafortune lobe n = 150, no texture) and one view under "
                                              "different environments: the highlights in the drawings move and change shape with "
                                              "the light — one sun, two soft boxes, a window bay (paper Fig. 11, there Ennis-Brown "
                                              "House and Eucalyptus Grove). The real probes appear when the gallery is given "
                                              "<code>--envmaps</code>.",
                                              true));
  pages.emplace_back("fig13.html", strip_page(renders, "fig13", "Fig. 13 — rising gloss",
                                              "One material with its lobe's exponent n rising and everything else fixed (no "
                                              "texture, one exposure). The measured sharpness rises; the highlight shrinks and "
                                              "hardens, and above p_sharp it is demarcated by sketchy lines (paper Fig. 13)."));
  pages.emplace_back("fig14.html", fig14_page(renders));
  pages.emplace_back("fig15.html", group_page(renders, "fig15", "Fig. 15 — shape on meshes",
                                              "Built-in meshes (<code>{\"mesh\": {\"builtin\": ...}}</code>): tone, texture "
                                              "warped by the normals, and the contour keep the shape readable (paper Fig. 15).",
                                              true));
  for (const GalleryRender& r : renders)
    if (r.job.group == "material") pages.emplace_back(r.job.id + ".html", material_page(r));
  std::vector<std::string> written;
  // Index last on disk, so a reader never finds an index whose pages are missing.
  for (std::size_t i = pages.size(); i-- > 0;) {
    const std::string path = (dir / pages[i].first).string();
    write_text_atomically(path, pages[i].second);
  }
  for (const auto& [name, text] : pages) written.push_back((dir / name).string());
  return written;
}

}  // namespace inkmat

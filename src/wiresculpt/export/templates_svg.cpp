// The SVG back-end of the printable templates (templates.h): one sheet per view at true size,
// drawn with the project's SVG writer (svg.h); text stays SVG text.
#include <string>
#include <vector>

#include "wiresculpt/core/files.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/export/svg.h"
#include "wiresculpt/export/template_drawing.h"
#include "wiresculpt/export/templates.h"

namespace ws {
namespace {

using namespace template_detail;

class SvgCanvas : public Canvas {
 public:
  explicit SvgCanvas(SvgDocument& doc) : doc_(doc) {}
  void polyline(const std::vector<Vec2>& pts, bool closed, const Stroke& s) override {
    if (pts.size() < 2) return;
    SvgElement e(closed ? "polygon" : "polyline");
    e.attr("fill", "none");
    doc_.add(stroked(e, s).points(pts));
  }
  void fill_polygon(const std::vector<Vec2>& pts, const Rgb& fill) override {
    if (pts.size() < 3) return;
    doc_.add(SvgElement("polygon").attr("fill", fill.hex()).attr("stroke", "none").points(pts));
  }
  void circle(const Vec2& c, double r, const Stroke* s, const Rgb* fill) override {
    SvgElement e("circle");
    e.attr("cx", c.x()).attr("cy", c.y()).attr("r", r);
    e.attr("fill", fill ? fill->hex() : std::string("none"));
    doc_.add(s ? stroked(e, *s) : e.attr("stroke", "none"));
  }
  void text(const Vec2& at, const std::string& s, double size, Anchor anchor, const Rgb& color,
            bool bold) override {
    const char* a = anchor == Anchor::kStart    ? "start"
                    : anchor == Anchor::kMiddle ? "middle"
                                                : "end";
    SvgElement e("text");
    e.attr("x", at.x()).attr("y", at.y()).attr("font-size", size).attr("font-family", "sans-serif");
    if (bold) e.attr("font-weight", "bold");
    e.attr("text-anchor", a).attr("fill", color.hex());
    e.attr("stroke", "#ffffff").attr("stroke-width", 0.16 * size).attr("paint-order", "stroke");
    doc_.add(e, s);
  }
  void begin_clip(const Vec2&, const Vec2&) override {}
  void end_clip() override {}

 private:
  static SvgElement& stroked(SvgElement& e, const Stroke& s) {
    e.attr("stroke", s.color.hex()).attr("stroke-width", s.width);
    e.attr("stroke-linecap", "round").attr("stroke-linejoin", "round");
    if (s.dash > 0.0)
      e.attr("stroke-dasharray", format_fixed(s.dash, 2) + " " + format_fixed(0.6 * s.dash, 2));
    return e;
  }
  SvgDocument& doc_;
};

}  // namespace

std::string template_svg(const TemplateInput& input, TemplateView view,
                         const TemplateOptions& options) {
  const TemplateLayout L = plan_template(input, view, options);
  const Vec2 size(L.sheet_size.x(), L.sheet_size.y() + options.strip_mm);
  SvgDocument doc(size.x(), size.y());
  doc.set_physical_size_mm(size.x(), size.y());
  doc.set_title(std::string(template_view_name(view)) + " view template");
  SvgCanvas canvas(doc);
  draw_template_sheet(canvas, L, options);
  return doc.str();
}

void write_template_svg(const std::string& path, const TemplateInput& input, TemplateView view,
                        const TemplateOptions& options) {
  write_file_atomically(path, template_svg(input, view, options));
}

}  // namespace ws

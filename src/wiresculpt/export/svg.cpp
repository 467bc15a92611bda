#include "wiresculpt/export/svg.h"

#include "wiresculpt/core/format.h"

namespace ws {

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SvgElement::SvgElement(std::string_view tag) : tag_(tag) {}

SvgElement& SvgElement::attr(std::string_view name, std::string_view value) {
  attrs_ += ' ';
  attrs_ += name;
  attrs_ += "=\"";
  attrs_ += xml_escape(value);
  attrs_ += '"';
  return *this;
}

SvgElement& SvgElement::attr(std::string_view name, double value, int decimals) {
  attrs_ += ' ';
  attrs_ += name;
  attrs_ += "=\"";
  append_fixed(attrs_, value, decimals);
  attrs_ += '"';
  return *this;
}

SvgElement& SvgElement::points(const std::vector<Vec2>& pts) {
  attrs_.reserve(attrs_.size() + pts.size() * 14 + 10);
  attrs_ += " points=\"";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) attrs_ += ' ';
    append_fixed(attrs_, pts[i].x(), 2);
    attrs_ += ',';
    append_fixed(attrs_, pts[i].y(), 2);
  }
  attrs_ += '"';
  return *this;
}

std::string SvgElement::str() const { return '<' + tag_ + attrs_ + "/>\n"; }

std::string SvgElement::str(std::string_view text) const {
  return '<' + tag_ + attrs_ + '>' + xml_escape(text) + "</" + tag_ + ">\n";
}

SvgDocument::SvgDocument(double width, double height, std::string background)
    : width_(width), height_(height), background_(std::move(background)) {
  size_attrs_ =
      "width=\"" + format_fixed(width, 2) + "\" height=\"" + format_fixed(height, 2) + "\"";
}

void SvgDocument::set_physical_size_mm(double width_mm, double height_mm) {
  size_attrs_ = "width=\"" + format_fixed(width_mm, 2) + "mm\" height=\"" +
                format_fixed(height_mm, 2) + "mm\"";
}

void SvgDocument::set_title(std::string title) { title_ = std::move(title); }

void SvgDocument::polyline(const std::vector<Vec2>& points, const std::string& stroke, double width,
                           bool closed, double opacity) {
  if (points.size() < 2) return;
  SvgElement e(closed ? "polygon" : "polyline");
  e.attr("fill", "none").attr("stroke", stroke).attr("stroke-width", width);
  e.attr("stroke-linejoin", "round").attr("stroke-linecap", "round");
  if (opacity < 1.0) e.attr("stroke-opacity", opacity);
  add(e.points(points));
}

void SvgDocument::polygons(const std::vector<Polygon2>& polys, const std::string& fill,
                           const std::string& stroke, double stroke_width) {
  std::string d;
  for (const Polygon2& p : polys) {
    if (p.size() < 3) continue;
    d += 'M';
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (i) d += 'L';
      append_fixed(d, p[i].x(), 2);
      d += ',';
      append_fixed(d, p[i].y(), 2);
    }
    d += 'Z';
  }
  if (d.empty()) return;
  add(SvgElement("path")
          .attr("fill", fill)
          .attr("fill-rule", "evenodd")
          .attr("stroke", stroke)
          .attr("stroke-width", stroke_width)
          .attr("d", d));
}

void SvgDocument::circle(const Vec2& c, double r, const std::string& fill,
                         const std::string& stroke, double stroke_width) {
  add(SvgElement("circle")
          .attr("cx", c.x())
          .attr("cy", c.y())
          .attr("r", r)
          .attr("fill", fill)
          .attr("stroke", stroke)
          .attr("stroke-width", stroke_width));
}

void SvgDocument::line(const Vec2& a, const Vec2& b, const std::string& stroke, double width) {
  add(SvgElement("line")
          .attr("x1", a.x())
          .attr("y1", a.y())
          .attr("x2", b.x())
          .attr("y2", b.y())
          .attr("stroke", stroke)
          .attr("stroke-width", width)
          .attr("stroke-linecap", "round"));
}

void SvgDocument::text(const Vec2& at, const std::string& s, double size, const std::string& fill,
                       const std::string& anchor) {
  add(SvgElement("text")
          .attr("x", at.x())
          .attr("y", at.y())
          .attr("font-size", size)
          .attr("font-family", "sans-serif")
          .attr("fill", fill)
          .attr("text-anchor", anchor),
      s);
}

void SvgDocument::add(const SvgElement& element) { body_ += element.str(); }

void SvgDocument::add(const SvgElement& element, std::string_view text) {
  body_ += element.str(text);
}

std::string SvgDocument::str() const {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" " + size_attrs_ +
         " viewBox=\"0 0 " + format_fixed(width_, 2) + " " + format_fixed(height_, 2) + "\">\n";
  if (!title_.empty()) out += "<title>" + xml_escape(title_) + "</title>\n";
  if (background_ != "none")
    out += "<rect width=\"100%\" height=\"100%\" fill=\"" + background_ + "\"/>\n";
  out += body_;
  out += "</svg>\n";
  return out;
}

Fit2::Fit2(const Vec2& lo, const Vec2& hi, double w, double h, double margin)
    : min(lo), max(hi), height(h) {
  const Vec2 ext = (hi - lo).cwiseMax(Vec2::Constant(1e-12));
  scale = std::min((w - 2 * margin) / ext.x(), (h - 2 * margin) / ext.y());
  offset = Vec2(0.5 * (w - scale * ext.x()), 0.5 * (h - scale * ext.y()));
}

Vec2 Fit2::operator()(const Vec2& p) const {
  return Vec2(offset.x() + scale * (p.x() - min.x()),
              height - offset.y() - scale * (p.y() - min.y()));
}

}  // namespace ws

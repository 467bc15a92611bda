// The cairo back-end of the printable templates (templates.h): the PDF of every page of the three
// views, and single pages as PNG pictures. cairo is included here only.
//
// Text is real text: cairo's text API with DejaVu Sans (Debian's fonts-dejavu-core), found through
// fontconfig, so the PDF embeds a subset of the font with its Unicode map and its labels can be
// searched and copied. The white halo under the text is the glyphs' outline stroked as a path.
#include <cairo-pdf.h>
#include <cairo.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/files.h"
#include "wiresculpt/export/template_drawing.h"
#include "wiresculpt/export/templates.h"

namespace ws {
namespace {

using namespace template_detail;

constexpr double kPtPerMm = 72.0 / 25.4;
constexpr const char* kFontFamily = "DejaVu Sans";

// cairo, with user units of mm (the context is scaled by `scale` device units per mm).
class CairoCanvas : public Canvas {
 public:
  CairoCanvas(cairo_t* cr, double scale) : cr_(cr) {
    cairo_scale(cr_, scale, scale);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  }
  void polyline(const std::vector<Vec2>& pts, bool closed, const Stroke& s) override {
    if (pts.size() < 2) return;
    trace(pts, closed);
    stroke(s);
  }
  void fill_polygon(const std::vector<Vec2>& pts, const Rgb& fill) override {
    if (pts.size() < 3) return;
    trace(pts, true);
    cairo_set_source_rgb(cr_, fill.r, fill.g, fill.b);
    cairo_fill(cr_);
  }
  void circle(const Vec2& c, double r, const Stroke* s, const Rgb* fill) override {
    cairo_new_path(cr_);
    cairo_arc(cr_, c.x(), c.y(), r, 0.0, 2.0 * std::numbers::pi);
    if (fill) {
      cairo_set_source_rgb(cr_, fill->r, fill->g, fill->b);
      s ? cairo_fill_preserve(cr_) : cairo_fill(cr_);
    }
    if (s) stroke(*s);
  }
  void text(const Vec2& at, const std::string& s, double size, Anchor anchor, const Rgb& color,
            bool bold) override {
    cairo_select_font_face(cr_, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, s.c_str(), &ext);
    double x = at.x();
    if (anchor == Anchor::kMiddle) x -= 0.5 * ext.x_advance;
    if (anchor == Anchor::kEnd) x -= ext.x_advance;
    // The halo: the glyphs' outlines stroked in white (a path, not text).
    cairo_new_path(cr_);
    cairo_move_to(cr_, x, at.y());
    cairo_text_path(cr_, s.c_str());
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_set_line_width(cr_, 0.16 * size);
    cairo_stroke(cr_);
    // The text itself, as text.
    cairo_move_to(cr_, x, at.y());
    cairo_set_source_rgb(cr_, color.r, color.g, color.b);
    cairo_show_text(cr_, s.c_str());
    cairo_new_path(cr_);
  }
  void begin_clip(const Vec2& lo, const Vec2& hi) override {
    cairo_save(cr_);
    cairo_new_path(cr_);
    cairo_rectangle(cr_, lo.x(), lo.y(), hi.x() - lo.x(), hi.y() - lo.y());
    cairo_clip(cr_);
  }
  void end_clip() override { cairo_restore(cr_); }

 private:
  void trace(const std::vector<Vec2>& pts, bool closed) {
    cairo_new_path(cr_);
    cairo_move_to(cr_, pts[0].x(), pts[0].y());
    for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr_, pts[i].x(), pts[i].y());
    if (closed) cairo_close_path(cr_);
  }
  void stroke(const Stroke& s) {
    cairo_set_source_rgb(cr_, s.color.r, s.color.g, s.color.b);
    cairo_set_line_width(cr_, s.width);
    if (s.dash > 0.0) {
      const double d[2] = {s.dash, 0.6 * s.dash};
      cairo_set_dash(cr_, d, 2, 0.0);
    }
    cairo_stroke(cr_);
    cairo_set_dash(cr_, nullptr, 0, 0.0);
  }
  cairo_t* cr_;
};

struct SurfaceCloser {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextCloser {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceCloser>;
using Context = std::unique_ptr<cairo_t, ContextCloser>;

// cairo writes its output through this into a string; the file is written atomically after.
cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// With SOURCE_DATE_EPOCH (seconds since 1970, UTC) set and valid, the PDF's creation date
// becomes that time, as the reproducible-builds convention asks (cairo does so itself only from
// 1.17.6), so that the same wire gives the same bytes. The date cairo stamped,
// "/CreationDate (D:YYYYMMDDHHmmSS", is overwritten in place with as many digits, so no offset in
// the file moves (cairo 1.16 writes a date set through its metadata call without the "D:").
void stamp_source_date(std::string& pdf) {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (!epoch || !*epoch) return;
  char* end = nullptr;
  errno = 0;
  const long long seconds = std::strtoll(epoch, &end, 10);
  if (errno != 0 || *end != '\0' || seconds < 0) return;
  const std::time_t t = static_cast<std::time_t>(seconds);
  std::tm utc{};
  if (!gmtime_r(&t, &utc)) return;
  char digits[32];
  if (std::strftime(digits, sizeof digits, "%Y%m%d%H%M%S", &utc) != 14) return;
  const std::string key = "/CreationDate (D:";
  const std::size_t at = pdf.find(key);
  if (at == std::string::npos || at + key.size() + 14 > pdf.size()) return;
  for (int k = 0; k < 14; ++k)
    if (!std::isdigit(static_cast<unsigned char>(pdf[at + key.size() + k]))) return;
  pdf.replace(at + key.size(), 14, digits);
}

void check(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw OutputError(path, std::string("cairo: ") + cairo_status_to_string(status));
}

}  // namespace

void write_template_pdf(const std::string& path, const TemplateInput& input,
                        const TemplateOptions& options) {
  std::vector<TemplateLayout> layouts;
  for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop})
    layouts.push_back(plan_template(input, v, options));

  std::string pdf;
  const Vec2 first = layouts.front().paper_mm * kPtPerMm;
  Surface surface(
      cairo_pdf_surface_create_for_stream(append_to_string, &pdf, first.x(), first.y()));
  check(cairo_surface_status(surface.get()), path);
  const std::string title = input.title.empty() ? "WireSculpt template" : input.title + " template";
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE, title.c_str());
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "WireSculpt");
  for (const TemplateLayout& L : layouts) {
    for (int page = 0; page < L.num_pages(); ++page) {
      const Vec2 size = L.paper_mm * kPtPerMm;
      cairo_pdf_surface_set_size(surface.get(), size.x(), size.y());
      Context cr(cairo_create(surface.get()));
      CairoCanvas canvas(cr.get(), kPtPerMm);
      draw_template_page(canvas, L, options, page);
      cairo_show_page(cr.get());
      check(cairo_status(cr.get()), path);
    }
  }
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), path);
  surface.reset();
  stamp_source_date(pdf);
  write_file_atomically(path, pdf);
}

void write_template_page_png(const std::string& path, const TemplateInput& input, TemplateView view,
                             int page, const TemplateOptions& options, double pixels_per_mm) {
  if (!(std::isfinite(pixels_per_mm) && pixels_per_mm > 0.0 && pixels_per_mm <= 50.0))
    throw OptionError("template png: pixels_per_mm must be in (0, 50]");
  const TemplateLayout L = plan_template(input, view, options);
  if (page < 0 || page >= L.num_pages())
    throw OptionError("template png: page " + std::to_string(page) + " out of range (the " +
                      template_view_name(view) + " view has " + std::to_string(L.num_pages()) +
                      " pages)");
  const int w = static_cast<int>(std::ceil(L.paper_mm.x() * pixels_per_mm));
  const int h = static_cast<int>(std::ceil(L.paper_mm.y() * pixels_per_mm));
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  check(cairo_surface_status(surface.get()), path);
  {
    Context cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    CairoCanvas canvas(cr.get(), pixels_per_mm);
    draw_template_page(canvas, L, options, page);
    check(cairo_status(cr.get()), path);
  }
  cairo_surface_flush(surface.get());
  std::string png;
  check(cairo_surface_write_to_png_stream(surface.get(), append_to_string, &png), path);
  write_file_atomically(path, png);
}

}  // namespace ws

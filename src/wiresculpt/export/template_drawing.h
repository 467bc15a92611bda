// The drawing of the printable templates (templates.h), shared by its back-ends: a small canvas
// that cairo (PDF and PNG pages, templates_cairo.cpp) and SVG (templates_svg.cpp) implement, and
// the routines that draw a page or the whole sheet on it (templates_draw.cpp). Internal to
// export/: every length is mm on paper, in the sheet or page frame of templates.h.
#pragma once

#include <string>
#include <vector>

#include "wiresculpt/core/types.h"
#include "wiresculpt/export/templates.h"

namespace ws::template_detail {

constexpr double kHeadMm = 13.0;            // title band at the top of a sheet
constexpr double kMinSheetWidthMm = 130.0;  // room for the strip's label and scale bar
constexpr double kCurveStepMm = 0.5;        // wire length between points of the drawn curve
// Strip contents, relative to the strip's top-left corner.
inline const Vec2 kLabelAt{1.0, 5.0};
inline const Vec2 kBarAt{1.0, 11.5};

// Whole millimetres for labels ("50", "1234"), halves rounded away from zero.
std::string whole_mm(double v);
// "A", "B", ..., "Z", "AA", ...: spreadsheet row letters for 0-based rows.
std::string row_letters(int row);

struct Rgb {
  double r = 0, g = 0, b = 0;
  std::string hex() const;  // "#rrggbb"
};

inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{1, 1, 1};
inline constexpr Rgb kGrey{0.45, 0.45, 0.45};
inline constexpr Rgb kLight{0.7, 0.7, 0.7};
inline constexpr Rgb kGreen{0.10, 0.50, 0.22};
inline constexpr Rgb kBlue{0.12, 0.35, 0.80};
inline constexpr Rgb kRed{0.85, 0.15, 0.10};
inline constexpr Rgb kMagenta{0.70, 0.10, 0.60};

struct Stroke {
  Rgb color = kBlack;
  double width = 0.25;  // mm
  double dash = 0.0;    // dash length in mm, 0: solid
};

enum class Anchor { kStart, kMiddle, kEnd };

// What the drawing routines draw on, in mm.
class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void polyline(const std::vector<Vec2>& pts, bool closed, const Stroke& s) = 0;
  virtual void fill_polygon(const std::vector<Vec2>& pts, const Rgb& fill) = 0;
  virtual void circle(const Vec2& c, double r, const Stroke* stroke, const Rgb* fill) = 0;
  // Text with its baseline at `at`, size = font size in mm; a white halo keeps it readable over
  // lines. The text stays text (searchable, selectable) in every back-end.
  virtual void text(const Vec2& at, const std::string& s, double size, Anchor anchor,
                    const Rgb& color, bool bold) = 0;
  // Clipping to a rectangle, for the page's window; SVG sheets are not clipped.
  virtual void begin_clip(const Vec2& lo, const Vec2& hi) = 0;
  virtual void end_clip() = 0;

  void line(const Vec2& a, const Vec2& b, const Stroke& s) { polyline({a, b}, false, s); }
  void rect(const Vec2& lo, const Vec2& hi, const Stroke& s) {
    polyline({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, true, s);
  }
};

// One page of the PDF: the window of the sheet its tile shows, clipped, with the names of the
// neighbouring pages at its edges, and the strip below it (page label, scale bar, page map).
void draw_template_page(Canvas& canvas, const TemplateLayout& layout,
                        const TemplateOptions& options, int tile);

// The whole sheet of a view (the SVG template): the drawing with the pages' windows dashed and
// labelled when it needs several, and the strip below the sheet.
void draw_template_sheet(Canvas& canvas, const TemplateLayout& layout,
                         const TemplateOptions& options);

}  // namespace ws::template_detail

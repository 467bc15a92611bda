// Printable 1:1 templates of the wire (docs/method.md §10): its front, side and top
// orthographic projections at true size, to bend the wire over. Each drawing shows the curve,
// its start ("START"), direction arrows, ticks every `tick_mm` of wire length with labels every
// `label_mm`, the contacts (circles "C1", "C2", ...) and tight spots ("T1", ...), and, on every
// page, a 50 mm scale bar with the text "this bar must measure 50 mm" so the print scale can be
// checked with a ruler. A drawing larger than one page is tiled across several pages that
// overlap by `overlap_mm`; registration crosses in the overlaps and page labels ("A1" = top row,
// first column) tell how to tape them together.
//
// Views (orthographic, mirror-free, like the `front`, `right` and `top` presets of
// features/view.h). With F = −front (toward the front viewer), U = `up` made orthogonal to F and
// R = U × F:
//   front: seen from +F (looking along `front`): image right R, image up U;
//   side:  seen from +R (the viewer's right of the front view, looking along −R): image right
//          −F (so the model's front is on the left of the picture), image up U;
//   top:   seen from +U (looking down along −up): image right R, image up −F (the model's front
//          is at the bottom of the picture).
// With y up and front = −Z (the default camera of view.h), R = +X.
//
// Units and frames. All lengths are mm on paper, 1:1 with the sculpture. A view's drawing lives
// in "sheet" coordinates: mm, origin at the sheet's top-left, x right, y down (as SVG and cairo
// have it); a point p of the wire goes to (p·right − x0, y0 − p·up), with x0, y0 chosen so the
// curve sits `pad_mm` inside the sheet. A page shows the window of the sheet given by its tile:
// the tile's top-left corner is at the page's printable corner (margin_mm from the paper's
// edges); below the window, a strip of `strip_mm` holds the page label and the scale bar.
// The arc-length ticks mark the length of the wire in 3D, so they come closer together on the
// paper where the wire runs toward the viewer.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/export/svg.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

struct TemplateInput {
  ClosedBSpline spline_mm;           // the wire, in mm
  std::vector<Vec3> contacts_mm;     // where two parts of the wire touch (drawn C1, C2, ...)
  std::vector<Vec3> tight_spots_mm;  // bends tighter than allowed (drawn T1, T2, ...)
  Vec3 up = Vec3::UnitY();           // the sculpture's up direction
  Vec3 front = -Vec3::UnitZ();       // the front viewer's looking direction (viewer -> model)
  std::string title;                 // printed on every page
};

enum class Paper { kA4, kLetter };

// Width and height of the paper in mm, portrait: A4 210 x 297, Letter 215.9 x 279.4.
Vec2 paper_size_mm(Paper paper);

struct TemplateOptions {
  Paper paper = Paper::kA4;
  double margin_mm = 10.0;      // unprinted border on every side of the paper, >= 0
  double overlap_mm = 10.0;     // neighbouring pages repeat this much of the drawing, >= 0
  double tick_mm = 10.0;        // wire length between ticks, > 0
  double label_mm = 50.0;       // wire length between tick labels, a multiple of tick_mm
  double scale_bar_mm = 50.0;   // length of the scale bar, > 0
  double arrow_mm = 100.0;      // wire length between direction arrows (at least 4 arrows), > 0
  double pad_mm = 15.0;         // space around the curve on the sheet, for labels, >= 0
  double strip_mm = 16.0;       // height of the label and scale-bar strip on each page, >= 12
  bool allow_landscape = true;  // turn the paper when that needs fewer pages

  // Throws OptionError naming the first option out of range, and when the window left on a page
  // is not larger than twice the overlap.
  void validate() const;
};

enum class TemplateView { kFront, kSide, kTop };

// "front", "side", "top".
const char* template_view_name(TemplateView view);

// The unit image axes of a view, in the model's frame (see above).
struct ProjectionAxes {
  Vec3 right = Vec3::UnitX();
  Vec3 up = Vec3::UnitY();
  Vec3 toward_viewer = Vec3::UnitZ();  // right x up
};
// Throws OptionError when `up` or `front` is zero, not finite or (nearly) parallel to the other.
ProjectionAxes template_axes(TemplateView view, const Vec3& up, const Vec3& front);

// One page of a tiled drawing: the window [origin, origin + size] of the sheet it shows.
struct TemplateTile {
  int row = 0, col = 0;  // 0-based; row 0 is the top of the drawing
  Vec2 origin = Vec2::Zero();
  Vec2 size = Vec2::Zero();
  std::string label;  // "A1": row letter (A = top), column number (1 = left)
};

// A mark along the wire: a tick, an arrow or the start.
struct CurveMark {
  double arc_mm = 0.0;             // wire length from the start
  double t = 0.0;                  // spline parameter
  Vec2 at = Vec2::Zero();          // sheet position
  Vec2 direction = Vec2::UnitX();  // unit projected tangent (sheet frame); zero where the wire
                                   // runs straight toward the viewer
  std::string label;               // "50", "100", ... for labelled ticks; empty otherwise
};

struct PointMark {
  Vec2 at = Vec2::Zero();  // sheet position
  std::string label;       // "C1", "T1"
};

struct TemplateLayout {
  TemplateView view = TemplateView::kFront;
  ProjectionAxes axes;
  double length_mm = 0.0;          // wire length
  Vec2 sheet_size = Vec2::Zero();  // the whole drawing, mm
  // The box of the curve (and of the contacts and tight spots) on the sheet.
  Vec2 curve_min = Vec2::Zero(), curve_max = Vec2::Zero();
  std::vector<Vec2> curve;  // the projected wire, closed (the start not repeated), <= 0.5 mm
                            // of wire between consecutive points
  // Crossings: index ranges [first, last] of `curve` where the wire passes in front of another
  // part of itself (within 1.2 mm on paper, more than 10 mm away along the wire, nearer the
  // viewer by more than 0.5 mm), widened by 1.5 mm each side. They are drawn over a white gap,
  // as in a knot diagram, so the drawing tells which strand lies on top. A range is not wrapped
  // around the start: one that would cross it is split in two.
  std::vector<std::pair<int, int>> over_runs;
  // Paper, in the orientation used (width > height when landscape).
  Vec2 paper_mm = Vec2::Zero();
  bool landscape = false;
  Vec2 window_mm = Vec2::Zero();         // the part of the sheet a page shows
  Vec2 window_corner_mm = Vec2::Zero();  // the window's top-left corner on the page
  int rows = 1, cols = 1;
  std::vector<TemplateTile> tiles;  // row by row
  // Scale bar, in page coordinates (mm from the paper's top-left), the same on every page; in
  // the SVG it sits at the same place in the strip below the sheet. |end - start| = scale_bar_mm.
  Vec2 scale_bar_start = Vec2::Zero(), scale_bar_end = Vec2::Zero();
  CurveMark start;                // at t = 0, direction of travel
  std::vector<CurveMark> ticks;   // every tick_mm from tick_mm up to (not including) L
  std::vector<CurveMark> arrows;  // direction of travel, max(4, floor(L / arrow_mm)) of them
  std::vector<PointMark> contacts, tight_spots;
  std::vector<Vec2> registration;  // crosses, in sheet coordinates, in the overlaps of pages
  std::string title;

  int num_pages() const { return static_cast<int>(tiles.size()); }
  // The page label, as printed: "front view — page A2 (row A of 2, column 2 of 3)".
  std::string page_label(int tile) const;
};

// Projects and lays out one view. Throws OptionError for invalid options, axes or spline.
TemplateLayout plan_template(const TemplateInput& input, TemplateView view,
                             const TemplateOptions& options = {});

// One PDF with every page of the front, then the side, then the top view, each page of the
// paper's size (1 mm = 72 / 25.4 pt). Its text is text, in an embedded subset of DejaVu Sans
// (found through fontconfig), so it can be searched and copied. Made in memory and written
// atomically (core/files.h); throws OutputError naming the path when cairo or the file system
// fails. Its creation date is SOURCE_DATE_EPOCH when that is set (then the same input gives the
// same bytes), else the current time.
void write_template_pdf(const std::string& path, const TemplateInput& input,
                        const TemplateOptions& options = {});

// One SVG of a view at true size: width and height in mm, viewBox in mm; the sheet with, below
// it, the strip with the scale bar. When the view needs several pages, the pages' windows are
// drawn as dashed rectangles with their labels, as in the PDF. Written atomically.
std::string template_svg(const TemplateInput& input, TemplateView view,
                         const TemplateOptions& options = {});
void write_template_svg(const std::string& path, const TemplateInput& input, TemplateView view,
                        const TemplateOptions& options = {});

// A picture of one page of a view (0-based page, row by row) as PNG, at `pixels_per_mm`, for
// documentation and for looking at the pages without a PDF viewer. Throws OptionError for a page
// out of range, OutputError when writing fails.
void write_template_page_png(const std::string& path, const TemplateInput& input, TemplateView view,
                             int page, const TemplateOptions& options = {},
                             double pixels_per_mm = 4.0);

}  // namespace ws

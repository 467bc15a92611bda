// The layout of the printable templates (templates.h): the projection of the wire on a sheet,
// the paper and its tiling, and the marks along the wire. No drawing here.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/export/template_drawing.h"
#include "wiresculpt/export/templates.h"

namespace ws {

namespace template_detail {

std::string whole_mm(double v) { return format_fixed(std::round(v), 0); }

std::string row_letters(int row) {
  std::string s;
  for (int r = row + 1; r > 0; r = (r - 1) / 26) s.insert(s.begin(), char('A' + (r - 1) % 26));
  return s;
}

}  // namespace template_detail

namespace {

using namespace template_detail;

void require(bool ok, const std::string& message) {
  if (!ok) throw OptionError(message);
}

// Window origins per column (xs) and per row (ys) of the pages that cover the sheet.
struct Grid {
  int rows = 1, cols = 1;
  std::vector<double> x, y;
};

// Columns (or rows) of windows of size w overlapping by ov that cover [0, extent], centred.
std::vector<double> cover(double extent, double w, double ov) {
  const int k = std::max(1, static_cast<int>(std::ceil((extent - ov) / (w - ov) - 1e-9)));
  const double covered = k * (w - ov) + ov;
  std::vector<double> origins(k);
  for (int i = 0; i < k; ++i) origins[i] = 0.5 * (extent - covered) + i * (w - ov);
  return origins;
}

Grid grid_for(const Vec2& sheet, const Vec2& window, double overlap) {
  Grid g;
  g.x = cover(sheet.x(), window.x(), overlap);
  g.y = cover(sheet.y(), window.y(), overlap);
  g.cols = static_cast<int>(g.x.size());
  g.rows = static_cast<int>(g.y.size());
  return g;
}

// The part of a page of this paper left for the drawing (margins and strip removed).
Vec2 window_for(const Vec2& paper, const TemplateOptions& o) {
  return Vec2(paper.x() - 2.0 * o.margin_mm, paper.y() - 2.0 * o.margin_mm - o.strip_mm);
}

// Points i of a closed polyline lying in front of another part of it (see
// TemplateLayout::over_runs): points bucketed on a grid of cells as large as the search radius,
// so each point looks at 9 cells.
std::vector<char> in_front_points(const std::vector<Vec2>& pts, const std::vector<double>& depth,
                                  double step_mm) {
  constexpr double kRadius = 1.2, kApart = 10.0, kInFront = 0.5;
  const int m = static_cast<int>(pts.size());
  using Cell = std::pair<long, long>;
  auto cell_of = [&](const Vec2& p) {
    return Cell(std::lround(std::floor(p.x() / kRadius)), std::lround(std::floor(p.y() / kRadius)));
  };
  std::vector<std::pair<Cell, int>> cells(m);
  for (int i = 0; i < m; ++i) cells[i] = {cell_of(pts[i]), i};
  std::sort(cells.begin(), cells.end());
  const int apart = static_cast<int>(std::ceil(kApart / step_mm));
  std::vector<char> over(m, 0);
  for (int i = 0; i < m; ++i) {
    const Cell c = cell_of(pts[i]);
    for (long dx = -1; dx <= 1 && !over[i]; ++dx) {
      for (long dy = -1; dy <= 1 && !over[i]; ++dy) {
        const Cell key(c.first + dx, c.second + dy);
        auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(key, -1));
        for (; it != cells.end() && it->first == key; ++it) {
          const int j = it->second;
          const int gap = std::abs(i - j);
          if (std::min(gap, m - gap) <= apart) continue;
          if ((pts[i] - pts[j]).norm() < kRadius && depth[i] > depth[j] + kInFront) {
            over[i] = 1;
            break;
          }
        }
      }
    }
  }
  return over;
}

// The crossings as index ranges: the points in front widened by 1.5 mm each side (cyclically),
// then cut into runs that do not wrap around the start.
std::vector<std::pair<int, int>> over_runs(const std::vector<Vec2>& pts,
                                           const std::vector<double>& depth, double step_mm) {
  constexpr double kWiden = 1.5;
  const int m = static_cast<int>(pts.size());
  if (m < 3) return {};
  const std::vector<char> over = in_front_points(pts, depth, step_mm);
  const int widen = static_cast<int>(std::ceil(kWiden / step_mm));
  std::vector<char> wide(m, 0);
  for (int i = 0; i < m; ++i)
    if (over[i])
      for (int k = -widen; k <= widen; ++k) wide[((i + k) % m + m) % m] = 1;
  std::vector<std::pair<int, int>> runs;
  for (int i = 0; i < m; ++i) {
    if (!wide[i]) continue;
    int j = i;
    while (j + 1 < m && wide[j + 1]) ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  return runs;
}

void check_input(const TemplateInput& input, const TemplateOptions& options) {
  options.validate();
  input.spline_mm.validate();
  for (const Vec3& p : input.contacts_mm)
    require(p.allFinite(), "template: a contact is not finite");
  for (const Vec3& p : input.tight_spots_mm)
    require(p.allFinite(), "template: a tight spot is not finite");
}

// The wire projected on the view's image plane (mm, y up), sampled at equal arc-length steps,
// with the box of everything drawn on it.
struct Projection {
  ProjectionAxes axes;
  Eigen::VectorXd ts;    // spline parameters of the samples
  std::vector<Vec2> xy;  // projected samples
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  Vec2 operator()(const Vec3& p) const { return Vec2(p.dot(axes.right), p.dot(axes.up)); }
};

Projection project_wire(const TemplateInput& input, const ProjectionAxes& axes, double length) {
  Projection pr;
  pr.axes = axes;
  const int m = std::max(64, static_cast<int>(std::ceil(length / kCurveStepMm)));
  pr.ts = input.spline_mm.parameters_by_arc_length(m);
  pr.xy.resize(m);
  for (int i = 0; i < m; ++i) {
    pr.xy[i] = pr(input.spline_mm.evaluate(pr.ts[i]));
    pr.lo = pr.lo.cwiseMin(pr.xy[i]);
    pr.hi = pr.hi.cwiseMax(pr.xy[i]);
  }
  for (const auto* list : {&input.contacts_mm, &input.tight_spots_mm}) {
    for (const Vec3& p : *list) {
      pr.lo = pr.lo.cwiseMin(pr(p));
      pr.hi = pr.hi.cwiseMax(pr(p));
    }
  }
  return pr;
}

// Image plane -> sheet: centred horizontally, below the title band, y down.
struct SheetMap {
  double x_shift = 0.0, y_top = 0.0;
  Vec2 operator()(const Vec2& q) const { return Vec2(q.x() + x_shift, y_top - q.y()); }
};

// Sizes the sheet and places the projected wire and its crossings on it.
SheetMap place_on_sheet(TemplateLayout& L, const Projection& pr, const ClosedBSpline& spline,
                        const TemplateOptions& options) {
  const Vec2 ext = pr.hi - pr.lo;
  L.sheet_size = Vec2(std::max(ext.x() + 2.0 * options.pad_mm, kMinSheetWidthMm),
                      kHeadMm + ext.y() + 2.0 * options.pad_mm);
  SheetMap to_sheet;
  to_sheet.x_shift = 0.5 * (L.sheet_size.x() - ext.x()) - pr.lo.x();
  to_sheet.y_top = kHeadMm + options.pad_mm + pr.hi.y();
  const int m = static_cast<int>(pr.xy.size());
  L.curve.resize(m);
  std::vector<double> depth(m);
  for (int i = 0; i < m; ++i) {
    L.curve[i] = to_sheet(pr.xy[i]);
    depth[i] = spline.evaluate(pr.ts[i]).dot(L.axes.toward_viewer);
  }
  L.over_runs = over_runs(L.curve, depth, L.length_mm / m);
  L.curve_min = to_sheet(Vec2(pr.lo.x(), pr.hi.y()));
  L.curve_max = to_sheet(Vec2(pr.hi.x(), pr.lo.y()));
  return to_sheet;
}

// Paper orientation (landscape only when it needs fewer pages) and the grid of pages.
Grid choose_paper(TemplateLayout& L, const TemplateOptions& options) {
  const Vec2 portrait = paper_size_mm(options.paper);
  Grid grid = grid_for(L.sheet_size, window_for(portrait, options), options.overlap_mm);
  L.paper_mm = portrait;
  if (options.allow_landscape) {
    const Vec2 landscape(portrait.y(), portrait.x());
    const Vec2 wl = window_for(landscape, options);
    if (wl.minCoeff() > 2.0 * options.overlap_mm && wl.x() >= options.scale_bar_mm + 60.0) {
      const Grid g = grid_for(L.sheet_size, wl, options.overlap_mm);
      if (g.rows * g.cols < grid.rows * grid.cols) {
        grid = g;
        L.paper_mm = landscape;
        L.landscape = true;
      }
    }
  }
  L.window_mm = window_for(L.paper_mm, options);
  L.window_corner_mm = Vec2(options.margin_mm, options.margin_mm);
  L.rows = grid.rows;
  L.cols = grid.cols;
  return grid;
}

void make_tiles(TemplateLayout& L, const Grid& grid) {
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) {
      TemplateTile t;
      t.row = r;
      t.col = c;
      t.origin = Vec2(grid.x[c], grid.y[r]);
      t.size = L.window_mm;
      t.label = row_letters(r) + std::to_string(c + 1);
      L.tiles.push_back(t);
    }
  }
}

// Registration crosses on the centre lines of the overlaps, three per shared edge.
void place_registration(TemplateLayout& L, const Grid& grid, double overlap_mm) {
  if (overlap_mm <= 0.0) return;
  for (int c = 0; c + 1 < grid.cols; ++c) {
    const double x = grid.x[c + 1] + 0.5 * overlap_mm;
    for (int r = 0; r < grid.rows; ++r)
      for (double f : {0.2, 0.5, 0.8})
        L.registration.emplace_back(x, grid.y[r] + f * L.window_mm.y());
  }
  for (int r = 0; r + 1 < grid.rows; ++r) {
    const double y = grid.y[r + 1] + 0.5 * overlap_mm;
    for (int c = 0; c < grid.cols; ++c)
      for (double f : {0.2, 0.5, 0.8})
        L.registration.emplace_back(grid.x[c] + f * L.window_mm.x(), y);
  }
}

// A mark at arc length s (parameter t): its sheet position and projected direction of travel.
CurveMark mark_at(const TemplateLayout& L, const ClosedBSpline& spline, const Projection& pr,
                  const SheetMap& to_sheet, double s, double t) {
  CurveMark k;
  k.arc_mm = s;
  k.t = t;
  k.at = to_sheet(pr(spline.evaluate(t)));
  const Vec3 d3 = spline.derivative(t, 1);
  const Vec2 d(d3.dot(L.axes.right), -d3.dot(L.axes.up));  // sheet y points down
  k.direction = d.norm() > 1e-3 * d3.norm() ? Vec2(d.normalized()) : Vec2(Vec2::Zero());
  return k;
}

// The start, the ticks (every tick_mm, labelled every label_mm) and the arrows.
void place_curve_marks(TemplateLayout& L, const ClosedBSpline& spline, const Projection& pr,
                       const SheetMap& to_sheet, const TemplateOptions& options) {
  const double length = L.length_mm;
  L.start = mark_at(L, spline, pr, to_sheet, 0.0, 0.0);
  L.start.label = "START";
  std::vector<double> s;
  const double eps = 1e-9 * std::max(1.0, length);
  for (int k = 1; k * options.tick_mm < length - eps; ++k) s.push_back(k * options.tick_mm);
  const Eigen::VectorXd t =
      spline.parameters_at_lengths(Eigen::Map<const Eigen::VectorXd>(s.data(), s.size()));
  const long per_label = std::lround(options.label_mm / options.tick_mm);
  for (std::size_t i = 0; i < s.size(); ++i) {
    CurveMark k = mark_at(L, spline, pr, to_sheet, s[i], t[static_cast<Eigen::Index>(i)]);
    if ((static_cast<long>(i) + 1) % per_label == 0) k.label = whole_mm(s[i]);
    L.ticks.push_back(k);
  }
  const int count = std::max(4, static_cast<int>(std::floor(length / options.arrow_mm)));
  Eigen::VectorXd sa(count);
  for (int j = 0; j < count; ++j) sa[j] = (j + 0.5) * length / count;
  const Eigen::VectorXd ta = spline.parameters_at_lengths(sa);
  for (int j = 0; j < count; ++j)
    L.arrows.push_back(mark_at(L, spline, pr, to_sheet, sa[j], ta[j]));
}

void place_point_marks(TemplateLayout& L, const TemplateInput& input, const Projection& pr,
                       const SheetMap& to_sheet) {
  for (std::size_t i = 0; i < input.contacts_mm.size(); ++i)
    L.contacts.push_back({to_sheet(pr(input.contacts_mm[i])), "C" + std::to_string(i + 1)});
  for (std::size_t i = 0; i < input.tight_spots_mm.size(); ++i)
    L.tight_spots.push_back({to_sheet(pr(input.tight_spots_mm[i])), "T" + std::to_string(i + 1)});
}

}  // namespace

Vec2 paper_size_mm(Paper paper) {
  return paper == Paper::kLetter ? Vec2(215.9, 279.4) : Vec2(210.0, 297.0);
}

void TemplateOptions::validate() const {
  auto finite_at_least = [](double v, double lo) { return std::isfinite(v) && v >= lo; };
  require(finite_at_least(margin_mm, 0.0), "template: margin_mm must be >= 0");
  require(finite_at_least(overlap_mm, 0.0), "template: overlap_mm must be >= 0");
  require(std::isfinite(tick_mm) && tick_mm > 0.0, "template: tick_mm must be > 0");
  require(std::isfinite(label_mm) && label_mm >= tick_mm &&
              std::abs(label_mm / tick_mm - std::round(label_mm / tick_mm)) < 1e-9,
          "template: label_mm must be a multiple of tick_mm");
  require(std::isfinite(scale_bar_mm) && scale_bar_mm > 0.0, "template: scale_bar_mm must be > 0");
  require(std::isfinite(arrow_mm) && arrow_mm > 0.0, "template: arrow_mm must be > 0");
  require(finite_at_least(pad_mm, 0.0), "template: pad_mm must be >= 0");
  require(finite_at_least(strip_mm, 12.0), "template: strip_mm must be >= 12");
  const Vec2 w = window_for(paper_size_mm(paper), *this);
  require(w.minCoeff() > 2.0 * overlap_mm && w.minCoeff() > 20.0,
          "template: margins, strip and overlap leave no room on the page (window " +
              format_fixed(w.x(), 2) + " x " + format_fixed(w.y(), 2) + " mm)");
  require(scale_bar_mm + 60.0 <= w.x(), "template: scale_bar_mm does not fit on the page");
}

const char* template_view_name(TemplateView view) {
  switch (view) {
    case TemplateView::kFront:
      return "front";
    case TemplateView::kSide:
      return "side";
    case TemplateView::kTop:
      return "top";
  }
  return "?";
}

ProjectionAxes template_axes(TemplateView view, const Vec3& up, const Vec3& front) {
  require(up.allFinite() && front.allFinite() && up.norm() > 0.0 && front.norm() > 0.0,
          "template: the up and front directions must be finite and non-zero");
  const Vec3 F = -front.normalized();
  Vec3 U = up.normalized();
  U -= U.dot(F) * F;
  require(U.norm() > 1e-3, "template: the up and front directions are parallel");
  U.normalize();
  const Vec3 R = U.cross(F);
  ProjectionAxes a;
  switch (view) {
    case TemplateView::kFront:
      a.right = R;
      a.up = U;
      break;
    case TemplateView::kSide:
      a.right = -F;
      a.up = U;
      break;
    case TemplateView::kTop:
      a.right = R;
      a.up = -F;
      break;
  }
  a.toward_viewer = a.right.cross(a.up);
  return a;
}

std::string TemplateLayout::page_label(int tile) const {
  const TemplateTile& t = tiles.at(tile);
  std::string s = std::string(template_view_name(view)) + " view \xe2\x80\x94 page " + t.label;
  if (num_pages() == 1) return s + " (1 page)";
  return s + " (row " + row_letters(t.row) + " of " + std::to_string(rows) + ", column " +
         std::to_string(t.col + 1) + " of " + std::to_string(cols) + ")";
}

TemplateLayout plan_template(const TemplateInput& input, TemplateView view,
                             const TemplateOptions& options) {
  check_input(input, options);
  const ClosedBSpline& spline = input.spline_mm;
  TemplateLayout L;
  L.view = view;
  L.axes = template_axes(view, input.up, input.front);
  L.title = input.title;
  L.length_mm = spline.length();
  require(L.length_mm > 0.0, "template: the wire has zero length");

  const Projection pr = project_wire(input, L.axes, L.length_mm);
  const SheetMap to_sheet = place_on_sheet(L, pr, spline, options);
  const Grid grid = choose_paper(L, options);
  make_tiles(L, grid);
  place_registration(L, grid, options.overlap_mm);
  place_curve_marks(L, spline, pr, to_sheet, options);
  place_point_marks(L, input, pr, to_sheet);

  const double strip_top = L.window_corner_mm.y() + L.window_mm.y();
  L.scale_bar_start = Vec2(L.window_corner_mm.x(), strip_top) + kBarAt;
  L.scale_bar_end = L.scale_bar_start + Vec2(options.scale_bar_mm, 0.0);
  return L;
}

}  // namespace ws

// Drawing the printable templates (templates.h) on a Canvas (template_drawing.h): the sheet of a
// view (title band, page edges, the wire and its marks), the strip under it and the pages.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wiresculpt/core/format.h"
#include "wiresculpt/export/template_drawing.h"

namespace ws::template_detail {

std::string Rgb::hex() const {
  auto h = [](double c) {
    const int v = std::clamp(static_cast<int>(std::lround(c * 255.0)), 0, 255);
    const char* d = "0123456789abcdef";
    return std::string{d[v / 16], d[v % 16]};
  };
  return "#" + h(r) + h(g) + h(b);
}

namespace {

// "+X", "-Z", or the rounded vector when it is not an axis.
std::string axis_name(const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(std::abs(v[i]) - 1.0) < 1e-6) {
      return std::string(v[i] > 0 ? "+" : "-") + char('X' + i);
    }
  }
  return "(" + format_fixed(v.x(), 2) + ", " + format_fixed(v.y(), 2) + ", " +
         format_fixed(v.z(), 2) + ")";
}

// Where the sheet goes on the canvas (page = sheet + shift) and which part of it is drawn: only
// what lies within `seen` (sheet coordinates, grown by 10 mm for labels), so a page of a tiled
// drawing holds its own part, not the whole sheet clipped.
struct SheetFrame {
  Vec2 shift = Vec2::Zero();
  Vec2 seen_lo = Vec2::Zero(), seen_hi = Vec2::Zero();
  Vec2 operator()(const Vec2& p) const { return p + shift; }
  bool seen(const Vec2& p) const {
    const Vec2 lo = seen_lo - Vec2::Constant(10.0), hi = seen_hi + Vec2::Constant(10.0);
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

// The title band, on the page where it starts only (elsewhere it would show as a cut fragment).
void draw_title_band(Canvas& c, const TemplateLayout& L, const TemplateOptions& o,
                     const SheetFrame& P) {
  const bool title_here = (Vec2(3.0, 12.0).array() >= P.seen_lo.array()).all() &&
                          (Vec2(3.0, 12.0).array() <= P.seen_hi.array()).all();
  if (!title_here) return;
  std::string head = std::string(template_view_name(L.view)) + " view, 1:1 in mm";
  if (!L.title.empty()) head = L.title + " \xe2\x80\x94 " + head;
  c.text(P({3.0, 5.5}), head, 3.6, Anchor::kStart, kBlack, true);
  const std::string axes = "Seen with right = " + axis_name(L.axes.right) +
                           ", up = " + axis_name(L.axes.up) + ". Wire length " +
                           whole_mm(L.length_mm) + " mm.";
  const std::string marks = "Ticks every " + whole_mm(o.tick_mm) + " mm of wire, numbered every " +
                            whole_mm(o.label_mm) + " mm from START; arrows show the direction.";
  c.text(P({3.0, 9.0}), axes, 2.4, Anchor::kStart, kGrey, false);
  c.text(P({3.0, 12.0}), marks, 2.4, Anchor::kStart, kGrey, false);
}

// Dashed lines at both edges of every overlap between pages.
void draw_overlap_edges(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  const Stroke edge{kLight, 0.2, 1.5};
  const double y0 = L.tiles.front().origin.y(), y1 = L.tiles.back().origin.y() + L.window_mm.y();
  const double x0 = L.tiles.front().origin.x(), x1 = L.tiles.back().origin.x() + L.window_mm.x();
  for (int col = 0; col + 1 < L.cols; ++col) {
    const double a = L.tiles[col + 1].origin.x(), b = L.tiles[col].origin.x() + L.window_mm.x();
    c.line(P({a, y0}), P({a, y1}), edge);
    c.line(P({b, y0}), P({b, y1}), edge);
  }
  for (int r = 0; r + 1 < L.rows; ++r) {
    const double a = L.tiles[(r + 1) * L.cols].origin.y();
    const double b = L.tiles[r * L.cols].origin.y() + L.window_mm.y();
    c.line(P({x0, a}), P({x1, a}), edge);
    c.line(P({x0, b}), P({x1, b}), edge);
  }
}

// The windows of the pages as dashed frames with their labels (the whole sheet only).
void draw_page_frames(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  const Stroke frame{kGrey, 0.3, 3.0};
  for (const TemplateTile& t : L.tiles) {
    c.rect(P(t.origin), P(t.origin + t.size), frame);
    // Inside the sheet even for the pages that stick out of it.
    const Vec2 at = t.origin.cwiseMax(Vec2(0.0, kHeadMm)) + Vec2(3.0, 6.0);
    c.text(P(at), "page " + t.label, 4.0, Anchor::kStart, kGrey, true);
  }
}

void draw_registration(Canvas& c, const TemplateLayout& L, const TemplateOptions& o,
                       const SheetFrame& P) {
  const double h = std::min(4.0, 0.4 * o.overlap_mm);
  const Stroke s{kBlack, 0.2, 0.0};
  for (const Vec2& r : L.registration) {
    if (!P.seen(r)) continue;
    c.line(P(r - Vec2(h, 0)), P(r + Vec2(h, 0)), s);
    c.line(P(r - Vec2(0, h)), P(r + Vec2(0, h)), s);
    c.circle(P(r), 0.45 * h, &s, nullptr);
  }
}

// The closed wire; where only part of it is seen, the pieces near the window, each from the
// point before it enters to the point after it leaves.
void draw_wire(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  const Stroke wire{kBlack, 0.35, 0.0};
  const int m = static_cast<int>(L.curve.size());
  std::vector<char> near(m);
  for (int i = 0; i < m; ++i) near[i] = P.seen(L.curve[i]);
  if (std::all_of(near.begin(), near.end(), [](char n) { return n != 0; })) {
    std::vector<Vec2> pts;
    for (const Vec2& p : L.curve) pts.push_back(P(p));
    c.polyline(pts, true, wire);
    return;
  }
  std::vector<Vec2> piece;
  for (int k = 0; k <= m; ++k) {
    const int i = k % m;
    const bool keep = near[i] || near[(i + 1) % m] || near[(i + m - 1) % m];
    if (keep) piece.push_back(P(L.curve[i]));
    if ((!keep || k == m) && !piece.empty()) {
      c.polyline(piece, false, wire);
      piece.clear();
    }
  }
}

// The nearer strand at a crossing, drawn again over a white gap.
void draw_crossings(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  for (const auto& [first, last] : L.over_runs) {
    if (!P.seen(L.curve[first]) && !P.seen(L.curve[last])) continue;
    std::vector<Vec2> run;
    for (int i = first; i <= last; ++i) run.push_back(P(L.curve[i]));
    c.polyline(run, false, Stroke{kWhite, 1.8, 0.0});
    c.polyline(run, false, Stroke{kBlack, 0.35, 0.0});
  }
}

// The unit normal n = d rotated by +90 degrees (sheet frame), or straight down for a zero d.
Vec2 left_of(const Vec2& d) { return d.isZero() ? Vec2(0, 1) : Vec2(-d.y(), d.x()); }

// Ticks across the wire (a small circle where it runs toward the viewer); labels on the side of
// the normal.
void draw_ticks(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  for (const CurveMark& k : L.ticks) {
    if (!P.seen(k.at)) continue;
    const bool big = !k.label.empty();
    if (k.direction.isZero()) {
      const Stroke s{kGrey, 0.25, 0.0};
      c.circle(P(k.at), big ? 1.2 : 0.7, &s, nullptr);
    } else {
      const Vec2 n = left_of(k.direction);
      const double half = big ? 2.6 : 1.5;
      c.line(P(k.at - half * n), P(k.at + half * n), Stroke{kGrey, big ? 0.3 : 0.22, 0.0});
    }
    if (big)
      c.text(P(k.at + 5.0 * left_of(k.direction) + Vec2(0, 0.9)), k.label, 2.6, Anchor::kMiddle,
             kGrey, false);
  }
}

void draw_arrows(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  for (const CurveMark& a : L.arrows) {
    if (!P.seen(a.at) || a.direction.isZero()) continue;
    const Vec2 d = a.direction, n(-d.y(), d.x());
    c.fill_polygon({P(a.at + 2.6 * d), P(a.at - 1.6 * d + 1.5 * n), P(a.at - 1.6 * d - 1.5 * n)},
                   kBlue);
  }
}

void draw_start(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  const CurveMark& s = L.start;
  const Stroke ring{kGreen, 0.35, 0.0};
  c.circle(P(s.at), 1.2, nullptr, &kGreen);
  c.circle(P(s.at), 2.6, &ring, nullptr);
  // On the side opposite the tick labels.
  c.text(P(s.at - 6.0 * left_of(s.direction) + Vec2(0, 1.1)), "START", 3.0, Anchor::kMiddle, kGreen,
         true);
}

void draw_point_marks(Canvas& c, const TemplateLayout& L, const SheetFrame& P) {
  for (const PointMark& m : L.contacts) {
    if (!P.seen(m.at)) continue;
    const Stroke s{kRed, 0.35, 0.0};
    c.circle(P(m.at), 3.5, &s, nullptr);
    c.text(P(m.at + Vec2(3.6, -3.6)), m.label, 3.0, Anchor::kStart, kRed, true);
  }
  for (const PointMark& t : L.tight_spots) {
    if (!P.seen(t.at)) continue;
    const Stroke s{kMagenta, 0.35, 0.0};
    c.rect(P(t.at - Vec2(2.5, 2.5)), P(t.at + Vec2(2.5, 2.5)), s);
    c.text(P(t.at + Vec2(3.4, 5.6)), t.label, 3.0, Anchor::kStart, kMagenta, true);
  }
}

// The drawing of a view in sheet coordinates, placed and cut by P; `page_frames` adds the
// pages' windows (the whole sheet).
void draw_sheet(Canvas& c, const TemplateLayout& L, const TemplateOptions& o, const SheetFrame& P,
                bool page_frames) {
  draw_title_band(c, L, o, P);
  if (page_frames || L.num_pages() > 1) draw_overlap_edges(c, L, P);
  if (page_frames && L.num_pages() > 1) draw_page_frames(c, L, P);
  draw_registration(c, L, o, P);
  draw_wire(c, L, P);
  draw_crossings(c, L, P);
  draw_ticks(c, L, P);
  draw_arrows(c, L, P);
  draw_start(c, L, P);
  draw_point_marks(c, L, P);
}

// Where a page sits among the others: a small grid at the right of the strip, this page filled.
void draw_page_map(Canvas& c, const TemplateLayout& L, const Vec2& corner, double width, int tile) {
  const double cw = std::min(5.0, 36.0 / L.cols), ch = std::min(3.5, 11.0 / L.rows);
  const Vec2 map0 = corner + Vec2(width - L.cols * cw - 1.0, 2.5);
  for (const TemplateTile& t : L.tiles) {
    const Vec2 lo = map0 + Vec2(t.col * cw, t.row * ch), hi = lo + Vec2(cw, ch);
    if (t.row * L.cols + t.col == tile)
      c.fill_polygon({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, kGrey);
    c.rect(lo, hi, Stroke{kBlack, 0.15, 0.0});
  }
}

// The strip below a page's window (or below the SVG's sheet): label, scale bar, page map.
// `corner` is the strip's top-left corner, `width` its width, `tile` the page or -1 (SVG).
void draw_strip(Canvas& c, const TemplateLayout& L, const TemplateOptions& o, const Vec2& corner,
                double width, int tile) {
  std::string label;
  if (tile >= 0) {
    label = L.page_label(tile);
  } else {
    label = std::string(template_view_name(L.view)) + " view \xe2\x80\x94 whole drawing (" +
            std::to_string(L.num_pages()) + (L.num_pages() == 1 ? " page" : " pages") +
            " in the PDF)";
  }
  c.text(corner + kLabelAt, label, 3.2, Anchor::kStart, kBlack, true);
  const Vec2 a = corner + kBarAt, b = a + Vec2(o.scale_bar_mm, 0.0);
  c.line(a, b, Stroke{kBlack, 0.6, 0.0});
  for (const Vec2& e : {a, b}) c.line(e - Vec2(0, 2.0), e + Vec2(0, 2.0), Stroke{kBlack, 0.3, 0.0});
  c.text(b + Vec2(4.0, 1.2), "this bar must measure " + whole_mm(o.scale_bar_mm) + " mm", 3.2,
         Anchor::kStart, kBlack, false);
  if (L.num_pages() > 1) draw_page_map(c, L, corner, width, tile);
}

// Which pages continue this one, written inside the window by its edges, between the
// registration crosses at 0.2 and 0.5 of each edge.
void draw_neighbour_names(Canvas& c, const TemplateLayout& L, const TemplateTile& t, const Vec2& lo,
                          const Vec2& hi) {
  auto neighbour = [&](int r, int col) { return L.tiles[r * L.cols + col].label; };
  const Vec2 mid = lo + 0.35 * (hi - lo);
  if (t.col + 1 < L.cols)
    c.text({hi.x() - 1.5, mid.y()}, neighbour(t.row, t.col + 1) + " \xe2\x86\x92", 3.0,
           Anchor::kEnd, kGrey, true);
  if (t.col > 0)
    c.text({lo.x() + 1.5, mid.y()}, "\xe2\x86\x90 " + neighbour(t.row, t.col - 1), 3.0,
           Anchor::kStart, kGrey, true);
  if (t.row > 0)
    c.text({mid.x(), lo.y() + 4.0}, "\xe2\x86\x91 " + neighbour(t.row - 1, t.col), 3.0,
           Anchor::kMiddle, kGrey, true);
  if (t.row + 1 < L.rows)
    c.text({mid.x(), hi.y() - 1.5}, "\xe2\x86\x93 " + neighbour(t.row + 1, t.col), 3.0,
           Anchor::kMiddle, kGrey, true);
}

}  // namespace

void draw_template_page(Canvas& canvas, const TemplateLayout& L, const TemplateOptions& o,
                        int tile) {
  const TemplateTile& t = L.tiles.at(tile);
  const Vec2 lo = L.window_corner_mm, hi = lo + L.window_mm;
  canvas.begin_clip(lo, hi);
  draw_sheet(canvas, L, o, SheetFrame{lo - t.origin, t.origin, t.origin + t.size}, false);
  draw_neighbour_names(canvas, L, t, lo, hi);
  canvas.end_clip();
  canvas.rect(lo, hi, Stroke{kLight, 0.2, 0.0});
  draw_strip(canvas, L, o, Vec2(lo.x(), hi.y()), L.window_mm.x(), tile);
}

void draw_template_sheet(Canvas& canvas, const TemplateLayout& L, const TemplateOptions& o) {
  draw_sheet(canvas, L, o, SheetFrame{Vec2::Zero(), Vec2::Zero(), L.sheet_size}, true);
  draw_strip(canvas, L, o, Vec2(L.window_corner_mm.x(), L.sheet_size.y()),
             L.sheet_size.x() - 2.0 * L.window_corner_mm.x(), -1);
}

}  // namespace ws::template_detail

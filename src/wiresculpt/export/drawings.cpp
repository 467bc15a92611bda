#include "wiresculpt/export/drawings.h"

#include <cmath>

#include "wiresculpt/export/svg.h"

namespace ws {

const char* feature_family_color(FeatureFamily family) {
  switch (family) {
    case FeatureFamily::kContours:
      return "#202020";
    case FeatureFamily::kSuggestive:
      return "#1f6fd1";
    case FeatureFamily::kRidges:
      return "#d62728";
    case FeatureFamily::kValleys:
      return "#2a9d3a";
    case FeatureFamily::kApparent:
      return "#8e44ad";
  }
  return "#000000";
}

ViewDirection side_view_of(const ViewDirection& main) {
  if (std::abs(main.elevation_deg) > 45.0) return ViewDirection{main.azimuth_deg, 0.0, "front"};
  double az = main.azimuth_deg + 90.0;
  while (az > 180.0) az -= 360.0;
  const std::string name = std::to_string(static_cast<int>(std::lround(az))) + ",0";
  // A preset's name where the direction is one.
  for (const char* preset : {"front", "right", "back", "left"}) {
    const ViewDirection p = parse_view(preset);
    if (std::abs(std::remainder(p.azimuth_deg - az, 360.0)) < 1e-9) return p;
  }
  return ViewDirection{az, 0.0, name};
}

namespace {

// Each feature line in its family's colour, split into runs of visible and hidden points (the
// hidden ones faint). `to_px` maps a model point into the picture.
template <class ToPx>
void draw_feature_lines(SvgDocument& doc, const TriMesh& mesh, const FeatureLines& lines,
                        const DepthImage& depth, double tol, const ToPx& to_px) {
  for (const FeatureLine& line : lines.lines) {
    std::vector<Vec2> run;
    bool run_visible = true;
    auto flush = [&] {
      if (run.size() >= 2)
        doc.polyline(run, feature_family_color(line.family), run_visible ? 1.8 : 1.0, false,
                     run_visible ? 1.0 : 0.25);
      run.clear();
    };
    for (const SurfacePoint& sp : line.points) {
      const Vec3 p = position(mesh, sp);
      const bool vis = depth.visible(p, tol);
      if (!run.empty() && vis != run_visible) {
        const Vec2 last = run.back();
        flush();
        run.push_back(last);
      }
      run_visible = vis;
      run.push_back(to_px(p));
    }
    flush();
  }
}

// Numbered dots (0-based, as in features.json), pale where hidden.
template <class ToPx>
void draw_sites(SvgDocument& doc, const LandmarkSet& sites, const DepthImage& depth, double tol,
                const ToPx& to_px) {
  for (std::size_t i = 0; i < sites.sites.size(); ++i) {
    const Vec3 p = sites.sites[i].position;
    const bool vis = depth.visible(p, tol);
    const Vec2 c = to_px(p);
    doc.circle(c, 7.5, vis ? "#ff8c1a" : "#ffd3a6", "#7a3d00", 1.0);
    doc.text(Vec2(c.x(), c.y() + 3.5), std::to_string(i), 9.5, "#000", "middle");
  }
}

// The families present, and the sites, in a row at height y.
void draw_legend(SvgDocument& doc, const FeatureLines& lines, double y) {
  double x = 12.0;
  for (FeatureFamily f :
       {FeatureFamily::kContours, FeatureFamily::kSuggestive, FeatureFamily::kRidges,
        FeatureFamily::kValleys, FeatureFamily::kApparent}) {
    if (lines.count(f) == 0) continue;
    doc.line(Vec2(x, y - 4), Vec2(x + 24, y - 4), feature_family_color(f), 2.5);
    const std::string name(feature_family_name(f));
    doc.text(Vec2(x + 30, y), name, 12, "#333");
    x += 40 + 8.0 * static_cast<double>(name.size());
  }
  doc.circle(Vec2(x + 6, y - 4), 6, "#ff8c1a", "#7a3d00", 1.0);
  doc.text(Vec2(x + 16, y), "landmark sites (faint: hidden)", 12, "#333");
}

}  // namespace

std::string features_svg(const TriMesh& mesh, const FeatureLines& lines, const LandmarkSet& sites,
                         std::span<const DrawingPanel> panels, double panel_size) {
  const double legend_h = 40.0, title_h = 28.0;
  SvgDocument doc(panel_size * static_cast<double>(panels.size()), panel_size + title_h + legend_h);
  const double tol = 2.0 * mean_edge_length(mesh);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const View& view = panels[k].view;
    auto proj = [&](const Vec3& p) { return project(view, p); };
    const std::vector<Polygon2> outline = silhouette_outline(mesh, proj);
    Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
    for (const auto& poly : outline)
      for (const Vec2& p : poly) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Fit2 fit(lo, hi, panel_size, panel_size, 24.0);
    const Vec2 shift(panel_size * static_cast<double>(k), title_h);
    auto to_px = [&](const Vec3& p) { return Vec2(fit(proj(p)) + shift); };

    std::vector<Polygon2> px_outline;
    for (const auto& poly : outline) {
      Polygon2 q;
      for (const Vec2& p : poly) q.push_back(fit(p) + shift);
      px_outline.push_back(std::move(q));
    }
    doc.polygons(px_outline, "#e4e4e4", "#9a9a9a", 1.0);
    doc.text(Vec2(shift.x() + panel_size / 2, 20), panels[k].title, 15, "#333", "middle");

    const DepthImage depth(mesh, proj, [&](const Vec3& p) { return view_depth(view, p); });
    draw_feature_lines(doc, mesh, lines, depth, tol, to_px);
    draw_sites(doc, sites, depth, tol, to_px);
  }
  draw_legend(doc, lines, panel_size + title_h + 24.0);
  return doc.str();
}

namespace {

// A panel's projection: the silhouette and the map from model to picture coordinates.
struct PanelFrame {
  const View* view = nullptr;
  std::vector<Polygon2> outline;  // in picture coordinates
  Fit2 fit{Vec2::Zero(), Vec2::Ones(), 1.0, 1.0, 0.0};
  Vec2 shift = Vec2::Zero();
  Vec2 to_px(const Vec3& p) const { return fit(project(*view, p)) + shift; }
};

PanelFrame frame_panel(const TriMesh& mesh, const View& view, const Eigen::MatrixX3d& extra,
                       double size, double margin) {
  PanelFrame f;
  f.view = &view;
  auto proj = [&](const Vec3& p) { return project(view, p); };
  std::vector<Polygon2> outline = silhouette_outline(mesh, proj);
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  for (const auto& poly : outline)
    for (const Vec2& p : poly) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (int i = 0; i < extra.rows(); ++i) {
    const Vec2 p = proj(extra.row(i).transpose());
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  f.fit = Fit2(lo, hi, size, size, margin);
  f.outline = std::move(outline);
  return f;
}

void draw_outline(SvgDocument& doc, const PanelFrame& f) {
  std::vector<Polygon2> px;
  for (const auto& poly : f.outline) {
    Polygon2 q;
    for (const Vec2& p : poly) q.push_back(f.fit(p) + f.shift);
    px.push_back(std::move(q));
  }
  doc.polygons(px, "#e6e6e6", "#a0a0a0", 0.8);
}

// The closed wire, split into visible and hidden runs, with its start and direction.
void draw_wire(SvgDocument& doc, const PanelFrame& f, const DepthImage& depth,
               const Eigen::MatrixX3d& pts, double tolerance, double width) {
  const int n = static_cast<int>(pts.rows());
  if (n < 2) return;
  std::vector<Vec2> run;
  bool run_visible = true;
  auto flush = [&] {
    if (run.size() >= 2)
      doc.polyline(run, run_visible ? "#a0161b" : "#d98a8c", run_visible ? width : 0.5 * width,
                   false, run_visible ? 1.0 : 0.55);
    run.clear();
  };
  for (int k = 0; k <= n; ++k) {
    const Vec3 p = pts.row(k % n).transpose();
    const bool vis = depth.visible(p, tolerance);
    if (!run.empty() && vis != run_visible) {
      const Vec2 last = run.back();
      flush();
      run.push_back(last);
    }
    run_visible = vis;
    run.push_back(f.to_px(p));
  }
  flush();
  // Start dot and an arrow a little way along the wire.
  const Vec2 s = f.to_px(pts.row(0).transpose());
  doc.circle(s, 2.2 * width, "#1b5fa0", "#ffffff", 0.8);
  const int k = std::min(n - 1, std::max(1, n / 40));
  const Vec2 a = f.to_px(pts.row(k).transpose());
  const Vec2 b = f.to_px(pts.row(std::min(n - 1, k + 1)).transpose());
  Vec2 d = b - a;
  if (d.norm() > 1e-9) {
    d.normalize();
    const Vec2 nrm(-d.y(), d.x());
    const double h = 4.0 * width;
    doc.polygons({{b, b - h * d + 0.5 * h * nrm, b - h * d - 0.5 * h * nrm}}, "#1b5fa0");
  }
}

}  // namespace

std::vector<std::string> candidate_svgs(const TriMesh& mesh, std::span<const WireDrawing> wires,
                                        std::span<const DrawingPanel> panels, double panel_size) {
  // The silhouettes and depth images depend on the view only: made once for all the wires.
  const Eigen::MatrixX3d none(0, 3);
  std::vector<PanelFrame> frames;
  std::vector<DepthImage> depths;
  frames.reserve(panels.size());
  depths.reserve(panels.size());
  for (const DrawingPanel& p : panels) {
    frames.push_back(frame_panel(mesh, p.view, none, panel_size, 18.0));
    const View* v = &p.view;
    depths.emplace_back(
        mesh, [v](const Vec3& q) { return project(*v, q); },
        [v](const Vec3& q) { return view_depth(*v, q); });
  }
  const double title_h = 44.0;
  const double tol = 2.0 * mean_edge_length(mesh);
  std::vector<std::string> out;
  for (const WireDrawing& wire : wires) {
    const double notes_h = 18.0 * static_cast<double>(wire.notes.size()) + 10.0;
    SvgDocument doc(panel_size * static_cast<double>(panels.size()),
                    panel_size + title_h + notes_h);
    doc.text(Vec2(10, 20), wire.title, 15, "#222");
    for (std::size_t k = 0; k < panels.size(); ++k) {
      PanelFrame f = frames[k];
      f.shift = Vec2(panel_size * static_cast<double>(k), title_h);
      draw_outline(doc, f);
      doc.text(Vec2(f.shift.x() + panel_size / 2, title_h - 4), panels[k].title, 13, "#444",
               "middle");
      draw_wire(doc, f, depths[k], wire.points, tol, 1.8);
    }
    for (std::size_t i = 0; i < wire.notes.size(); ++i)
      doc.text(Vec2(10, panel_size + title_h + 16 + 18.0 * static_cast<double>(i)), wire.notes[i],
               12, "#333");
    out.push_back(doc.str());
  }
  return out;
}

std::string candidate_svg(const TriMesh& mesh, const WireDrawing& wire,
                          std::span<const DrawingPanel> panels, double panel_size) {
  return candidate_svgs(mesh, std::span(&wire, 1), panels, panel_size).front();
}

std::string wires_overview_svg(const TriMesh& mesh, std::span<const WireDrawing> wires,
                               std::span<const View> views, int columns, double panel_size) {
  columns = std::max(1, columns);
  std::size_t max_notes = 0;
  for (const WireDrawing& w : wires) max_notes = std::max(max_notes, w.notes.size());
  const double cell_w = panel_size * static_cast<double>(views.size()) + 16.0;
  const double cell_h = panel_size + 24.0 + 15.0 * static_cast<double>(max_notes) + 12.0;
  const int rows = (static_cast<int>(wires.size()) + columns - 1) / columns;
  const int cols = std::min<int>(columns, std::max<int>(1, static_cast<int>(wires.size())));
  SvgDocument doc(cell_w * cols, cell_h * std::max(1, rows) + 30.0);
  doc.text(Vec2(10, 20), "Candidates in rank order (1 = best, smallest E)", 15, "#222");
  const double tol = 2.0 * mean_edge_length(mesh);
  // Silhouettes and depth images are the same for every wire: one per view.
  std::vector<PanelFrame> frames;
  std::vector<DepthImage> depths;
  for (const View& v : views) {
    Eigen::MatrixX3d all(0, 3);
    frames.push_back(frame_panel(mesh, v, all, panel_size, 10.0));
    depths.emplace_back(
        mesh, [&v](const Vec3& p) { return project(v, p); },
        [&v](const Vec3& p) { return view_depth(v, p); });
  }
  for (std::size_t i = 0; i < wires.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    const Vec2 origin(cell_w * c, 30.0 + cell_h * r);
    doc.add(SvgElement("rect")
                .attr("x", origin.x() + 3, 6)
                .attr("y", origin.y() + 3, 6)
                .attr("width", cell_w - 6, 6)
                .attr("height", cell_h - 6, 6)
                .attr("fill", "none")
                .attr("stroke", "#cccccc")
                .attr("rx", 6.0, 0));
    for (std::size_t k = 0; k < views.size(); ++k) {
      PanelFrame f = frames[k];
      f.shift = origin + Vec2(8.0 + panel_size * static_cast<double>(k), 4.0);
      draw_outline(doc, f);
      draw_wire(doc, f, depths[k], wires[i].points, tol, 1.3);
    }
    const double ty = origin.y() + panel_size + 20.0;
    doc.text(Vec2(origin.x() + 12, ty), wires[i].title, 13, "#222");
    for (std::size_t k = 0; k < wires[i].notes.size(); ++k)
      doc.text(Vec2(origin.x() + 12, ty + 15.0 * static_cast<double>(k + 1)), wires[i].notes[k], 11,
               "#444");
  }
  return doc.str();
}

}  // namespace ws

#include "wiresculpt/route/wire_edit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/route/surface_graph.h"

namespace ws {

namespace {

constexpr float kFarF = std::numeric_limits<float>::infinity();

std::string point_text(const Vec3& p) {
  return "(" + format_shortest(p.x()) + ", " + format_shortest(p.y()) + ", " +
         format_shortest(p.z()) + ")";
}

// A point given to an edit, on the surface: the nearest vertex of the closest surface point.
struct Snapped {
  int vertex = -1;
  Vec3 point = Vec3::Zero();  // the closest surface point itself
};

Snapped snap(const EditContext& ctx, const Vec3& p) {
  if (!p.allFinite()) throw OptionError("point", "point " + point_text(p) + " is not finite");
  const SurfacePoint sp = ctx.closest->closest(p);
  if (sp.face < 0) throw OptionError("point", "point: the surface has no face to snap to");
  Snapped s;
  s.point = position(*ctx.mesh, sp);
  const double d = (s.point - p).norm();
  if (d > ctx.max_point_distance)
    throw OptionError("point", "point " + point_text(p) + " is " + format_shortest(d) +
                                   " from the surface; it must be on the surface (within " +
                                   format_shortest(ctx.max_point_distance) + ")");
  int k = 0;
  sp.bary.maxCoeff(&k);
  s.vertex = ctx.mesh->F(sp.face, k);
  return s;
}

std::shared_ptr<const Eigen::VectorXf> piece_field(const EditContext& ctx,
                                                   const std::vector<int>& vertices) {
  std::vector<int> src = vertices;
  std::sort(src.begin(), src.end());
  src.erase(std::unique(src.begin(), src.end()), src.end());
  const Eigen::VectorXd d = ctx.heat->distance(std::span<const int>(src));
  return std::make_shared<const Eigen::VectorXf>(d.cast<float>());
}

// The heat distance to the pieces not in `skip` (indices into wire.pieces), plus `extra`.
Eigen::VectorXd distance_to_rest(const EditableWire& wire, std::span<const int> skip,
                                 const std::vector<const WirePiece*>& extra, int nv) {
  Eigen::VectorXf d = Eigen::VectorXf::Constant(nv, kFarF);
  auto fold = [&](const WirePiece& p) {
    for (const auto& f : p.distances) d = d.cwiseMin(*f);
  };
  for (int i = 0; i < wire.num_pieces(); ++i)
    if (std::find(skip.begin(), skip.end(), i) == skip.end()) fold(wire.pieces[i]);
  for (const WirePiece* p : extra) fold(*p);
  return d.cast<double>();
}

// The shortest warped route from `from` to the first reached of `targets`, with repulsion from
// `rest`. Returns the route (from first) and sets *reached to the index of the target reached.
std::vector<int> route(const EditContext& ctx, const Eigen::VectorXd& rest, int from,
                       std::span<const int> targets, int* reached) {
  const Eigen::VectorXd repulsion = repulsion_weights(rest, ctx.repulsion, ctx.mean_edge_length);
  const Warp warp{ctx.attraction, &repulsion};
  std::vector<int> target_of(ctx.mesh->num_vertices(), -1);
  for (int i = static_cast<int>(targets.size()) - 1; i >= 0; --i) target_of[targets[i]] = i;
  if (target_of[from] >= 0) {  // already there
    *reached = target_of[from];
    return {from};
  }
  const ShortestPathTree tree =
      warped_dijkstra(*ctx.graph, std::span(&from, 1), warp, target_of, 1);
  if (tree.settled_targets.empty())
    throw OptionError("point",
                      "point: it cannot be reached on the surface from the wire (another "
                      "component?)");
  *reached = target_of[tree.settled_targets.front()];
  return trace_path(tree, tree.settled_targets.front());
}

// Where a piece's route ends: the entry of its site edge, or its via point.
int entry_vertex(const WirePiece& p) { return p.vertices[p.edge_begin]; }

// A piece made of a route and the tail of `target` from its entry (its site edge, or nothing).
WirePiece piece_to(const std::vector<int>& route_vertices, const WirePiece& target) {
  WirePiece p;
  p.vertices = route_vertices;
  p.edge_begin = static_cast<int>(p.vertices.size()) - 1;
  p.vertices.insert(p.vertices.end(), target.vertices.begin() + target.edge_begin + 1,
                    target.vertices.end());
  p.site = target.site;
  p.pin = target.pin;
  return p;
}

// The piece nearest to vertex v (by heat distance), never a locked one: throws naming it.
int nearest_piece(const EditableWire& wire, int v) {
  int best = -1;
  float best_d = kFarF;
  for (int i = 0; i < wire.num_pieces(); ++i)
    for (const auto& f : wire.pieces[i].distances)
      if ((*f)[v] < best_d) best_d = (*f)[v], best = i;
  if (best < 0) throw Error("wire edit: the wire's pieces have no distance fields");
  if (wire.pieces[best].locked) {
    const int k = (best - wire.start_piece + wire.num_pieces()) % wire.num_pieces();
    throw OptionError("point", "point: the nearest piece of the wire (" + std::to_string(k) +
                                   ") is locked; unlock it first");
  }
  return best;
}

// Replaces piece k by `a` then `b` and keeps the start where it was along the wire.
EditableWire split_piece(const EditableWire& wire, int k, WirePiece a, WirePiece b) {
  EditableWire out = wire;
  const WirePiece& old = wire.pieces[k];
  if (wire.start_piece == k) {
    if (wire.start_offset >= old.edge_begin) {  // the start was on the site edge: it stays there
      out.start_offset = b.edge_begin + (wire.start_offset - old.edge_begin);
      out.start_piece = k + 1;
    } else {
      out.start_offset = 0;
    }
  } else if (wire.start_piece > k) {
    ++out.start_piece;
  }
  out.pieces[k] = std::move(a);
  out.pieces.insert(out.pieces.begin() + k + 1, std::move(b));
  return out;
}

// Re-routes the way of piece k through vertex `via` (pinned at `pin`), or through a new site.
EditableWire reroute_through(const EditableWire& wire, const EditContext& ctx, int k,
                             WirePiece first_target) {
  const WirePiece& old = wire.pieces[k];
  const int nv = ctx.mesh->num_vertices();
  const int skip[] = {k};
  const Eigen::VectorXd rest = distance_to_rest(wire, skip, {}, nv);
  // The way to the new target; a site edge may be entered at either end.
  std::vector<int> ends = {first_target.vertices[first_target.edge_begin]};
  if (first_target.site >= 0) ends.push_back(first_target.vertices.back());
  int reached = 0;
  const std::vector<int> way_a = route(ctx, rest, old.vertices.front(), ends, &reached);
  if (reached == 1) {  // entered at the far end: walk the site edge the other way
    std::reverse(first_target.vertices.begin() + first_target.edge_begin,
                 first_target.vertices.end());
  }
  WirePiece a = piece_to(way_a, first_target);
  a.distances = {piece_field(ctx, a.vertices)};
  // The way on, to where the old piece went (its site edge entered at the same end as before, so
  // the next piece still starts where it did).
  const Eigen::VectorXd rest_b = distance_to_rest(wire, skip, {&a}, nv);
  const int target[] = {entry_vertex(old)};
  const std::vector<int> way_b = route(ctx, rest_b, a.vertices.back(), target, &reached);
  WirePiece b = piece_to(way_b, old);
  b.distances = {piece_field(ctx, b.vertices)};
  return split_piece(wire, k, std::move(a), std::move(b));
}

int active_sites(const EditableWire& wire) {
  int n = 0;
  for (const WirePiece& p : wire.pieces) n += p.site >= 0;
  return n;
}

}  // namespace

FlatWire flatten(const EditableWire& wire, const TriMesh& mesh) {
  FlatWire f;
  const int n = wire.num_pieces();
  if (n == 0) return f;
  auto push = [&](const WirePiece& p, int from, int to, int position) {
    for (int i = from; i < to; ++i) {
      f.vertices.push_back(p.vertices[i]);
      f.piece_of.push_back(position);
      if (p.pin && i == p.edge_begin) f.pins.push_back(static_cast<int>(f.vertices.size()) - 1);
    }
  };
  const WirePiece& first = wire.pieces[wire.start_piece];
  push(first, wire.start_offset, static_cast<int>(first.vertices.size()), 0);
  for (int k = 1; k < n; ++k) {
    const WirePiece& p = wire.pieces[wire.piece_at(k)];
    push(p, 1, static_cast<int>(p.vertices.size()), k);
  }
  push(first, 1, wire.start_offset + 1, 0);  // closes the loop at the start
  for (int k = 0; k < n; ++k)
    if (wire.pieces[wire.piece_at(k)].site >= 0)
      f.site_order.push_back(wire.pieces[wire.piece_at(k)].site);
  // Points: the closing vertex is not repeated; a pinned vertex sits at its pin.
  const int m = static_cast<int>(f.vertices.size()) - 1;
  f.points.resize(std::max(m, 0), 3);
  for (int i = 0; i < m; ++i) f.points.row(i) = mesh.V.row(f.vertices[i]);
  std::erase_if(f.pins, [m](int i) { return i >= m; });
  for (int i : f.pins) {
    const WirePiece& p = wire.pieces[wire.piece_at(f.piece_of[i])];
    f.points.row(i) = p.pin->transpose();
  }
  f.piece_of.resize(std::max(m, 0));
  for (int i = 0; i < m; ++i) f.length += (f.points.row((i + 1) % m) - f.points.row(i)).norm();
  return f;
}

EditableWire editable_wire(const WirePath& path, const std::vector<Landmark>& landmarks,
                           const std::vector<SiteEdge>& edges, int num_fixed_runs) {
  const int n_sites = static_cast<int>(landmarks.size());
  if (static_cast<int>(edges.size()) != n_sites + num_fixed_runs)
    throw Error("editable_wire: one site edge per site and fixed run is needed");
  EditableWire w;
  for (int i = 0; i < n_sites; ++i) w.sites.push_back({landmarks[i], edges[i], false});
  const std::vector<int>& v = path.vertices;
  const int pieces = static_cast<int>(path.piece_ends.size());
  auto slice = [&](int a, int b) { return std::vector<int>(v.begin() + a, v.begin() + b + 1); };
  // The search's pieces: the start's site edge, one per site, the closing way.
  for (int k = 0; k < pieces; ++k) {
    const int begin = k == 0 ? 0 : path.piece_ends[k - 1];
    const int end = path.piece_ends[k];
    const int edge = path.piece_edge_begins[k];
    const int site = k < static_cast<int>(path.site_order.size()) ? path.site_order[k] : -1;
    const auto field = path.piece_distances[k];
    if (site >= n_sites) {  // a fixed run: the way to it, then the run itself, locked
      if (edge > begin)
        w.pieces.push_back(WirePiece{slice(begin, edge), edge - begin, -1, {}, false, {field}});
      // The search's field covers way and run; it stays with the way (so the energy is the
      // search's), and the run has one only when there is no way before it.
      WirePiece run{slice(edge, end), end - edge, -1, {}, true, {}};
      if (edge == begin) run.distances = {field};
      w.pieces.push_back(std::move(run));
      continue;
    }
    w.pieces.push_back(WirePiece{slice(begin, end), edge - begin, site, {}, false, {field}});
  }
  // Merge the closing way into the start's piece when the start is a site (not a locked run).
  WirePiece& start = w.pieces.front();
  WirePiece closing = w.pieces.back();
  if (w.pieces.size() >= 2 && start.site >= 0 && closing.site < 0 && !closing.locked) {
    WirePiece merged = closing;
    merged.edge_begin = static_cast<int>(closing.vertices.size()) - 1;
    merged.vertices.insert(merged.vertices.end(), start.vertices.begin() + 1, start.vertices.end());
    merged.site = start.site;
    merged.distances.insert(merged.distances.end(), start.distances.begin(), start.distances.end());
    w.pieces.back() = std::move(merged);
    w.pieces.erase(w.pieces.begin());
    w.start_piece = w.num_pieces() - 1;
    w.start_offset = w.pieces.back().edge_begin;
  }
  return w;
}

EditableWire add_site(const EditableWire& wire, const EditContext& ctx, const Vec3& point) {
  const Snapped s = snap(ctx, point);
  for (const WireSite& site : wire.sites)
    if (!site.removed && site.landmark.vertex == s.vertex)
      throw OptionError("point", "point " + point_text(point) + ": there is a site there already");
  const int k = nearest_piece(wire, s.vertex);
  WireSite site;
  site.landmark.vertex = s.vertex;
  site.landmark.position = ctx.mesh->vertex(s.vertex);
  site.landmark.user_added = true;
  const int sv[] = {s.vertex};
  site.edge = make_site_edges(*ctx.mesh, *ctx.graph, sv, ctx.across, ctx.site_edge_length).front();
  WirePiece target;
  target.vertices = site.edge.a_to_b;
  target.edge_begin = 0;
  target.site = static_cast<int>(wire.sites.size());
  EditableWire with_site = wire;
  with_site.sites.push_back(site);
  return reroute_through(with_site, ctx, k, std::move(target));
}

EditableWire remove_site(const EditableWire& wire, const EditContext& ctx, int site) {
  if (site < 0 || site >= static_cast<int>(wire.sites.size()) || wire.sites[site].removed)
    throw OptionError("site", "site " + std::to_string(site) +
                                  " does not exist (the wire's sites are 0 to " +
                                  std::to_string(wire.sites.size() - 1) + ", less those removed)");
  int k = -1;
  for (int i = 0; i < wire.num_pieces(); ++i)
    if (wire.pieces[i].site == site) k = i;
  if (k < 0) throw OptionError("site", "site " + std::to_string(site) + " is not on the wire");
  if (active_sites(wire) <= 2)
    throw OptionError("site",
                      "site " + std::to_string(site) +
                          ": a wire needs at least two sites; add one before removing this");
  const int n = wire.num_pieces(), k1 = (k + 1) % n;
  if (wire.pieces[k].locked || wire.pieces[k1].locked)
    throw OptionError("site",
                      "site " + std::to_string(site) + " is on a locked piece; unlock it first");
  const int skip[] = {k, k1};
  const Eigen::VectorXd rest = distance_to_rest(wire, skip, {}, ctx.mesh->num_vertices());
  int reached = 0;
  const int target[] = {entry_vertex(wire.pieces[k1])};
  const std::vector<int> way = route(ctx, rest, wire.pieces[k].vertices.front(), target, &reached);
  WirePiece joined = piece_to(way, wire.pieces[k1]);
  joined.distances = {piece_field(ctx, joined.vertices)};

  EditableWire out = wire;
  out.sites[site].removed = true;
  out.pieces.clear();
  int joined_at = -1;
  std::vector<int> new_index(n, -1);
  for (int i = 0; i < n; ++i) {
    if (i == k1) continue;
    new_index[i] = static_cast<int>(out.pieces.size());
    if (i == k) {
      joined_at = new_index[i];
      out.pieces.push_back(joined);
    } else {
      out.pieces.push_back(wire.pieces[i]);
    }
  }
  if (wire.start_piece == k || wire.start_piece == k1) {
    out.start_piece = joined_at;
    out.start_offset = joined.edge_begin;
  } else {
    out.start_piece = new_index[wire.start_piece];
  }
  return out;
}

EditableWire drag_through(const EditableWire& wire, const EditContext& ctx, const Vec3& point) {
  const Snapped s = snap(ctx, point);
  const int k = nearest_piece(wire, s.vertex);
  WirePiece via;
  via.vertices = {s.vertex};
  via.edge_begin = 0;
  via.pin = s.point;
  return reroute_through(wire, ctx, k, std::move(via));
}

EditableWire set_locked(const EditableWire& wire, std::span<const int> pieces, bool locked) {
  if (pieces.empty()) throw OptionError("pieces", "pieces: give at least one piece");
  EditableWire out = wire;
  for (int k : pieces) {
    if (k < 0 || k >= wire.num_pieces())
      throw OptionError("pieces", "piece " + std::to_string(k) +
                                      " does not exist (the wire has pieces 0 to " +
                                      std::to_string(wire.num_pieces() - 1) + ")");
    out.pieces[wire.piece_at(k)].locked = locked;
  }
  return out;
}

EditableWire move_start(const EditableWire& wire, const TriMesh& mesh, double arc) {
  if (!std::isfinite(arc)) throw OptionError("arc", "arc must be a finite length");
  const FlatWire f = flatten(wire, mesh);
  const int m = static_cast<int>(f.points.rows());
  if (m == 0 || !(f.length > 0.0)) return wire;
  double target = std::fmod(arc, f.length);
  if (target < 0.0) target += f.length;
  // The path vertex nearest to that arc length.
  int best = 0;
  double s = 0.0, best_d = std::abs(target);
  for (int i = 1; i <= m; ++i) {
    s += (f.points.row(i % m) - f.points.row(i - 1)).norm();
    const double d = std::abs(s - target);
    if (d < best_d) best_d = d, best = i % m;
  }
  // Its piece and offset: count along the flattened order.
  EditableWire out = wire;
  int i = 0;
  for (int k = 0; k < wire.num_pieces(); ++k) {
    const int p = wire.piece_at(k);
    const int len = static_cast<int>(wire.pieces[p].vertices.size());
    const int from = k == 0 ? wire.start_offset : 1;
    const int count = len - from;
    if (best < i + count) {
      out.start_piece = p;
      out.start_offset = from + (best - i);
      return out;
    }
    i += count;
  }
  // In the head of the start piece (before the old start).
  out.start_offset = best - i + 1;
  return out;
}

std::vector<std::vector<int>> locked_runs(const EditableWire& wire) {
  std::vector<std::vector<int>> runs;
  const int n = wire.num_pieces();
  if (n == 0) return runs;
  // Begin at a piece after an unlocked one, so a run is never cut in two by the loop's seam.
  int first = 0;
  while (first < n && wire.pieces[(first + n - 1) % n].locked) ++first;
  if (first == n) {  // everything locked: the whole loop is one run
    std::vector<int> all;
    for (int k = 0; k < n; ++k) {
      const auto& v = wire.pieces[k].vertices;
      all.insert(all.end(), v.begin() + (all.empty() ? 0 : 1), v.end());
    }
    runs.push_back(std::move(all));
    return runs;
  }
  std::vector<int> run;
  for (int j = 0; j < n; ++j) {
    const WirePiece& p = wire.pieces[(first + j) % n];
    if (!p.locked) {
      if (!run.empty()) runs.push_back(std::move(run)), run.clear();
      continue;
    }
    run.insert(run.end(), p.vertices.begin() + (run.empty() ? 0 : 1), p.vertices.end());
  }
  if (!run.empty()) runs.push_back(std::move(run));
  return runs;
}

}  // namespace ws

// Editing a chosen wire on the surface (docs/method.md §9): the wire as a cycle of pieces, each a
// route on the warped surface ending at a landmark's site edge or at a via point (a point the user
// dragged the wire through), and the edits that re-route only the pieces they touch: add a site,
// remove a site, drag through a point, lock and unlock pieces, move the start.
//
// Every edit is a pure function: it returns a new wire and leaves its argument as it was; pieces
// it does not touch are copied unchanged (their vertices and distance fields are shared). An edit
// that cannot be done throws OptionError naming what was wrong ("point", "site", "pieces") and
// returns nothing. Routes use the same warping as the search: attraction to the feature lines
// and repulsion from the rest of the wire (the heat distance to every other piece).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/landmarks/landmarks.h"
#include "wiresculpt/mesh/closest_point.h"
#include "wiresculpt/mesh/surface_graph.h"
#include "wiresculpt/route/search.h"

namespace ws {

// One piece of a wire: the way from the previous piece's end, then (optionally) a site edge.
struct WirePiece {
  std::vector<int> vertices;  // working-mesh vertices; front() is the previous piece's back()
  int edge_begin = 0;       // vertices[edge_begin..] is the site edge (edge_begin = size - 1: none)
  int site = -1;            // index into EditableWire::sites; -1: a via point or the closing way
  std::optional<Vec3> pin;  // at a via point: the surface point the wire passes through exactly
  bool locked = false;      // kept by later edits and by a regeneration
  // The heat distance to the piece, per vertex (usually one field; a piece made of two pieces of
  // the search keeps both, so the wire's energy is the search's exactly).
  std::vector<std::shared_ptr<const Eigen::VectorXf>> distances;
};

// A landmark of an edited wire: the landmarks of the set, then the ones the user added.
struct WireSite {
  Landmark landmark;
  SiteEdge edge;         // as the search laid it (or as an edit laid it for an added site)
  bool removed = false;  // removed by an edit; indices of the others stay as they were
};

struct EditableWire {
  std::vector<WirePiece>
      pieces;  // a cycle: pieces[k].vertices.front() == pieces[k-1].vertices.back()
  std::vector<WireSite> sites;
  int start_piece = 0;  // the wire starts at pieces[start_piece].vertices[start_offset]
  int start_offset = 0;

  int num_pieces() const { return static_cast<int>(pieces.size()); }
  // The piece at position `k` counted from the one holding the start (k = 0), the order in which
  // front ends number pieces.
  int piece_at(int k) const { return (start_piece + k) % num_pieces(); }
};

// The flattened wire: the closed vertex path from the start, and per piece (in the order counted
// from the start; the start piece is cut in two, its head closes the loop) where it ends.
struct FlatWire {
  std::vector<int> vertices;    // vertices.front() == vertices.back()
  Eigen::MatrixX3d points;      // positions of vertices (closing point not repeated), pins exact
  std::vector<int> pins;        // indices into points of the via points
  std::vector<int> site_order;  // sites in visiting order from the start
  std::vector<int> piece_of;    // per point (same rows as points): position of its piece from start
  double length = 0.0;          // of the polyline through points
};
FlatWire flatten(const EditableWire& wire, const TriMesh& mesh);

// What edits route with: the working mesh and its graph, the heat method for distance fields, the
// attraction weights and the repulsion of the search, the site-edge direction and length.
struct EditContext {
  const TriMesh* mesh = nullptr;
  const SurfaceGraph* graph = nullptr;
  const HeatGeodesics* heat = nullptr;
  const ClosestPointQuery* closest = nullptr;  // on *mesh, for snapping points
  const Eigen::VectorXd* attraction = nullptr;
  RepulsionOptions repulsion;
  Vec3 across = Vec3::UnitX();    // the view's right vector (site edges lie along it)
  double site_edge_length = 0.0;  // in mesh units
  double mean_edge_length = 0.0;
  // A point given to an edit must lie within this distance of the surface (mesh units).
  double max_point_distance = 0.0;
};

// The wire of a search result: its pieces (the closing way and the start's site edge merged into
// the piece holding the start), its sites from `landmarks` (and, past them, the search's fixed runs
// as locked pieces), with `edges` the search's site edges in the same order.
EditableWire editable_wire(const WirePath& path, const std::vector<Landmark>& landmarks,
                           const std::vector<SiteEdge>& edges, int num_fixed_runs);

// The edits. `k`, `pieces` count pieces from the start as piece_at does.
EditableWire add_site(const EditableWire& wire, const EditContext& ctx, const Vec3& point);
EditableWire remove_site(const EditableWire& wire, const EditContext& ctx, int site);
EditableWire drag_through(const EditableWire& wire, const EditContext& ctx, const Vec3& point);
EditableWire set_locked(const EditableWire& wire, std::span<const int> pieces, bool locked);
// Moves the start by `arc` along the wire (mesh units; negative goes back; taken modulo the
// length) to the nearest vertex of the path.
EditableWire move_start(const EditableWire& wire, const TriMesh& mesh, double arc);

// The locked pieces as runs of consecutive vertices (neighbouring locked pieces joined), for a
// search that must keep them (SearchInput::fixed_runs).
std::vector<std::vector<int>> locked_runs(const EditableWire& wire);

}  // namespace ws

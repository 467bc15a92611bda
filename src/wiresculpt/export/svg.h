// A small SVG writer and the model's silhouette as outline polygons, for the pictures the tool
// writes (feature lines over the silhouette, candidate wires, templates).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

using Polygon2 = std::vector<Vec2>;

// An SVG document in user units (y down, as SVG has it). Coordinates are written with 2 decimals.
class SvgDocument {
 public:
  SvgDocument(double width, double height, std::string background = "#ffffff");
  // Physical size for printing: width_mm x height_mm, with the same user-unit viewBox.
  void set_physical_size_mm(double width_mm, double height_mm);

  void polyline(const std::vector<Vec2>& points, const std::string& stroke, double width,
                bool closed = false, double opacity = 1.0);
  // Filled polygons as one path with the even-odd rule (holes work).
  void polygons(const std::vector<Polygon2>& polys, const std::string& fill,
                const std::string& stroke = "none", double stroke_width = 0.0);
  void circle(const Vec2& c, double r, const std::string& fill, const std::string& stroke = "none",
              double stroke_width = 0.0);
  void line(const Vec2& a, const Vec2& b, const std::string& stroke, double width);
  void text(const Vec2& at, const std::string& s, double size, const std::string& fill = "#000",
            const std::string& anchor = "start");
  // Raw SVG markup (a <g>, a <title>): the caller is responsible for it being well-formed.
  void raw(const std::string& markup);
  std::string str() const;

 private:
  double width_, height_;
  std::string size_attrs_;
  std::string background_;
  std::string body_;
};

// Escapes &, <, >, " and ' for SVG text and attributes.
std::string xml_escape(const std::string& s);

// The outline of the mesh's projection under `project` (any 3D -> 2D map), as closed polygons in
// the projected coordinates: the projected triangles are rasterised on a grid of `raster` cells
// along the longer side, and the grid's boundary is traced (marching squares) and simplified to
// a tolerance of half a cell. Holes (as between an animal's legs) come out as separate loops.
std::vector<Polygon2> silhouette_outline(const TriMesh& mesh,
                                         const std::function<Vec2(const Vec3&)>& project,
                                         int raster = 600);

// A depth image of the mesh under a projection, for drawing only what is visible: `project`
// gives image coordinates and `depth` the distance from the camera (larger = farther). Cells of
// the grid keep the nearest surface depth at their centre.
class DepthImage {
 public:
  DepthImage(const TriMesh& mesh, const std::function<Vec2(const Vec3&)>& project,
             const std::function<double(const Vec3&)>& depth, int raster = 400);
  // True when p is not behind the surface by more than `tolerance` (depth units) in at least one
  // of the 3x3 cells around p's cell (lines on the surface straddle cells, and along the
  // silhouette the depth jumps between neighbouring cells).
  bool visible(const Vec3& p, double tolerance) const;

 private:
  std::function<Vec2(const Vec3&)> project_;
  std::function<double(const Vec3&)> depth_;
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;
  int w_ = 0, h_ = 0;
  std::vector<float> z_;
};

// Maps a 2D box [min, max] into a w x h rectangle with a margin, keeping the aspect ratio and
// flipping y (so +y in the projection is up in the picture).
struct Fit2 {
  Vec2 min, max;
  double scale = 1.0;
  Vec2 offset = Vec2::Zero();
  double height = 0.0;
  Fit2(const Vec2& lo, const Vec2& hi, double w, double h, double margin);
  Vec2 operator()(const Vec2& p) const;
};

}  // namespace ws

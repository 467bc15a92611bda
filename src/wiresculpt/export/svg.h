// The one SVG writer of the project, and the model's silhouette and depth image for the pictures
// it draws (feature lines over the silhouette, candidate wires, templates, curve files).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "wiresculpt/core/types.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

using Polygon2 = std::vector<Vec2>;

// One SVG element: its tag and its attributes, written in the order they are added. Numbers are
// written with a fixed number of decimals (2 by default, 0.01 user unit), independent of the C
// locale (core/format.h); text values are escaped.
class SvgElement {
 public:
  explicit SvgElement(std::string_view tag);
  SvgElement& attr(std::string_view name, std::string_view value);
  SvgElement& attr(std::string_view name, double value, int decimals = 2);
  // points="x,y x,y ..." (2 decimals), for <polyline> and <polygon>.
  SvgElement& points(const std::vector<Vec2>& pts);

  // "<tag a="v" .../>" and "<tag a="v" ...>text</tag>" (text escaped), each with a newline.
  std::string str() const;
  std::string str(std::string_view text) const;

 private:
  std::string tag_;
  std::string attrs_;  // " a=\"v\"" for each attribute
};

// An SVG document in user units (y down, as SVG has it). The drawing calls below write
// coordinates with 2 decimals; add() writes any element built with SvgElement.
class SvgDocument {
 public:
  SvgDocument(double width, double height, std::string background = "#ffffff");
  // Physical size for printing: width_mm x height_mm, with the same user-unit viewBox.
  void set_physical_size_mm(double width_mm, double height_mm);
  // A <title>, written first, before the background.
  void set_title(std::string title);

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
  // An element without content, or with `text` (escaped) as its content.
  void add(const SvgElement& element);
  void add(const SvgElement& element, std::string_view text);
  std::string str() const;

 private:
  double width_, height_;
  std::string size_attrs_;
  std::string title_;
  std::string background_;
  std::string body_;
};

// Escapes &, <, >, " and ' for SVG text and attributes.
std::string xml_escape(std::string_view s);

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

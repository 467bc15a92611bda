// The studio's viewport drawing (OpenGL 3.3 core): the model shaded, feature lines, landmark
// sites, the wire as a lit tube (ws::make_tube) and its markers. Geometry comes from the session's
// snapshot; nothing here computes anything the library has.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "actions.h"

namespace ws::studio {

// The camera's matrices for a viewport of w x h pixels, from make_view (features/view.h), so the
// picture is the one the library's "AZ,EL" view means.
struct CameraMatrices {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f view_projection() const { return projection * view; }
  Vec3 eye = Vec3::Zero();
  Vec3 right = Vec3::UnitX(), up = Vec3::UnitY();
  Vec3 forward_to_eye = Vec3::UnitZ();  // unit, from the target toward the eye
  double radius = 1.0;
};
CameraMatrices camera_matrices(const Camera& camera, const SessionSnapshot* snapshot, UpAxis up,
                               int width, int height);

struct DrawOptions {
  bool feature_lines = true;
  bool sites = true;
  bool wire = true;
  bool markers = true;
  double tube_radius = 0.0;  // model units; 0: 0.25 of the mean edge length
  int highlight_piece = -1;  // a piece (counted from the start) drawn brighter; -1: none
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws into the current framebuffer's viewport (x, y, w, h in framebuffer pixels).
  void draw(const Published& state, const CameraMatrices& cam, const DrawOptions& options);
  // The frame buffer as RGB rows from the top, w x h.
  static std::vector<unsigned char> read_pixels(int width, int height);
  // The depth at a pixel of the viewport (x0 its left edge in the framebuffer; x, y within it,
  // y from the top) turned into a world point; nothing when the pixel shows the background.
  static std::optional<Vec3> pick(const CameraMatrices& cam, int x0, int width, int height,
                                  double x, double y);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes RGB rows (from the top) as a PNG file, atomically. Throws OutputError.
void write_png(const std::filesystem::path& file, const std::vector<unsigned char>& rgb,
               int width, int height);

}  // namespace ws::studio

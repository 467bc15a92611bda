// An independent reading of the bend list: bends.csv and steps.md parsed from their text and
// replayed by the conventions docs/fabricate.md states (its own code, not fabricate/bends.cpp),
// and the wire's centre line read from wire.obj, so that tests can compare the two.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "wiresculpt/core/types.h"

namespace ws::test {

struct BendRow {
  int step = 0;
  double arc = 0.0, feed = 0.0, rotate = 0.0, bend = 0.0;  // mm and degrees, as written
};

// The rows of bends.csv (header checked), the last being the final feed. Adds a gtest failure for
// a malformed line.
std::vector<BendRow> parse_bends_csv(const std::string& text);
// The same figures from steps.md's table (rounded there); the last row's turn and bend are 0.
std::vector<BendRow> parse_steps_md(const std::string& text);

// The documented replay: feed along d; turn the reference normal n about d by rotate (right
// hand); bend d towards n by bend; n follows. Returns the start and the point after every feed.
std::vector<Vec3> replay_rows(const std::vector<BendRow>& rows, Vec3 start, Vec3 direction,
                              Vec3 normal);

// The polyline of wire.obj (its `l` elements chained), in mm.
Eigen::MatrixX3d read_obj_polyline(const std::filesystem::path& obj);

// Largest distance from the replayed polyline (its vertices and `per_segment` points on each
// segment) to the closed polyline `curve`, and from `curve`'s points to the replayed polyline:
// the two-sided (Hausdorff) distance between the strand and the curve.
struct ReplayDistance {
  double strand_to_curve = 0.0;
  double curve_to_strand = 0.0;
  int worst_step = -1;  // the step whose segment or end is farthest from the curve
};
ReplayDistance replay_distance(const std::vector<Vec3>& strand, const Eigen::MatrixX3d& curve,
                               int per_segment = 8);

}  // namespace ws::test

// The fabrication pack (docs/method.md §10): one chosen wire at real size and every file a maker
// needs, written into a folder. The CLI's `fabricate`, `generate --fabricate`, `serve` and the
// studio all write packs through this one function, so a pack is the same whoever asks for it.
//
// Files: wire.obj / wire.ma / wire.usda / wire.svg (the curve, mm), tube.stl / .obj / .ply,
// report.json (schema wiresculpt.fabrication/1) and report.md, bends.csv and steps.md (the bend
// list), template.pdf and template_{front,side,top}.svg (1:1), and unless `jig` is off jig.stl (or,
// larger than the bed, its keyed parts jig_part_A.stl ...) and jig.obj
// (fabricate/jig.h) with its picture jig.svg. Every file is made in memory first
// and written atomically, so a cancel or an error leaves no partial file.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/curve/bspline.h"
#include "wiresculpt/export/templates.h"
#include "wiresculpt/fabricate/jig.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/pipeline/fabricate.h"

namespace ws {

// The fabrication options as a user gives them, one member per params key (the keys and their
// ranges are in pipeline/params.h's fabrication table). Unset optionals take the defaults below.
struct FabricationParams {
  std::optional<double> size_mm;    // "size-mm": longest side (200 when neither size is given)
  std::optional<double> height_mm;  // "height-mm": height along the up axis instead
  std::optional<double> wire_mm;    // "wire-mm": diameter (AWG 14, 1.628 mm, by default)
  std::optional<int> gauge;         // "gauge": AWG instead of wire-mm
  double min_bend_radius_mm = 0.0;  // "min-bend-radius-mm": 0 means 2 x the diameter
  double allowance_mm = 20.0;       // "allowance-mm"
  double max_bend_deg = 0.0;        // "max-bend-deg": 0 means no limit
  double bend_tolerance_mm = 0.5;   // "bend-tolerance-mm"
  std::string paper = "a4";         // "paper": a4 or letter
  int tube_sides = 24;              // "tube-sides"
  bool relax_bends = false;         // "relax-bends"
  double relax_max_move_mm = 0.0;   // "relax-max-move-mm": 0 means 3 x the minimum bend radius
  bool jig = true;                  // "jig" (--jig / --no-jig): write jig.stl and jig.svg
  double jig_clearance_mm = 0.2;    // "jig-clearance-mm": groove diameter = wire + this
  double jig_span_mm = 0.0;         // "jig-span-mm": 0 means by the gauge (fabricate/jig.h)
  double jig_bed_mm = 220.0;        // "jig-bed-mm": the printer's bed, square

  // The library options for a wire whose model has this up direction. Throws OptionError naming
  // the key of a bad or inconsistent option.
  FabricateOptions resolve(const Vec3& up) const;
  Paper resolve_paper() const;
  // The jig's options for a wire of this diameter. Throws OptionError naming the key.
  JigOptions resolve_jig(double wire_diameter_mm) const;
};

// Where the wire came from, for the report.
struct WireSource {
  std::string label;       // "candidate 2", "edited candidate 2", "curve wire.obj": the title
  std::string file;        // candidates.json or the curve file it was read from
  int rank = 0;            // 1-based rank of a generated candidate; 0 for another wire
  std::string model_file;  // the model it was generated from, when known
  bool edited = false;     // the candidate was edited after generating
};

// How the wire sits: the model's up axis and the view the wire was designed from (the front of
// the templates and pictures).
struct WireFrame {
  UpAxis up = UpAxis::kY;
  ViewDirection view;
};

// The pack for `wire`, a closed spline in model units scaled to the size the params give; or, with
// `mm_per_unit`, scaled by that factor (1 for a curve already in mm; the size options must then
// not be given). Writes the files listed above into `dir` (made if
// needed) and returns report.json's content. Throws OptionError for bad options, OutputError when
// a file cannot be written, Cancelled. Progress stages as fabricate_wire's, then "files".
nlohmann::json write_fabrication_pack(const ClosedBSpline& wire, const FabricationParams& params,
                                      const WireSource& source, const WireFrame& frame,
                                      const std::filesystem::path& dir,
                                      const Progress& progress = {},
                                      std::optional<double> mm_per_unit = {});

// The scale (mm per model unit) that gives a model of this bounding box the size the params ask
// for: size-mm for its longest side (200 by default), or height-mm along `up`. For a curve edited
// outside WireSculpt in the model's units (`fabricate --curve --model`), so that the wire is
// scaled with the model rather than by its own extent. Throws OptionError for a flat box.
double model_scale_mm(const BoundingBox& model_box, const FabricationParams& params,
                      const Vec3& up);

// The text of bends.csv and steps.md for a plan (exposed for tests and for front ends that show
// the steps). `report` is report.json's content (wire diameter, cut length, allowance).
std::string bends_csv(const BendPlan& plan);
std::string steps_md(const BendPlan& plan, const nlohmann::json& report);

}  // namespace ws

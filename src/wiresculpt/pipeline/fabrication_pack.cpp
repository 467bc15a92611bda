#include "wiresculpt/pipeline/fabrication_pack.h"

#include <sstream>
#include <utility>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/files.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/export/curve_files.h"
#include "wiresculpt/export/drawings.h"
#include "wiresculpt/fabricate/jig.h"
#include "wiresculpt/mesh/io.h"

namespace ws {

namespace {

std::string fixed_decimals(double v, int decimals) { return format_fixed(v, decimals); }

nlohmann::json json_vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

std::string xyz_mm(const Vec3& p) {
  return "(" + fixed_decimals(p.x(), 1) + ", " + fixed_decimals(p.y(), 1) + ", " +
         fixed_decimals(p.z(), 1) + ") mm";
}

// The conventions of the bend list, as fabricate/bends.h defines them, for steps.md and the docs.
const char* kBendConventions =
    "How to read the steps (the same conventions as bends.csv):\n"
    "\n"
    "- Start at the START mark of the templates, the wire pointing the way the arrows point.\n"
    "- Each step: FEED the wire straight ahead by the length given; then TURN the wire about its "
    "own axis by the angle given; then BEND it by the angle given.\n"
    "- A bend always goes towards the same side of the wire: hold a mark on the wire (a dab of "
    "paint or tape, on the inside of the first bend) and bend towards it. The mark turns with the "
    "wire, so a turn of 0° bends again the same way in the same plane (a planar curve), 180° "
    "bends back the other way in the same plane (an S), ±90° bends out of that plane.\n"
    "- Turn sign: looking back along the wire at the end coming towards you, a positive turn is "
    "counter-clockwise, a negative one clockwise.\n"
    "- Bend angles are how far the wire's direction changes, 0° to 180° (0°: straight on).\n"
    "- After the last step, the final feed brings the end back to the start: join the two ends "
    "there (the allowance is extra wire for that joint and is not in the feeds).\n";

}  // namespace

std::string bends_csv(const BendPlan& plan) {
  std::ostringstream o;
  o << "step,arc_mm,feed_mm,rotate_deg,bend_deg\n";
  for (const BendStep& s : plan.steps)
    o << s.step << ',' << fixed_decimals(s.arc_mm, 4) << ',' << fixed_decimals(s.feed_mm, 4) << ','
      << fixed_decimals(s.rotate_deg, 5) << ',' << fixed_decimals(s.bend_deg, 5) << '\n';
  // The last feed, back to the start, with no bend: the feeds add up to the wire's length.
  o << plan.steps.size() + 1 << ',' << fixed_decimals(plan.curve_length_mm, 4) << ','
    << fixed_decimals(plan.final_feed_mm, 4) << ",0,0\n";
  return o.str();
}

std::string steps_md(const BendPlan& plan, const nlohmann::json& report) {
  std::ostringstream o;
  o << "# Bending steps\n\n"
    << "Wire " << fixed_decimals(report["wire"]["diameter_mm"].get<double>(), 2) << " mm; cut "
    << fixed_decimals(report["cut_length_mm"].get<double>(), 0) << " mm (wire "
    << fixed_decimals(report["wire_length_mm"].get<double>(), 0) << " mm + allowance "
    << fixed_decimals(report["allowance_mm"].get<double>(), 0) << " mm). " << plan.steps.size()
    << " bends; the straight feeds follow the curve within "
    << fixed_decimals(plan.max_deviation_mm, 2) << " mm.\n\n"
    << kBendConventions << "\n"
    << "Lengths are rounded to 0.1 mm and angles to 1° here; bends.csv has them exactly. Each "
       "rounded figure is worked out from where the wire bent by the rounded figures before it "
       "really is, so the rounding does not add up along the wire.\n\n"
    << "| step | at (mm of wire) | feed | turn | bend |\n|---|---|---|---|---|\n";
  const RoundedBends rounded = round_bends(plan, 0.1, 1.0);
  for (const BendStep& s : rounded.steps)
    o << "| " << s.step << " | " << fixed_decimals(s.arc_mm, 1) << " | feed "
      << fixed_decimals(s.feed_mm, 1) << " mm | turn the wire " << fixed_decimals(s.rotate_deg, 0)
      << "° | bend " << fixed_decimals(s.bend_deg, 0) << "° |\n";
  o << "| " << plan.steps.size() + 1 << " | " << fixed_decimals(plan.curve_length_mm, 1)
    << " | feed " << fixed_decimals(rounded.final_feed_mm, 1)
    << " mm | — | back at the start: join the ends |\n";
  return o.str();
}

namespace {

std::string jig_part_file(const JigPart& p) { return "jig_part_" + p.label + ".stl"; }

// The jig section of report.md: which clip takes which stretch of the wire.
std::string jig_md(const Jig& jig) {
  std::ostringstream o;
  o << "\n## Jig\n\n"
    << (jig.pieces.empty() ? "`jig.stl`" : "The jig")
    << " holds the wire while you bend and solder it (picture: `jig.svg`): a base plate, "
    << jig.supports.size() << " posts and on each a clip whose groove ("
    << fixed_decimals(jig.groove_diameter_mm, 2)
    << " mm) takes the wire; press the wire in past the clip's mouth and it snaps in (from above "
       "for a clip on a post under the wire, from the side away from the arm for a side clip on "
       "steep wire). It is in the wire's "
       "coordinates (the same as `wire.obj` and `tube.stl`); lay it on its plate in the slicer. "
    << "Volume " << fixed_decimals(jig.volume_mm3 / 1000.0, 1) << " cm³, plate "
    << fixed_decimals(jig.footprint_mm[0], 0) << " x " << fixed_decimals(jig.footprint_mm[1], 0)
    << " mm, longest unsupported stretch " << fixed_decimals(jig.largest_span_mm, 1)
    << " mm (limit " << fixed_decimals(jig.span_limit_mm, 1) << " mm).\n\n";
  for (const std::string& n : jig.notes) o << "Note: " << n << ".\n\n";
  if (!jig.pieces.empty()) {
    o << "It is printed in " << jig.pieces.size()
      << " parts, each with its letter engraved in the plate; a tab on one part goes into the "
         "slot of the next. Lay them out as in `jig.obj` (the whole, assembled):\n\n"
      << "| part | file | clips | size x × y × z (mm) | label |\n|---|---|---|---|---|\n";
    for (const JigPart& p : jig.pieces) {
      o << "| " << p.label << " | `" << jig_part_file(p) << "` | ";
      for (size_t k = 0; k < p.supports.size(); ++k)
        o << (k ? ", " : "") << "J" << p.supports[k] + 1;
      const Vec3 e = p.box.extent();
      o << " | " << fixed_decimals(e.x(), 0) << " x " << fixed_decimals(e.y(), 0) << " x "
        << fixed_decimals(e.z(), 0) << " | " << (p.label_on_top ? "on top" : "underneath")
        << " |\n";
    }
    o << "\n";
  }
  o << "Clips in order along the wire (mm of wire from the START mark, as in steps.md):\n\n"
    << "| clip | at (mm of wire) | holds from | to | position | post height | kind |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < jig.supports.size(); ++i) {
    const JigSupport& s = jig.supports[i];
    o << "| J" << i + 1 << " | " << fixed_decimals(s.arc_mm, 1) << " | "
      << fixed_decimals(s.grip_from_mm, 1) << " | " << fixed_decimals(s.grip_to_mm, 1) << " | "
      << xyz_mm(s.point_mm) << " | " << fixed_decimals(s.post_height_mm, 1) << " mm | "
      << (s.kind == JigSupportKind::Side
              ? "side: arm " + fixed_decimals(s.arm_mm, 0) + " mm, snap in sideways"
              : std::string("under: snap in from above"))
      << " |\n";
  }
  return o.str();
}

nlohmann::json jig_json(const Jig& jig, const JigOptions& o) {
  nlohmann::json supports = nlohmann::json::array();
  for (const JigSupport& s : jig.supports)
    supports.push_back({{"kind", jig_support_kind_name(s.kind)},
                        {"arc_mm", s.arc_mm},
                        {"grip_from_mm", s.grip_from_mm},
                        {"grip_to_mm", s.grip_to_mm},
                        {"point_mm", json_vec(s.point_mm)},
                        {"base_mm", json_vec(s.base_mm)},
                        {"post_top_mm", json_vec(s.post_top_mm)},
                        {"arm_mm", s.arm_mm},
                        {"mouth", json_vec(s.mouth)},
                        {"post_height_mm", s.post_height_mm},
                        {"post_radius_base_mm", s.post_radius_base_mm},
                        {"post_radius_top_mm", s.post_radius_top_mm},
                        {"clearance_mm", s.clearance_mm}});
  nlohmann::json pieces = nlohmann::json::array(), files = nlohmann::json::array();
  for (const JigPart& p : jig.pieces) {
    files.push_back(jig_part_file(p));
    pieces.push_back(
        {{"label", p.label},
         {"file", jig_part_file(p)},
         {"label_on_top", p.label_on_top},
         {"supports", p.supports},
         {"volume_mm3", p.volume_mm3},
         {"bounding_box_mm", {{"min", json_vec(p.box.min)}, {"max", json_vec(p.box.max)}}},
         {"triangles", p.solid.num_faces()}});
  }
  if (jig.pieces.empty()) files.push_back("jig.stl");
  return {{"made", true},
          {"file", jig.pieces.empty() ? nlohmann::json("jig.stl") : nlohmann::json(nullptr)},
          {"files", files},
          {"part_list", pieces},
          {"key_clearance_mm3", jig.key_clearance_mm3},
          {"exact_file", "jig.obj"},
          {"picture", "jig.svg"},
          {"supports", supports},
          {"parts", jig.parts},
          {"volume_mm3", jig.volume_mm3},
          {"bounding_box_mm", {{"min", json_vec(jig.box.min)}, {"max", json_vec(jig.box.max)}}},
          {"plate_mm", {jig.footprint_mm[0], jig.footprint_mm[1]}},
          {"bed_mm", o.bed_mm},
          {"fits_bed", jig.fits_bed},
          {"largest_unsupported_span_mm", jig.largest_span_mm},
          {"largest_unsupported_from_mm", jig.largest_span_from_mm},
          {"largest_unsupported_to_mm", jig.largest_span_to_mm},
          {"span_limit_mm", jig.span_limit_mm},
          {"groove_diameter_mm", jig.groove_diameter_mm},
          {"clearance_mm", o.clearance_mm},
          {"post_clearance_mm", o.post_clearance_mm},
          {"up", json_vec(jig.up)},
          {"triangles", jig.solid.num_faces()},
          {"notes", jig.notes}};
}

// jig.svg: the jig's outline with the wire over it (solid where it is in front of the jig), from
// the design view and from above at three quarters.
std::string jig_svg(const Jig& jig, const Fabrication& f, const WireFrame& frame,
                    const std::string& title) {
  CameraOptions camera;
  camera.up = frame.up;
  camera.orthographic = true;
  Eigen::MatrixX3d all(jig.solid.V.rows() + 2, 3);
  all << jig.solid.V, f.wire_mm.sample(2);
  ViewDirection three_quarter{frame.view.azimuth_deg + 35.0, 30.0, "three-quarter"};
  const DrawingPanel panels[] = {{make_view(frame.view, all, camera), frame.view.name},
                                 {make_view(three_quarter, all, camera), "from above"}};
  WireDrawing wire;
  wire.points = f.wire_mm.sample_by_arc_length(0.5);
  wire.title = title;
  wire.notes.push_back(std::to_string(jig.supports.size()) +
                       " clips, longest unsupported stretch " +
                       fixed_decimals(jig.largest_span_mm, 0) + " mm");
  return candidate_svg(jig.solid, wire, panels);
}

std::string report_md(const nlohmann::json& r, const Fabrication& f) {
  std::ostringstream o;
  const nlohmann::json& src = r["source"];
  o << "# Fabrication report\n\n";
  std::string from = src["label"].get<std::string>();
  if (!from.empty()) from[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(from[0])));
  o << from;
  if (!src["file"].get<std::string>().empty())
    o << " of `" << src["file"].get<std::string>() << "`";
  if (!src["model"].get<std::string>().empty())
    o << " (model `" << src["model"].get<std::string>() << "`)";
  o << ".\n\n"
    << "| | |\n|---|---|\n"
    << "| sculpture size | " << fixed_decimals(f.size_mm.x(), 1) << " x "
    << fixed_decimals(f.size_mm.y(), 1) << " x " << fixed_decimals(f.size_mm.z(), 1) << " mm |\n"
    << "| wire | " << fixed_decimals(r["wire"]["diameter_mm"].get<double>(), 3) << " mm diameter"
    << (r["wire"].contains("awg") ? " (AWG " + std::to_string(r["wire"]["awg"].get<int>()) + ")"
                                  : std::string())
    << " |\n"
    << "| wire length | " << fixed_decimals(f.wire_length_mm, 1) << " mm |\n"
    << "| allowance | " << fixed_decimals(r["allowance_mm"].get<double>(), 1) << " mm |\n"
    << "| **length to cut** | **" << fixed_decimals(f.cut_length_mm, 1) << " mm** |\n"
    << "| bends | " << f.bends.steps.size() << " (feeds within "
    << fixed_decimals(f.bends.max_deviation_mm, 2) << " mm of the curve; largest bend "
    << fixed_decimals(f.bends.max_bend_achieved_deg, 1) << "°) |\n"
    << "| minimum bend radius | "
    << fixed_decimals(r["wire"]["min_bend_radius_mm"].get<double>(), 2)
    << " mm asked; the tightest bend of the wire is "
    << fixed_decimals(f.min_bend_radius_found_mm, 2) << " mm |\n"
    << "| tight spots | " << f.tight_spots.size() << " |\n"
    << "| contacts | " << f.contacts.size() << " |\n\n";
  if (f.relaxed)
    o << "Bends were relaxed (`--relax-bends`): " << f.relax.moved_control_points
      << " control points moved, the wire by at most "
      << fixed_decimals(f.relax.max_displacement_mm, 2) << " mm (limit "
      << fixed_decimals(f.relax.displacement_limit_mm, 2) << " mm); " << f.relax.remaining.size()
      << " tight spots could not be opened within that limit.\n\n";
  o << "## Tight spots\n\n";
  if (f.tight_spots.empty()) {
    o << "None: every bend is at least the minimum bend radius.\n\n";
  } else {
    o << "Places where the wire bends tighter than the minimum bend radius (T1, T2 ... on the "
         "templates). Bend them carefully round a mandrel, scale the sculpture up, or use "
         "`--relax-bends`.\n\n| spot | at (mm of wire) | position | radius | too tight by |\n"
         "|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < f.tight_spots.size(); ++i) {
      const TightSpot& t = f.tight_spots[i];
      o << "| T" << i + 1 << " | " << fixed_decimals(t.arc_mm, 1) << " | " << xyz_mm(t.position_mm)
        << " | " << fixed_decimals(t.radius_mm, 2) << " mm | "
        << fixed_decimals(t.too_tight_by_mm, 2) << " mm |\n";
    }
    o << '\n';
  }
  o << "## Contacts\n\n";
  if (f.contacts.empty()) {
    o << "None: no two parts of the wire that are far apart along it come closer than its "
         "diameter.\n";
  } else {
    o << "Places where two parts of the wire, far apart along it, come closer than its diameter "
         "(C1, C2 ... on the templates): wrap them with thin wire or solder them there.\n\n"
         "| contact | at (mm of wire) | and at | where | centre-line gap "
         "|\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < f.contacts.size(); ++i) {
      const Contact& c = f.contacts[i];
      o << "| C" << i + 1 << " | " << fixed_decimals(c.arc_a_mm, 1) << " | "
        << fixed_decimals(c.arc_b_mm, 1) << " | " << xyz_mm(c.midpoint_mm) << " | "
        << fixed_decimals(c.gap_mm, 2) << " mm |\n";
    }
  }
  return o.str();
}

Vec3 up_vector(UpAxis up) { return up == UpAxis::kZ ? Vec3::UnitZ() : Vec3::UnitY(); }

nlohmann::json report_json(const Fabrication& f, const FabricateOptions& options,
                           const FabricationParams& params, const WireSource& source) {
  nlohmann::json r;
  r["schema"] = "wiresculpt.fabrication/1";
  r["units"] = "mm";
  r["source"] = {{"label", source.label},
                 {"file", source.file},
                 {"rank", source.rank},
                 {"model", source.model_file},
                 {"edited", source.edited}};
  if (source.rank > 0) r["source"]["candidates"] = source.file;
  const char* kind = options.size.kind == SizeSpec::Kind::kHeight  ? "height"
                     : options.size.kind == SizeSpec::Kind::kScale ? "scale"
                                                                   : "longest_side";
  r["size"] = {{"kind", kind},
               {"mm", options.size.mm},
               {"extent_mm", json_vec(f.size_mm)},
               {"mm_per_model_unit", f.scale},
               {"translation_mm", json_vec(f.translation_mm)}};
  r["wire"] = {{"diameter_mm", options.wire_mm}, {"min_bend_radius_mm", options.min_bend_radius()}};
  if (params.gauge) r["wire"]["awg"] = *params.gauge;
  r["wire_length_mm"] = f.wire_length_mm;
  r["allowance_mm"] = options.allowance_mm;
  r["cut_length_mm"] = f.cut_length_mm;
  r["smallest_bend_radius_mm"] = f.min_bend_radius_found_mm;
  r["bends"] = {{"count", f.bends.steps.size()},
                {"tolerance_mm", f.bends.tolerance_mm},
                {"max_deviation_mm", f.bends.max_deviation_mm},
                {"max_bend_deg_limit", options.bends.max_bend_deg},
                {"largest_bend_deg", f.bends.max_bend_achieved_deg},
                {"total_feed_mm", f.bends.total_feed_mm},
                {"closing_angle_deg", f.bends.closing_angle_deg},
                {"within_tolerance", f.bends.within_tolerance},
                {"start_mm", json_vec(f.bends.start_mm)},
                {"start_direction", json_vec(f.bends.start_direction)},
                {"start_normal", json_vec(f.bends.start_normal)}};
  nlohmann::json tight = nlohmann::json::array();
  for (const TightSpot& t : f.tight_spots)
    tight.push_back({{"arc_mm", t.arc_mm},
                     {"length_mm", t.length_mm},
                     {"position_mm", json_vec(t.position_mm)},
                     {"radius_mm", t.radius_mm},
                     {"required_radius_mm", t.required_radius_mm},
                     {"too_tight_by_mm", t.too_tight_by_mm}});
  r["tight_spots"] = tight;
  nlohmann::json contacts = nlohmann::json::array();
  for (const Contact& c : f.contacts)
    contacts.push_back({{"arc_a_mm", c.arc_a_mm},
                        {"arc_b_mm", c.arc_b_mm},
                        {"position_a_mm", json_vec(c.position_a_mm)},
                        {"position_b_mm", json_vec(c.position_b_mm)},
                        {"midpoint_mm", json_vec(c.midpoint_mm)},
                        {"gap_mm", c.gap_mm}});
  r["contacts"] = contacts;
  if (f.relaxed)
    r["relax"] = {{"moved_control_points", f.relax.moved_control_points},
                  {"max_displacement_mm", f.relax.max_displacement_mm},
                  {"displacement_limit_mm", f.relax.displacement_limit_mm},
                  {"remaining_tight_spots", f.relax.remaining.size()}};
  r["tube"] = {{"sides", options.tube_sides},
               {"vertices", f.tube.num_vertices()},
               {"triangles", f.tube.num_faces()}};
  r["paper"] = params.paper;
  return r;
}

TemplateInput template_input(const Fabrication& f, const FabricateOptions& options,
                             const WireSource& source, const WireFrame& frame) {
  TemplateInput ti;
  ti.spline_mm = f.wire_mm;
  for (const Contact& c : f.contacts) ti.contacts_mm.push_back(c.midpoint_mm);
  for (const TightSpot& t : f.tight_spots) ti.tight_spots_mm.push_back(t.position_mm);
  ti.up = up_vector(frame.up);
  // The templates' and pictures' front: the direction the generating view looked along.
  ti.front = -view_direction_vector(frame.view, frame.up);
  std::string label = source.label;
  if (!label.empty())
    label[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(label[0])));
  ti.title = label + ": " + fixed_decimals(f.wire_length_mm, 0) + " mm of " +
             fixed_decimals(options.wire_mm, 2) + " mm wire";
  return ti;
}

}  // namespace

FabricateOptions FabricationParams::resolve(const Vec3& up) const {
  FabricateOptions o;
  if (size_mm && height_mm)
    throw OptionError("height-mm", "height-mm cannot be given with size-mm");
  if (wire_mm && gauge) throw OptionError("gauge", "gauge cannot be given with wire-mm");
  o.size.up = up;
  if (height_mm) {
    o.size.kind = SizeSpec::Kind::kHeight;
    o.size.mm = *height_mm;
  } else {
    o.size.kind = SizeSpec::Kind::kLongestSide;
    o.size.mm = size_mm.value_or(200.0);
  }
  if (gauge) o.wire_mm = awg_diameter_mm(*gauge);
  if (wire_mm) o.wire_mm = *wire_mm;
  o.min_bend_radius_mm = min_bend_radius_mm;
  o.allowance_mm = allowance_mm;
  o.bends.tolerance_mm = bend_tolerance_mm;
  o.bends.max_bend_deg = max_bend_deg;
  o.relax_bends = relax_bends;
  o.relax_max_displacement_mm = relax_max_move_mm;
  o.tube_sides = tube_sides;
  o.validate();
  if (o.size.mm < 10.0 * o.wire_mm)
    throw OptionError(height_mm ? "height-mm" : "size-mm",
                      std::string(height_mm ? "height-mm" : "size-mm") + ": the sculpture (" +
                          fixed_decimals(o.size.mm, 1) +
                          " mm) must be at least 10 wire diameters (" +
                          fixed_decimals(10.0 * o.wire_mm, 1) + " mm)");
  return o;
}

double model_scale_mm(const BoundingBox& box, const FabricationParams& p, const Vec3& up) {
  const double extent =
      p.height_mm ? std::abs(box.extent().dot(up.normalized())) : box.extent().maxCoeff();
  if (!(extent > 0.0))
    throw OptionError(p.height_mm ? "height-mm" : "size-mm",
                      "the model has no extent to scale by (a flat or empty bounding box)");
  return (p.height_mm ? *p.height_mm : p.size_mm.value_or(200.0)) / extent;
}

JigOptions FabricationParams::resolve_jig(double wire_diameter_mm) const {
  JigOptions o;
  o.wire_mm = wire_diameter_mm;
  o.clearance_mm = jig_clearance_mm;
  o.span_mm = jig_span_mm;
  o.bed_mm = jig_bed_mm;
  o.validate();
  return o;
}

Paper FabricationParams::resolve_paper() const {
  if (paper == "a4") return Paper::kA4;
  if (paper == "letter") return Paper::kLetter;
  throw OptionError("paper", "paper must be a4 or letter, got '" + paper + "'");
}

nlohmann::json write_fabrication_pack(const ClosedBSpline& wire, const FabricationParams& params,
                                      const WireSource& source, const WireFrame& frame,
                                      const std::filesystem::path& dir, const Progress& progress,
                                      std::optional<double> mm_per_unit) {
  FabricateOptions options = params.resolve(up_vector(frame.up));
  if (mm_per_unit) {
    if (params.size_mm || params.height_mm)
      throw OptionError(params.size_mm ? "size-mm" : "height-mm",
                        std::string(params.size_mm ? "size-mm" : "height-mm") +
                            " cannot be given for a wire whose scale is fixed");
    options.size.kind = SizeSpec::Kind::kScale;
    options.size.mm = *mm_per_unit;
  }
  const Paper paper = params.resolve_paper();
  const Fabrication f = fabricate_wire(wire, options, progress);
  nlohmann::json r = report_json(f, options, params, source);
  const JigOptions jig_options = params.resolve_jig(options.wire_mm);
  std::optional<Jig> jig;
  if (params.jig) {
    jig = make_jig(f.wire_mm, up_vector(frame.up), jig_options, progress);
    if (!jig->span_met() && !f.tight_spots.empty() && !f.relaxed)
      jig->notes.push_back(
          "the wire has " + std::to_string(f.tight_spots.size()) + " tight spot" +
          (f.tight_spots.size() > 1 ? "s" : "") +
          " (bent tighter than the wire allows): relaxing them (relax-bends) usually lets clips "
          "hold those stretches too");
    for (const std::string& note : jig->notes) progress.warn("jig: " + note);
    if (jig->supports.empty()) {
      r["jig"] = {{"made", false}, {"notes", jig->notes}};
      jig.reset();
    } else {
      r["jig"] = jig_json(*jig, jig_options);
    }
  }

  // Everything in memory first.
  progress.report("files", 0.0);
  const Eigen::MatrixX3d polyline = f.wire_mm.sample_by_arc_length(0.5);
  std::vector<std::pair<std::string, std::string>> texts;
  texts.emplace_back("wire.obj", wire_obj(f.wire_mm, polyline, "wire"));
  MayaOptions maya;
  texts.emplace_back("wire.ma", wire_maya_ascii(f.wire_mm, 0.5 * options.wire_mm, maya));
  texts.emplace_back("wire.usda", wire_usda(f.wire_mm, options.wire_mm, frame.up));
  const TemplateInput ti = template_input(f, options, source, frame);
  texts.emplace_back("wire.svg",
                     wire_svg(f.wire_mm, ti.up, ti.front, options.wire_mm, source.label));
  texts.emplace_back("bends.csv", bends_csv(f.bends));
  texts.emplace_back("steps.md", steps_md(f.bends, r));
  std::string jig_section;
  if (jig) {
    jig_section = jig_md(*jig);
  } else if (r.contains("jig")) {
    jig_section =
        "\n## Jig\n\nNo jig was made: " + r["jig"]["notes"].front().get<std::string>() + ".\n";
  }
  texts.emplace_back("report.md", report_md(r, f) + jig_section);
  if (jig) texts.emplace_back("jig.svg", jig_svg(*jig, f, frame, "Jig: " + source.label));
  texts.emplace_back("report.json", r.dump(1) + "\n");
  TemplateOptions to;
  to.paper = paper;
  for (TemplateView v : {TemplateView::kFront, TemplateView::kSide, TemplateView::kTop})
    texts.emplace_back(std::string("template_") + template_view_name(v) + ".svg",
                       template_svg(ti, v, to));
  progress.check_cancel();

  const WritingFiles writing;  // a cancel waits until every file is complete
  prepare_output_dir(dir);
  for (const auto& [name, text] : texts) write_file_atomically(dir / name, text);
  write_stl(dir / "tube.stl", f.tube);
  if (jig) {
    if (jig->pieces.empty()) write_stl(dir / "jig.stl", jig->solid);
    for (const JigPart& p : jig->pieces) write_stl(dir / jig_part_file(p), p.solid);
    write_obj(dir / "jig.obj", jig->solid);
  }
  write_obj(dir / "tube.obj", f.tube);
  write_ply(dir / "tube.ply", f.tube);
  write_template_pdf((dir / "template.pdf").string(), ti, to);
  progress.report("files", 1.0);
  return r;
}

}  // namespace ws

#include "wiresculpt/pipeline/documents.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/files.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/export/curve_files.h"
#include "wiresculpt/export/drawings.h"

namespace ws {

namespace {

constexpr const char* kCandidatesSchema = "wiresculpt.candidates/1";

nlohmann::json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot open (expected a folder written by `generate`)");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), std::string("not valid JSON: ") + e.what());
  }
}

ClosedBSpline spline_of(const nlohmann::json& candidate) {
  const auto& cps = candidate.at("spline").at("control_points");
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(cps.size()), 3);
  for (std::size_t i = 0; i < cps.size(); ++i)
    for (int k = 0; k < 3; ++k) P(static_cast<Eigen::Index>(i), k) = cps.at(i).at(k).get<double>();
  ClosedBSpline s = make_closed_bspline(P);
  s.validate();
  return s;
}

}  // namespace

CandidateWire read_candidate(const std::filesystem::path& file, int rank, bool edited) {
  const nlohmann::json j = read_json_file(file);
  CandidateWire w;
  try {
    if (!j.is_object() || j.value("schema", "") != kCandidatesSchema)
      throw InputError(file.string(),
                       std::string("not a candidates file (schema ") + kCandidatesSchema + ")");
    const nlohmann::json* c = nullptr;
    if (edited) {
      if (!j.contains("edited") || j["edited"].is_null())
        throw OptionError("candidate", "candidate: " + file.string() + " has no edited candidate");
      c = &j["edited"];
      w.rank = c->value("rank", 0);
      w.edited = true;
    } else {
      const auto& cands = j.at("candidates");
      if (rank < 1 || rank > static_cast<int>(cands.size()))
        throw OptionError("candidate", "candidate " + std::to_string(rank) + ": " + file.string() +
                                           " has candidates 1 to " + std::to_string(cands.size()));
      c = &cands.at(rank - 1);
      w.rank = rank;
    }
    w.spline = spline_of(*c);
    const auto& params = j.at("parameters");
    w.up = parse_up_axis(params.value("up", std::string("y")));
    std::string view = "front";
    if (params.contains("view") && params["view"].is_array() && !params["view"].empty())
      view = params["view"][0].get<std::string>();
    if (j.contains("views") && j["views"].is_array() && !j["views"].empty())
      view = j["views"][0].value("name", view);  // the views as resolved (auto becomes a direction)
    w.view = parse_view(view);
    w.model_file = j.at("model").value("file", std::string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), std::string("missing or malformed field: ") + e.what());
  } catch (const OptionError& e) {
    if (e.key() == "candidate") throw;
    throw InputError(file.string(), std::string("bad candidate: ") + e.what());
  }
  return w;
}

// ---- writing -------------------------------------------------------------------------------

namespace {

nlohmann::json json_vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json json_points(const Eigen::MatrixX3d& p) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < p.rows(); ++i) a.push_back(json_vec(p.row(i).transpose()));
  return a;
}

std::string two_digits(int i) { return (i < 10 ? "0" : "") + std::to_string(i); }

// " (view 1 62%, view 2 48%)" when there are several views; nothing for one.
std::string per_view_text(const CandidateMetrics& m) {
  if (m.view_coverage.size() < 2) return "";
  std::string text = " (";
  for (std::size_t v = 0; v < m.view_coverage.size(); ++v)
    text += (v ? ", view " : "view ") + std::to_string(v + 1) + " " +
            format_fixed(100.0 * m.view_coverage[v], 0) + "%";
  return text + ")";
}

WireDrawing drawing_of(const Candidate& c, const std::string& label) {
  const CandidateMetrics& m = c.metrics;
  WireDrawing d;
  d.points = c.samples;
  d.title = label + "  E " + format_fixed(c.energy.E, 3) + "  (Ec " + format_fixed(c.energy.Ec, 3) +
            ", Er " + format_fixed(c.energy.Er, 3) + ")";
  d.notes = {"length " + format_fixed(m.wire_length, 3) + "  coverage " +
                 format_fixed(100.0 * m.feature_coverage, 0) + "%" + per_view_text(m) +
                 "  redundancy " +
                 format_fixed(100.0 * m.redundancy, 0) + "%",
             "sites " + std::to_string(m.sites_visited) + "/" + std::to_string(m.sites_total) +
                 "  tightest bend " + format_fixed(m.min_bend_radius, 2) + " l"};
  return d;
}

// The three orthographic panels of the candidate pictures: front, side and top of the first view.
std::vector<DrawingPanel> picture_panels(const GenerateRecord& r) {
  const ViewDirection front_dir = r.views.front();
  const ViewDirection side_dir = side_view_of(front_dir);
  ViewDirection top_dir = parse_view(std::abs(front_dir.elevation_deg) > 45.0 ? "front" : "top");
  top_dir.azimuth_deg += front_dir.azimuth_deg;
  CameraOptions ortho = r.camera;
  ortho.orthographic = true;
  const TriMesh& mesh = *r.working;
  return {{make_view(front_dir, mesh.V, ortho), "front (" + front_dir.name + ")"},
          {make_view(side_dir, mesh.V, ortho), "side (" + side_dir.name + ")"},
          {make_view(top_dir, mesh.V, ortho), "top"}};
}

nlohmann::json document_json(const GenerateRecord& r) {
  nlohmann::json j;
  j["schema"] = kCandidatesSchema;
  j["model"] = {{"file", r.model_file.string()},
                {"vertices", r.input_vertices},
                {"triangles", r.input_triangles},
                {"working_vertices", r.working->num_vertices()},
                {"working_triangles", r.working->num_faces()},
                {"mean_edge_length", r.mean_edge_length}};
  const BoundingBox box = bounding_box(r.working->V);
  j["model"]["bounding_box"] = {{"min", json_vec(box.min)}, {"max", json_vec(box.max)}};
  j["parameters"] = r.parameters;
  nlohmann::json views = nlohmann::json::array();
  for (const ViewDirection& v : r.views)
    views.push_back(
        {{"name", v.name}, {"azimuth_deg", v.azimuth_deg}, {"elevation_deg", v.elevation_deg}});
  j["views"] = views;
  nlohmann::json sites = nlohmann::json::array();
  for (std::size_t i = 0; i < r.landmarks->sites.size(); ++i) {
    const Landmark& l = r.landmarks->sites[i];
    sites.push_back(
        {{"index", i}, {"position", json_vec(l.position)}, {"user_added", l.user_added}});
  }
  j["landmarks"] = sites;
  j["complete_wires_found"] = r.complete_wires;
  nlohmann::json cands = nlohmann::json::array();
  for (std::size_t i = 0; i < r.candidates->size(); ++i)
    cands.push_back(candidate_json((*r.candidates)[i], static_cast<int>(i) + 1));
  j["candidates"] = cands;
  if (r.edited) {
    nlohmann::json e = candidate_json(*r.edited->candidate, r.edited->rank);
    e["edits"] = r.edited->edits;
    e["sites"] = r.edited->sites;
    e["pieces"] = r.edited->pieces;
    j["edited"] = e;
  }
  return j;
}

}  // namespace

nlohmann::json features_json(const std::filesystem::path& model_file, const TriMesh& mesh,
                             double lbar, const FeatureStage& stage,
                             const nlohmann::json& options) {
  nlohmann::json j;
  j["schema"] = "wiresculpt.features/2";
  j["model"] = model_file.string();
  j["options"] = options;
  j["working_mesh"] = {{"vertices", mesh.num_vertices()},
                       {"triangles", mesh.num_faces()},
                       {"mean_edge_length", lbar}};
  nlohmann::json sites = nlohmann::json::array();
  for (std::size_t i = 0; i < stage.landmarks.sites.size(); ++i) {
    const Landmark& l = stage.landmarks.sites[i];
    sites.push_back({{"index", i},
                     {"position", json_vec(l.position)},
                     {"vertex", l.vertex},
                     {"user_added", l.user_added}});
  }
  j["landmarks"] = sites;
  nlohmann::json lines = nlohmann::json::array();
  for (const FeatureLine& l : stage.lines.lines) {
    nlohmann::json pts = nlohmann::json::array();
    for (const SurfacePoint& p : l.points) pts.push_back(json_vec(position(mesh, p)));
    lines.push_back({{"family", std::string(feature_family_name(l.family))},
                     {"view", l.view},
                     {"closed", l.closed},
                     {"points", pts},
                     {"strengths", l.strengths}});
  }
  j["feature_lines"] = lines;
  return j;
}

nlohmann::json candidate_json(const Candidate& c, int rank) {
  const CandidateMetrics& m = c.metrics;
  const ClosedBSpline& s = c.fit.spline;
  nlohmann::json cj;
  cj["rank"] = rank;
  cj["E"] = c.energy.E;
  cj["Ec"] = c.energy.Ec;
  cj["Er"] = c.energy.Er;
  cj["closed"] = !c.path.vertices.empty() && c.path.vertices.front() == c.path.vertices.back();
  cj["site_order"] = c.path.site_order;
  cj["path"] = json_points(c.path_points);
  cj["spline"] = {{"degree", s.degree},
                  {"periodic", true},
                  {"control_points", json_points(s.control_points)},
                  {"knots", s.knots},
                  {"samples", json_points(c.samples)}};
  cj["metrics"] = {{"wire_length", m.wire_length},
                   {"coverage_score", c.path.score()},
                   {"path_length", m.path_length},
                   {"sites_visited", m.sites_visited},
                   {"sites_total", m.sites_total},
                   {"min_bend_radius_lbar", m.min_bend_radius},
                   {"feature_coverage", m.feature_coverage},
                   {"view_coverage", m.view_coverage},
                   {"redundancy", m.redundancy},
                   {"spline_max_deviation_lbar", m.spline_max_deviation},
                   {"spline_within_tolerance", m.spline_within_tolerance}};
  return cj;
}

std::vector<std::pair<std::string, std::string>> generate_files(const GenerateRecord& r,
                                                                const Progress& progress) {
  const nlohmann::json j = document_json(r);
  std::vector<WireDrawing> drawings;
  for (std::size_t i = 0; i < r.candidates->size(); ++i)
    drawings.push_back(drawing_of((*r.candidates)[i], "#" + std::to_string(i + 1)));
  if (r.edited)
    drawings.push_back(
        drawing_of(*r.edited->candidate, "edited #" + std::to_string(r.edited->rank)));
  progress.check_cancel();
  progress.report("pictures", 0.0);
  const TriMesh& mesh = *r.working;
  const std::vector<DrawingPanel> panels = picture_panels(r);
  std::vector<std::string> svgs = candidate_svgs(mesh, drawings, panels);
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t i = 0; i < drawings.size(); ++i) {
    const bool edited = i == r.candidates->size();
    const Candidate& c = edited ? *r.edited->candidate : (*r.candidates)[i];
    const std::string name = edited ? std::string("candidate_edited")
                                    : "candidate_" + two_digits(static_cast<int>(i) + 1);
    files.emplace_back(name + ".obj",
                       wire_obj(c.fit.spline, c.path_points, name, "the model's units"));
    files.emplace_back(name + ".svg", std::move(svgs[i]));
  }
  progress.report("pictures", 0.5);
  progress.check_cancel();
  const View overview_views[] = {panels[0].view, panels[1].view};
  files.emplace_back("overview.svg", wires_overview_svg(mesh, drawings, overview_views,
                                                        drawings.size() > 4 ? 3 : 2));
  progress.report("pictures", 1.0);
  files.emplace_back("candidates.json", j.dump(1) + "\n");
  files.emplace_back("params.json", j["parameters"].dump(1) + "\n");
  return files;
}

void write_generate_files(const std::filesystem::path& dir,
                          const std::vector<std::pair<std::string, std::string>>& files) {
  const WritingFiles writing;  // a cancel waits until every file is complete
  prepare_output_dir(dir);
  int kept = 0;
  bool edited = false;
  for (const auto& [name, text] : files) {
    write_file_atomically(dir / name, text);
    if (name.rfind("candidate_", 0) == 0 && name.size() > 4 && name.ends_with(".obj"))
      name == "candidate_edited.obj" ? void(edited = true) : void(++kept);
  }
  // Candidate files left by an earlier run with more candidates.
  static const std::regex pattern(R"(candidate_(\d+|edited)\.(obj|svg))");
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string f = entry.path().filename().string();
    if (!std::regex_match(f, m, pattern)) continue;
    const bool stale = m[1].str() == "edited" ? !edited : std::stoi(m[1].str()) > kept;
    if (stale) std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace ws

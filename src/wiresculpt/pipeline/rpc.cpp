#include "wiresculpt/pipeline/rpc.h"

#include <array>
#include <cmath>
#include <functional>
#include <map>

#include "wiresculpt/core/error.h"
#include "wiresculpt/pipeline/documents.h"

namespace ws {

namespace {

// A parameter of a request that is missing or of the wrong type (-32602).
class ParamsError : public Error {
 public:
  ParamsError(std::string key, const std::string& message) : Error(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

const nlohmann::json& field(const nlohmann::json& params, const char* key) {
  if (!params.contains(key)) throw ParamsError(key, std::string("missing parameter '") + key + "'");
  return params[key];
}

int integer_field(const nlohmann::json& params, const char* key) {
  const nlohmann::json& v = field(params, key);
  if (!v.is_number_integer())
    throw ParamsError(key,
                      std::string("parameter '") + key + "' must be an integer, got " + v.dump());
  return v.get<int>();
}

double number_field(const nlohmann::json& params, const char* key) {
  const nlohmann::json& v = field(params, key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw ParamsError(key,
                      std::string("parameter '") + key + "' must be a number, got " + v.dump());
  return v.get<double>();
}

std::string text_field(const nlohmann::json& params, const char* key) {
  const nlohmann::json& v = field(params, key);
  if (!v.is_string() || v.get<std::string>().empty())
    throw ParamsError(
        key, std::string("parameter '") + key + "' must be a non-empty string, got " + v.dump());
  return v.get<std::string>();
}

Vec3 point_value(const nlohmann::json& v, const char* key) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw ParamsError(
        key, std::string("parameter '") + key + "' must be a point [x, y, z], got " + v.dump());
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

Vec3 point_field(const nlohmann::json& params, const char* key) {
  return point_value(field(params, key), key);
}

std::vector<int> integers_field(const nlohmann::json& params, const char* key) {
  const nlohmann::json& v = field(params, key);
  std::vector<int> out;
  if (v.is_number_integer()) return {v.get<int>()};
  if (!v.is_array())
    throw ParamsError(key, std::string("parameter '") + key + "' must be a list of integers");
  for (const auto& e : v) {
    if (!e.is_number_integer())
      throw ParamsError(key, std::string("parameter '") + key + "' must be a list of integers");
    out.push_back(e.get<int>());
  }
  return out;
}

const nlohmann::json& object_field(const nlohmann::json& params, const char* key) {
  static const nlohmann::json empty = nlohmann::json::object();
  if (!params.contains(key)) return empty;
  if (!params[key].is_object())
    throw ParamsError(key, std::string("parameter '") + key + "' must be an object");
  return params[key];
}

// n by 3 rows from [[x, y, z], ...] or a flat [x, y, z, x, y, z, ...].
template <class Matrix, class Scalar>
Matrix rows_of(const nlohmann::json& v, const char* key) {
  if (!v.is_array()) throw ParamsError(key, std::string("parameter '") + key + "' must be a list");
  const bool nested = !v.empty() && v[0].is_array();
  const std::size_t n = nested ? v.size() : v.size() / 3;
  if (!nested && v.size() % 3 != 0)
    throw ParamsError(key,
                      std::string("parameter '") + key + "': a flat list needs 3 numbers per row");
  Matrix m(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const nlohmann::json& e = nested ? v[i].at(k) : v[3 * i + k];
      if (!e.is_number() || (nested && v[i].size() != 3))
        throw ParamsError(key,
                          std::string("parameter '") + key + "': rows of 3 numbers are needed");
      m(static_cast<Eigen::Index>(i), k) = e.get<Scalar>();
    }
  return m;
}

nlohmann::json point_json(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

nlohmann::json model_summary(const Session& s) {
  const Model& m = s.model();
  const BoundingBox box = bounding_box(m.working.mesh.V);
  return {{"file", s.model_file().string()},
          {"vertices", m.num_input_vertices()},
          {"triangles", m.input_triangles},
          {"working_vertices", m.working.mesh.num_vertices()},
          {"working_triangles", m.working.mesh.num_faces()},
          {"mean_edge_length", m.working.mean_edge_length},
          {"bounding_box", {{"min", point_json(box.min)}, {"max", point_json(box.max)}}}};
}

nlohmann::json summary(const Candidate& c, int rank, double lbar) {
  const CandidateMetrics& m = c.metrics;
  return {{"rank", rank},
          {"E", c.energy.E},
          {"Ec", c.energy.Ec},
          {"Er", c.energy.Er},
          {"length", m.wire_length},
          {"coverage", m.feature_coverage},
          {"view_coverage", m.view_coverage},
          {"redundancy", m.redundancy},
          {"sites", m.sites_visited},
          {"sites_total", m.sites_total},
          {"tightest_bend", m.min_bend_radius * lbar},
          {"tightest_bend_lbar", m.min_bend_radius}};
}

nlohmann::json candidates_result(const Session& s) {
  nlohmann::json list = nlohmann::json::array();
  const std::vector<Candidate>& cands = s.candidates();
  for (std::size_t i = 0; i < cands.size(); ++i)
    list.push_back(summary(cands[i], static_cast<int>(i) + 1, s.mean_edge_length()));
  nlohmann::json timings = nlohmann::json::array();
  for (const StageTiming& t : s.timings())
    timings.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
  return {{"candidates", list}, {"complete_wires", s.complete_wires()}, {"timings", timings}};
}

nlohmann::json edited_result(const Session& s) {
  const EditedCandidate& e = s.edited();
  nlohmann::json edits = nlohmann::json::array();
  for (const EditRecord& r : e.edits) {
    nlohmann::json j = r.args;
    j["op"] = r.op;
    edits.push_back(std::move(j));
  }
  nlohmann::json sites = nlohmann::json::array();
  for (std::size_t i = 0; i < e.wire.sites.size(); ++i)
    sites.push_back({{"index", i},
                     {"position", point_json(e.wire.sites[i].landmark.position)},
                     {"user_added", e.wire.sites[i].landmark.user_added},
                     {"removed", e.wire.sites[i].removed}});
  return {{"rank", e.rank},
          {"summary", summary(e.candidate, e.rank, s.mean_edge_length())},
          {"candidate", candidate_json(e.candidate, e.rank)},
          {"pieces", pieces_json(e.wire, s.model().working.mesh)},
          {"sites", sites},
          {"edits", edits},
          {"smoothness", e.smoothness},
          {"can_undo", s.can_undo()},
          {"can_redo", s.can_redo()}};
}

// Opens in a new session and keeps it only when the model could be loaded, so that a failed open
// leaves the session as it was.
nlohmann::json open_model(Session& session, const nlohmann::json& p, const Progress& progress) {
  GenerateParams params;
  set_params(params, object_field(p, "options"));
  Session s;
  if (p.contains("mesh")) {
    const nlohmann::json& m = object_field(p, "mesh");
    TriMesh mesh;
    mesh.V = rows_of<Eigen::MatrixX3d, double>(field(m, "vertices"), "vertices");
    mesh.F = rows_of<Eigen::MatrixX3i, int>(field(m, "triangles"), "triangles");
    s.open(mesh, p.value("name", std::string("mesh")), params);
  } else {
    s.open(std::filesystem::path(text_field(p, "model")), params);
  }
  s.set_threads(session.params().generate.search.threads);
  s.update(progress, Stage::kGeodesics);
  session = std::move(s);
  return model_summary(session);
}

nlohmann::json fabricate(Session& s, const nlohmann::json& p, const Progress& progress) {
  FabricationParams fp;
  set_params(fp, object_field(p, "options"));
  const std::filesystem::path dir = text_field(p, "dir");
  if (!p.contains("curve")) return s.fabricate(dir, fp, p.value("rank", 0), progress);
  // A curve edited in the host (its control points, a closed uniform cubic B-spline).
  const nlohmann::json& c = object_field(p, "curve");
  const Eigen::MatrixX3d cps =
      rows_of<Eigen::MatrixX3d, double>(field(c, "control_points"), "control_points");
  if (cps.rows() < 4)
    throw ParamsError("control_points", "a closed curve needs at least 4 control points");
  const ClosedBSpline spline = make_closed_bspline(cps);
  const std::string units = c.value("units", std::string("model"));
  if (units != "model" && units != "mm")
    throw ParamsError("units", "curve units must be 'model' or 'mm', got '" + units + "'");
  WireSource source;
  source.label = c.value("label", std::string("edited curve"));
  source.file = s.model_file().string();
  source.model_file = s.model_file().string();
  source.edited = true;
  WireFrame frame;
  frame.up = s.params().generate.features.camera.up;
  frame.view = s.resolved_views().front();
  return write_fabrication_pack(spline, fp, source, frame, dir, progress,
                                units == "mm" ? std::optional<double>(1.0) : std::nullopt);
}

using Method = std::function<nlohmann::json(Session&, const nlohmann::json&, const Progress&)>;

// The model, its options, generating and the files.
std::vector<std::pair<std::string, Method>> model_methods() {
  return {{"open", open_model},
          {"set",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             return nlohmann::json{{"stale", stage_names(s.set(object_field(p, "options")))}};
           }},
          {"generate",
           [](Session& s, const nlohmann::json& p, const Progress& progress) {
             if (p.contains("options")) s.set(object_field(p, "options"));
             s.update(progress);
             return candidates_result(s);
           }},
          {"save",
           [](Session& s, const nlohmann::json& p, const Progress& progress) {
             const std::filesystem::path dir = text_field(p, "dir");
             s.save(dir, progress);
             return nlohmann::json{{"dir", dir.string()}};
           }},
          {"fabricate", fabricate},
          {"features",
           [](Session& s, const nlohmann::json&, const Progress& progress) {
             s.update(progress, Stage::kAttraction);
             return features_json(s.model_file(), s.model().working.mesh, s.mean_edge_length(),
                                  s.features(), to_json(s.params()));
           }},
          {"params",
           [](Session&, const nlohmann::json&, const Progress&) { return param_table_json(); }}};
}

// The candidates and choosing one.
std::vector<std::pair<std::string, Method>> candidate_methods() {
  return {{"candidates",
           [](Session& s, const nlohmann::json&, const Progress&) { return candidates_result(s); }},
          {"candidate",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             const int rank = integer_field(p, "rank");
             const auto& c = s.candidates();
             if (rank < 1 || rank > static_cast<int>(c.size()))
               throw OptionError("rank", "rank " + std::to_string(rank) +
                                             " is not a candidate (1 to " +
                                             std::to_string(c.size()) + ")");
             return candidate_json(c[rank - 1], rank);
           }},
          {"select", [](Session& s, const nlohmann::json& p, const Progress&) {
             s.select(integer_field(p, "rank"));
             return edited_result(s);
           }}};
}

// The edits of the chosen candidate and their history.
std::vector<std::pair<std::string, Method>> edit_methods() {
  return {{"edited",
           [](Session& s, const nlohmann::json&, const Progress&) { return edited_result(s); }},
          {"edit.add_site",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.add_site(point_field(p, "point"));
             return edited_result(s);
           }},
          {"edit.remove_site",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.remove_site(integer_field(p, "site"));
             return edited_result(s);
           }},
          {"edit.drag",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.drag(point_field(p, "point"));
             return edited_result(s);
           }},
          {"edit.lock",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.lock(integers_field(p, "pieces"));
             return edited_result(s);
           }},
          {"edit.unlock",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.unlock(integers_field(p, "pieces"));
             return edited_result(s);
           }},
          {"edit.move_start",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.move_start(number_field(p, "arc"));
             return edited_result(s);
           }},
          {"edit.smoothness",
           [](Session& s, const nlohmann::json& p, const Progress&) {
             s.set_smoothness(number_field(p, "value"));
             return edited_result(s);
           }},
          {"undo",
           [](Session& s, const nlohmann::json&, const Progress&) {
             s.undo();
             return edited_result(s);
           }},
          {"redo", [](Session& s, const nlohmann::json&, const Progress&) {
             s.redo();
             return edited_result(s);
           }}};
}

const std::map<std::string, Method, std::less<>>& methods() {
  static const std::map<std::string, Method, std::less<>> m = [] {
    std::map<std::string, Method, std::less<>> all;
    for (auto part : {model_methods, candidate_methods, edit_methods})
      for (auto& [name, method] : part()) all.emplace(name, std::move(method));
    return all;
  }();
  return m;
}

}  // namespace

RpcHandler::RpcHandler(Session& session) : session_(session) {}

bool RpcHandler::is_method(std::string_view method) {
  return method == "cancel" || method == "shutdown" || methods().count(method) > 0;
}

nlohmann::json RpcHandler::dispatch(const RpcRequest& r, const Progress& progress) {
  if (r.method == "shutdown") {
    shutdown_ = true;
    return nullptr;
  }
  const auto it = methods().find(r.method);
  if (it == methods().end()) throw std::out_of_range(r.method);
  if (!r.params.is_object())
    throw ParamsError("params", "params must be an object of named parameters");
  return it->second(session_, r.params, progress);
}

nlohmann::json RpcHandler::handle(const RpcRequest& r, const Progress& progress) {
  if (!is_method(r.method) || r.method == "cancel")
    return rpc_error(r.id, kRpcMethodNotFound, "method not found: '" + r.method + "'");
  try {
    return rpc_result(r.id, dispatch(r, progress));
  } catch (const ParamsError& e) {
    return rpc_error(r.id, kRpcInvalidParams, e.what(), {{"key", e.key()}});
  } catch (const OptionError& e) {
    return rpc_error(r.id, kRpcInvalidParams, e.what(),
                     e.key().empty() ? nlohmann::json(nullptr) : nlohmann::json{{"key", e.key()}});
  } catch (const InputError& e) {
    return rpc_error(r.id, kRpcInputError, e.what(), {{"file", e.file()}});
  } catch (const OutputError& e) {
    return rpc_error(r.id, kRpcInputError, std::string("cannot write ") + e.what(),
                     {{"file", e.path()}});
  } catch (const Cancelled&) {
    return rpc_error(r.id, kRpcCancelled, "cancelled");
  } catch (const std::bad_alloc&) {
    return rpc_error(r.id, kRpcInternalError, "internal error: out of memory");
  } catch (const std::exception& e) {
    return rpc_error(r.id, kRpcInternalError, std::string("internal error: ") + e.what());
  }
}

}  // namespace ws

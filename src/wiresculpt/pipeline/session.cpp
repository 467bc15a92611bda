#include "wiresculpt/pipeline/session.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/geometry/operators.h"
#include "wiresculpt/mesh/closest_point.h"
#include "wiresculpt/pipeline/documents.h"

namespace ws {

// One consistent set of stage results. Immutable once committed: an update copies it (the
// pointers), replaces what it re-runs and commits the copy.
struct Session::State {
  std::filesystem::path file;                // the model file, or the name of a mesh in memory
  std::shared_ptr<const TriMesh> in_memory;  // the mesh given in memory, if any
  GenerateParams params;
  StageSet stale = StageSet().set();
  // kModel
  std::shared_ptr<const Model> model;
  std::shared_ptr<const SurfaceGraph> graph;
  std::shared_ptr<const ClosestPointQuery> closest;
  std::shared_ptr<const Eigen::VectorXd> mass;
  // kGeodesics .. kAttraction
  std::shared_ptr<const HeatGeodesics> heat;
  std::shared_ptr<const Curvature> curvature;
  std::shared_ptr<const LandmarkSet> landmarks;
  std::shared_ptr<const FeatureStage> features;  // views, lines and attraction with the above
  // kSearch .. kSplines
  std::shared_ptr<const SearchStage> search;
  std::shared_ptr<const Eigen::VectorXd> feature_field;
  std::shared_ptr<const std::vector<WireEnergy>> energies;
  std::shared_ptr<const FittedWires> fits;
  std::shared_ptr<const std::vector<Candidate>> candidates;
  std::vector<std::vector<int>> locks;  // locked runs every regenerated wire keeps
  std::vector<StageTiming> timings;
};

// The edit history of the selected candidate: states[0] is the candidate as selected.
struct Session::History {
  std::vector<std::shared_ptr<const EditedCandidate>> states;
  std::size_t current = 0;
  const std::shared_ptr<const EditedCandidate>* now() const {
    return states.empty() ? nullptr : &states[current];
  }
};

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool has_auto_view(const GenerateParams& p) {
  for (const ViewDirection& v : p.generate.features.views)
    if (v.automatic) return true;
  return false;
}

// The landmarks the search visits: those not on a locked run (a run keeps its own).
std::vector<Landmark> free_sites(const LandmarkSet& set,
                                 const std::vector<std::vector<int>>& runs) {
  std::vector<int> on_runs;
  for (const auto& r : runs) on_runs.insert(on_runs.end(), r.begin(), r.end());
  std::sort(on_runs.begin(), on_runs.end());
  std::vector<Landmark> out;
  for (const Landmark& l : set.sites)
    if (!std::binary_search(on_runs.begin(), on_runs.end(), l.vertex)) out.push_back(l);
  return out;
}

}  // namespace

Session::Session() : state_(std::make_shared<State>()), history_(std::make_unique<History>()) {}
Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

void Session::open(const std::filesystem::path& model, const nlohmann::json& options) {
  GenerateParams params;
  if (!options.is_null()) set_params(params, options);
  open(model, params);
}

void Session::open(const std::filesystem::path& model, const GenerateParams& params) {
  params.validate();
  auto next = std::make_shared<State>();
  next->file = model;
  next->params = params;
  state_ = std::move(next);
  *history_ = {};
}

void Session::open(const TriMesh& mesh, const std::string& name, const GenerateParams& params) {
  open(std::filesystem::path(name), params);
  auto next = std::make_shared<State>(*state_);
  next->in_memory = std::make_shared<const TriMesh>(mesh);
  state_ = std::move(next);
}

void Session::set_threads(int threads) {
  if (threads < 0)
    throw OptionError("threads", "threads must be >= 0, got " + std::to_string(threads));
  auto next = std::make_shared<State>(*state_);
  next->params.generate.search.threads = threads;
  state_ = std::move(next);
}

bool Session::is_open() const { return !state_->file.empty(); }
const std::filesystem::path& Session::model_file() const { return state_->file; }
const GenerateParams& Session::params() const { return state_->params; }
StageSet Session::stale() const { return state_->stale; }

StageSet Session::set(const nlohmann::json& options) {
  auto next = std::make_shared<State>(*state_);
  StageSet stale = set_params(next->params, options);
  if (stale.test(static_cast<int>(Stage::kLandmarks)) && has_auto_view(next->params))
    stale |= downstream_of(Stage::kFeatureLines);  // the automatic view looks at the sites
  next->stale |= stale;
  state_ = std::move(next);
  return stale;
}

void Session::require_model() const {
  if (!is_open()) throw OptionError("model", "model: no model is open");
}

namespace {

// The stages of an update, each on the state being made (a copy of the committed one).

void run_model(Session::State& s, const Progress& progress) {
  ModelOptions mo = s.params.model;
  mo.map_input_vertices = false;
  mo.keep_input_meshes = false;  // the session runs on the working mesh only
  auto model =
      std::make_shared<Model>(s.in_memory ? load_model(*s.in_memory, s.file.string(), mo, progress)
                                          : load_model(s.file, mo, progress));
  s.graph = std::make_shared<SurfaceGraph>(model->working.mesh);
  s.closest = std::make_shared<ClosestPointQuery>(model->working.mesh);
  s.mass = std::make_shared<Eigen::VectorXd>(lumped_mass_diagonal(model->working.mesh));
  s.model = std::move(model);
}

void run_geodesics(Session::State& s, const Progress& progress) {
  progress.report("factor", 0.0);
  s.heat = std::make_shared<HeatGeodesics>(s.model->working.mesh, s.params.heat_options());
  progress.report("factor", 1.0);
  progress.check_cancel();
}

void run_curvature(Session::State& s, const Progress& progress) {
  progress.report("curvature", 0.0);
  s.curvature = std::make_shared<Curvature>(
      compute_curvature(s.model->working.mesh, s.params.generate.features.curvature));
  progress.report("curvature", 1.0);
  progress.check_cancel();
}

void run_landmarks(Session::State& s, const Progress& progress) {
  const TriMesh& mesh = s.model->working.mesh;
  const FeatureStageOptions& o = s.params.generate.features;
  LandmarkSet set = detect_landmarks(mesh, o.landmarks, progress, s.heat.get());
  s.landmarks = std::make_shared<LandmarkSet>(apply_edits(std::move(set), mesh, o.edits));
  progress.check_cancel();
  if (s.features && !s.stale.test(static_cast<int>(Stage::kFeatureLines))) {
    auto fs = std::make_shared<FeatureStage>(*s.features);  // new sites, the same lines
    fs->landmarks = *s.landmarks;
    s.features = std::move(fs);
  }
}

void run_feature_lines(Session::State& s, const Progress& progress) {
  s.features = std::make_shared<FeatureStage>(feature_lines_stage(
      *s.model, *s.heat, *s.curvature, *s.landmarks, s.params.generate.features, progress));
  s.stale.reset(static_cast<int>(Stage::kAttraction));  // made with the lines
}

// Only a and b changed: the same lines and distance, new attraction weights.
void run_attraction(Session::State& s, const Progress&) {
  auto fs = std::make_shared<FeatureStage>(*s.features);
  fs->attraction =
      attraction_weights(fs->distance_to_features, s.params.generate.features.attraction,
                         s.model->working.mean_edge_length);
  s.features = std::move(fs);
}

void run_search(Session::State& s, const Progress& progress) {
  const std::vector<Landmark> sites = free_sites(s.features->landmarks, s.locks);
  if (sites.empty() && s.locks.empty())
    throw InputError(s.file.string(), "no landmark sites were found");
  s.search = std::make_shared<SearchStage>(run_search_stage(
      *s.model, *s.heat, *s.graph, *s.features, s.params.generate, sites, s.locks, progress));
}

void run_ranking(Session::State& s, const Progress&) {
  const GenerateOptions& g = s.params.generate;
  const double lbar = s.model->working.mean_edge_length;
  s.feature_field = std::make_shared<Eigen::VectorXd>(
      feature_field(s.features->distance_to_features, lbar, g.rank));
  s.energies = std::make_shared<std::vector<WireEnergy>>(
      rank_wires(s.search->wires, *s.feature_field, *s.mass, lbar, g.rank, g.search.threads));
}

void run_splines(Session::State& s, const Progress& progress) {
  const GenerateOptions& g = s.params.generate;
  s.fits = std::make_shared<FittedWires>(
      fit_wires(s.search->wires, *s.features, s.model->working.mesh, g.fit,
                s.model->working.mean_edge_length, g.search.threads, progress));
}

}  // namespace

void Session::update(const Progress& progress, Stage last) {
  require_model();
  auto next = std::make_shared<State>(*state_);
  State& s = *next;
  s.timings.clear();
  // Locked pieces of the wire being edited are kept in every wire a new search makes.
  if (const auto* e = history_->now(); e && s.stale.test(static_cast<int>(Stage::kSearch)))
    s.locks = locked_runs((*e)->wire);
  using Run = void (*)(State&, const Progress&);
  // In the order they run (landmarks before the feature lines: an automatic view looks at them).
  const std::pair<Stage, Run> stages[] = {{Stage::kModel, run_model},
                                          {Stage::kGeodesics, run_geodesics},
                                          {Stage::kCurvature, run_curvature},
                                          {Stage::kLandmarks, run_landmarks},
                                          {Stage::kFeatureLines, run_feature_lines},
                                          {Stage::kAttraction, run_attraction},
                                          {Stage::kSearch, run_search},
                                          {Stage::kRanking, run_ranking},
                                          {Stage::kSplines, run_splines}};
  bool new_candidates = false;
  for (const auto& [stage, run] : stages) {
    if (static_cast<int>(stage) > static_cast<int>(last) || !s.stale.test(static_cast<int>(stage)))
      continue;
    const Clock::time_point t0 = Clock::now();
    run(s, progress);
    s.timings.push_back({stage_name(stage), seconds_since(t0)});
    s.stale.reset(static_cast<int>(stage));
    new_candidates = new_candidates || stage >= Stage::kSearch;
  }
  if (new_candidates)
    s.candidates = std::make_shared<std::vector<Candidate>>(
        select_candidates(s.search->wires, *s.energies, *s.fits, s.params.generate));
  state_ = std::move(next);
  if (new_candidates) *history_ = {};  // the candidates changed: a new start
}

const Model& Session::model() const {
  if (!state_->model) throw OptionError("model", "no model is loaded (open one first)");
  return *state_->model;
}

const FeatureStage& Session::features() const {
  if (!state_->features)
    throw OptionError("features", "the features have not been computed yet (generate first)");
  return *state_->features;
}

const std::vector<Candidate>& Session::candidates() const {
  if (!state_->candidates || state_->stale.test(static_cast<int>(Stage::kRanking)))
    throw OptionError("candidates", "there are no current candidates (generate first)");
  return *state_->candidates;
}

int Session::complete_wires() const {
  return state_->search ? static_cast<int>(state_->search->wires.size()) : 0;
}

double Session::mean_edge_length() const { return model().working.mean_edge_length; }
const std::vector<StageTiming>& Session::timings() const { return state_->timings; }

std::vector<ViewDirection> Session::resolved_views() const {
  if (!state_->features) return state_->params.generate.features.views;
  std::vector<ViewDirection> out;
  for (const View& v : state_->features->views) out.push_back(v.angles);
  return out;
}

// ---- the selected candidate and its edits ----------------------------------------------------

namespace {

// What edits route with, from a state whose candidates are current.
EditContext edit_context(const GenerateParams& p, const Model& model, const SurfaceGraph& graph,
                         const HeatGeodesics& heat, const ClosestPointQuery& closest,
                         const FeatureStage& fs) {
  EditContext ctx;
  ctx.mesh = &model.working.mesh;
  ctx.graph = &graph;
  ctx.heat = &heat;
  ctx.closest = &closest;
  ctx.attraction = &fs.attraction;
  ctx.repulsion = p.generate.search.repulsion;
  ctx.across = fs.views.front().right;
  const double lbar = model.working.mean_edge_length;
  ctx.mean_edge_length = lbar;
  ctx.site_edge_length = p.generate.search.site_edge_length * lbar;
  // A point a little off the surface (a picked point on a coarser display mesh, a 3D cursor) is
  // still meant to be on it; farther than 2 l̄ it is not.
  ctx.max_point_distance = 2.0 * lbar;
  return ctx;
}

}  // namespace

// The candidate an edited wire makes: its path, energy, spline and metrics.
namespace {

Candidate evaluate_wire(const EditableWire& w, double smoothness, const GenerateParams& p,
                        const Model& model, const FeatureStage& fs,
                        const Eigen::VectorXd& feature_field, const Eigen::VectorXd& mass) {
  const TriMesh& mesh = model.working.mesh;
  const double lbar = model.working.mean_edge_length;
  const FlatWire f = flatten(w, mesh);
  Candidate c;
  c.path.vertices = f.vertices;
  c.path.site_order = f.site_order;
  c.path.length = f.length;
  for (const WirePiece& piece : w.pieces)
    for (const auto& d : piece.distances) c.path.piece_distances.push_back(d);
  Eigen::VectorXf d =
      Eigen::VectorXf::Constant(mesh.num_vertices(), std::numeric_limits<float>::infinity());
  for (const auto& field : c.path.piece_distances) d = d.cwiseMin(*field);
  c.path.distance = d.cast<double>();
  // The coverage score of an edited wire: its warped length with the attraction alone.
  const Warp warp{&fs.attraction, nullptr};
  for (std::size_t i = 1; i < f.vertices.size(); ++i) {
    const int a = f.vertices[i - 1], b = f.vertices[i];
    if (a != b) c.path.warped_length += warp.length(a, b, (mesh.vertex(a) - mesh.vertex(b)).norm());
  }
  c.energy = wire_energy(c.path.distance, c.path.piece_distances, feature_field, mass, lbar,
                         p.generate.rank);
  FitOptions fo = p.generate.fit;
  fo.mean_edge_length = lbar;
  fo.smoothness = smoothness;
  fo.pins = f.pins;
  WireFit wf;
  wf.path_points = f.points;
  wf.fit = fit_closed_bspline(f.points, fo);
  wf.samples = wf.fit.spline.sample_by_arc_length(0.5 * lbar);
  c.metrics = measure_wire(c.path, wf, fs, mesh, lbar);
  // Sites of the edited wire: those not removed, and which of them it passes.
  std::vector<int> on_wire = f.vertices;
  std::sort(on_wire.begin(), on_wire.end());
  c.metrics.sites_total = c.metrics.sites_visited = 0;
  for (const WireSite& s : w.sites) {
    if (s.removed) continue;
    ++c.metrics.sites_total;
    c.metrics.sites_visited +=
        std::binary_search(on_wire.begin(), on_wire.end(), s.landmark.vertex);
  }
  c.fit = std::move(wf.fit);
  c.path_points = std::move(wf.path_points);
  c.samples = std::move(wf.samples);
  return c;
}

}  // namespace

void Session::select(int rank) {
  const std::vector<Candidate>& cands = candidates();
  if (rank < 1 || rank > static_cast<int>(cands.size()))
    throw OptionError("rank", "rank " + std::to_string(rank) + " is not a candidate (1 to " +
                                  std::to_string(cands.size()) + ")");
  const State& s = *state_;
  auto e = std::make_shared<EditedCandidate>();
  e->rank = rank;
  e->candidate = cands[rank - 1];
  e->wire =
      editable_wire(e->candidate.path, s.search->sites, s.search->edges, s.search->num_fixed_runs);
  e->smoothness = s.params.generate.fit.smoothness;
  history_->states = {std::move(e)};
  history_->current = 0;
}

bool Session::has_selection() const { return history_->now() != nullptr; }

const EditedCandidate& Session::edited() const {
  const auto* e = history_->now();
  if (!e) throw OptionError("rank", "no candidate is selected (select one first)");
  return **e;
}

void Session::push_edit(EditedCandidate next) {
  History& h = *history_;
  h.states.resize(h.current + 1);  // an edit after undos drops the undone ones
  h.states.push_back(std::make_shared<EditedCandidate>(std::move(next)));
  h.current = h.states.size() - 1;
}

namespace {

nlohmann::json point_json(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

void Session::apply_edit(EditRecord record, double smoothness, const EditOp& op) {
  const EditedCandidate& cur = edited();
  const State& st = *state_;
  if (st.stale.any())
    throw OptionError("options",
                      "the options changed since the candidates were made: generate "
                      "again before editing");
  const EditContext ctx =
      edit_context(st.params, *st.model, *st.graph, *st.heat, *st.closest, *st.features);
  EditedCandidate next;
  next.rank = cur.rank;
  next.wire = op(cur.wire, ctx);
  next.smoothness = smoothness;
  next.candidate = evaluate_wire(next.wire, smoothness, st.params, *st.model, *st.features,
                                 *st.feature_field, *st.mass);
  next.edits = cur.edits;
  next.edits.push_back(std::move(record));
  push_edit(std::move(next));
}

void Session::add_site(const Vec3& point) {
  apply_edit(
      {"add_site", {{"point", point_json(point)}}}, edited().smoothness,
      [&](const EditableWire& w, const EditContext& ctx) { return ws::add_site(w, ctx, point); });
}

void Session::remove_site(int site) {
  apply_edit(
      {"remove_site", {{"site", site}}}, edited().smoothness,
      [&](const EditableWire& w, const EditContext& ctx) { return ws::remove_site(w, ctx, site); });
}

void Session::drag(const Vec3& point) {
  apply_edit(
      {"drag", {{"point", point_json(point)}}}, edited().smoothness,
      [&](const EditableWire& w, const EditContext& ctx) { return drag_through(w, ctx, point); });
}

void Session::lock(const std::vector<int>& pieces) {
  apply_edit(
      {"lock", {{"pieces", pieces}}}, edited().smoothness,
      [&](const EditableWire& w, const EditContext&) { return set_locked(w, pieces, true); });
}

void Session::unlock(const std::vector<int>& pieces) {
  apply_edit(
      {"unlock", {{"pieces", pieces}}}, edited().smoothness,
      [&](const EditableWire& w, const EditContext&) { return set_locked(w, pieces, false); });
}

void Session::move_start(double arc) {
  apply_edit({"move_start", {{"arc", arc}}}, edited().smoothness,
             [&](const EditableWire& w, const EditContext& ctx) {
               return ws::move_start(w, *ctx.mesh, arc);
             });
}

void Session::set_smoothness(double value) {
  if (!(std::isfinite(value) && value >= 0.0 && value <= 1e6))
    throw OptionError("value", "smoothness must be in [0, 1000000], got " + format_shortest(value));
  apply_edit({"smoothness", {{"value", value}}}, value,
             [](const EditableWire& w, const EditContext&) { return w; });
}

bool Session::can_undo() const { return history_->now() && history_->current > 0; }
bool Session::can_redo() const {
  return history_->now() && history_->current + 1 < history_->states.size();
}

void Session::undo() {
  if (!can_undo()) throw OptionError("undo", "there is no edit to undo");
  --history_->current;
}

void Session::redo() {
  if (!can_redo()) throw OptionError("redo", "there is no undone edit to redo");
  ++history_->current;
}

std::shared_ptr<const SessionSnapshot> Session::snapshot() const {
  auto snap = std::make_shared<SessionSnapshot>();
  snap->model = state_->model;
  snap->features = state_->features;
  snap->candidates = state_->candidates;
  if (const auto* e = history_->now()) snap->edited = *e;
  snap->mean_edge_length = state_->model ? state_->model->working.mean_edge_length : 0.0;
  return snap;
}

namespace {

nlohmann::json sites_json(const EditableWire& w) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t i = 0; i < w.sites.size(); ++i) {
    const WireSite& s = w.sites[i];
    a.push_back({{"index", i},
                 {"position", point_json(s.landmark.position)},
                 {"user_added", s.landmark.user_added},
                 {"removed", s.removed}});
  }
  return a;
}

}  // namespace

nlohmann::json pieces_json(const EditableWire& w, const TriMesh& mesh) {
  nlohmann::json a = nlohmann::json::array();
  double arc = 0.0;
  for (int k = 0; k < w.num_pieces(); ++k) {
    const WirePiece& p = w.pieces[w.piece_at(k)];
    const int from = k == 0 ? w.start_offset : 0;
    double len = 0.0;
    for (std::size_t i = from + 1; i < p.vertices.size(); ++i)
      len += (mesh.vertex(p.vertices[i]) - mesh.vertex(p.vertices[i - 1])).norm();
    nlohmann::json j{{"index", k},
                     {"site", p.site >= 0 ? nlohmann::json(p.site) : nlohmann::json(nullptr)},
                     {"locked", p.locked},
                     {"via", p.pin ? point_json(*p.pin) : nlohmann::json(nullptr)},
                     {"from", point_json(mesh.vertex(p.vertices[from]))},
                     {"to", point_json(mesh.vertex(p.vertices.back()))},
                     {"start_arc", arc},
                     {"length", len}};
    arc += len;
    a.push_back(std::move(j));
  }
  // The head of the start piece closes the loop; it belongs to piece 0 and is not listed again.
  return a;
}

void Session::save(const std::filesystem::path& dir, const Progress& progress) const {
  const State& s = *state_;
  const Model& m = model();
  GenerateRecord r;
  r.model_file = s.file;
  r.input_vertices = m.num_input_vertices();
  r.input_triangles = m.input_triangles;
  r.working = &m.working.mesh;
  r.mean_edge_length = m.working.mean_edge_length;
  r.views = resolved_views();
  r.parameters = to_json(s.params);
  // The views as chosen ("auto" resolved), so that params.json repeats the run as it was.
  r.parameters["view"] = nlohmann::json::array();
  for (const ViewDirection& v : r.views) r.parameters["view"].push_back(v.name);
  r.camera = s.params.generate.features.camera;
  r.landmarks = &features().landmarks;
  r.candidates = &candidates();
  r.complete_wires = complete_wires();
  EditedRecord er;
  if (const auto* e = history_->now(); e && !(*e)->edits.empty()) {
    er.candidate = &(*e)->candidate;
    er.rank = (*e)->rank;
    er.edits = nlohmann::json::array();
    for (const EditRecord& rec : (*e)->edits) {
      nlohmann::json j = rec.args;
      j["op"] = rec.op;
      er.edits.push_back(std::move(j));
    }
    er.sites = sites_json((*e)->wire);
    er.pieces = pieces_json((*e)->wire, m.working.mesh);
    r.edited = &er;
  }
  std::vector<std::pair<std::string, std::string>> files = generate_files(r, progress);
  nlohmann::json t = nlohmann::json::object();
  nlohmann::json stages = nlohmann::json::array();
  double total = 0.0;
  for (const StageTiming& st : s.timings) {
    stages.push_back({{"stage", st.stage}, {"seconds", st.seconds}});
    total += st.seconds;
  }
  t["stages"] = stages;
  t["total_seconds"] = total;
  t["threads"] = s.params.generate.search.threads;
  files.emplace_back("timings.json", t.dump(1) + "\n");
  write_generate_files(dir, files);
}

nlohmann::json Session::fabricate(const std::filesystem::path& dir, const FabricationParams& fp,
                                  int rank, const Progress& progress) const {
  const State& s = *state_;
  const Candidate* c = nullptr;
  WireSource source;
  source.file = s.file.string();
  source.model_file = s.file.string();
  if (rank > 0) {
    const std::vector<Candidate>& cands = candidates();
    if (rank > static_cast<int>(cands.size()))
      throw OptionError("rank", "rank " + std::to_string(rank) + " is not a candidate (1 to " +
                                    std::to_string(cands.size()) + ")");
    c = &cands[rank - 1];
    source.label = "candidate " + std::to_string(rank);
    source.rank = rank;
  } else {
    const EditedCandidate& e = edited();
    c = &e.candidate;
    source.rank = e.rank;
    source.edited = !e.edits.empty();
    source.label = (source.edited ? "edited candidate " : "candidate ") + std::to_string(e.rank);
  }
  WireFrame frame;
  frame.up = s.params.generate.features.camera.up;
  frame.view = resolved_views().front();
  return write_fabrication_pack(c->fit.spline, fp, source, frame, dir, progress);
}

}  // namespace ws

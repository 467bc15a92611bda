// The studio's action layer (actions.h): calls on ws::Session, published for the window.
#include "actions.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/files.h"
#include "wiresculpt/export/curve_files.h"
#include "wiresculpt/fabricate/contacts.h"
#include "wiresculpt/fabricate/sizing.h"
#include "wiresculpt/fabricate/tight_spots.h"
#include "wiresculpt/mesh/io.h"
#include "wiresculpt/pipeline/fabricate.h"

namespace ws::studio {

namespace {

Vec3 up_vector(UpAxis up) { return up == UpAxis::kZ ? Vec3::UnitZ() : Vec3::UnitY(); }

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

Vec3 point_arg(const nlohmann::json& v, const char* key) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number())
    throw OptionError(key, std::string(key) + " must be a point [x, y, z]");
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

std::vector<int> pieces_arg(const nlohmann::json& v) {
  std::vector<int> out;
  if (v.is_number_integer()) return {v.get<int>()};
  if (!v.is_array()) throw OptionError("pieces", "pieces must be a list of piece numbers");
  for (const auto& x : v) {
    if (!x.is_number_integer()) throw OptionError("pieces", "pieces must be integers");
    out.push_back(x.get<int>());
  }
  return out;
}

std::string text_arg(const nlohmann::json& v, const char* key) {
  if (!v.is_string() || v.get<std::string>().empty())
    throw OptionError(key, std::string(key) + " must be a file or folder name");
  return v.get<std::string>();
}

// Angles to a tenth of a degree, as parse_view reads them back ("12.5", never "1e-05").
std::string format_number(double v) {
  v = std::round(v * 10.0) / 10.0;
  if (v == 0.0) v = 0.0;  // no "-0"
  std::ostringstream s;
  s << v;
  return s.str();
}

std::filesystem::path config_file() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  std::filesystem::path base;
  if (xdg && *xdg)
    base = xdg;
  else if (home && *home)
    base = std::filesystem::path(home) / ".config";
  else
    return {};
  return base / "wiresculpt" / "studio.json";
}

}  // namespace

ViewDirection Camera::direction() const {
  // Azimuth in (-180, 180], elevation in [-90, 90], to a tenth of a degree: the view parse_view
  // reads back from the name.
  const double az = std::remainder(azimuth_deg, 360.0);
  const double el = std::clamp(elevation_deg, -90.0, 90.0);
  return parse_view(format_number(az) + "," + format_number(el));
}

std::string describe_error(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const Cancelled&) {
    return "cancelled";
  } catch (const OutputError& e) {
    return std::string("error: cannot write ") + e.what();
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  } catch (const OptionError& e) {
    return std::string("error: ") + e.what();
  } catch (const std::bad_alloc&) {
    return "internal error: out of memory";
  } catch (const std::exception& e) {
    return std::string("internal error: ") + e.what();
  } catch (...) {
    return "internal error: unknown";
  }
}

Studio::Studio() { publish(); }

void Studio::open(const std::filesystem::path& model, const Progress& progress) {
  if (model.empty()) throw OptionError("open", "open needs a model file");
  // Keep what was set before (the window's panel), drop the previous model's views collection.
  nlohmann::json keep = session_.is_open() ? to_json(session_.params()) : preset_;
  Session next;
  next.open(model, keep);
  next.update(progress, Stage::kModel);  // reads the model now, so errors show at once
  session_ = std::move(next);
  markers_ = {};
  report_ = nullptr;
  report_dir_.clear();
  add_recent_file(model);
  publish();
}

StageSet Studio::set(const nlohmann::json& options) {
  if (!options.is_object()) throw OptionError("set", "set needs an object of params keys");
  if (!session_.is_open()) {
    // Nothing open yet: check the values against a throwaway parameter set.
    GenerateParams p;
    set_params(p, preset_);
    set_params(p, options);
    preset_.update(options);
    publish();
    return {};
  }
  StageSet s = session_.set(options);
  publish();
  return s;
}

void Studio::set_fabrication(const nlohmann::json& options) {
  if (!options.is_object()) throw OptionError("fabrication", "fabrication needs an object");
  FabricationParams p = fabrication_;
  set_params(p, options);
  p.resolve(up_vector(session_.is_open() ? session_.params().generate.features.camera.up
                                         : UpAxis::kY));  // cross-checks
  fabrication_ = p;
  refresh_markers();
  publish();
}

void Studio::generate(const Progress& progress) {
  if (!session_.is_open()) throw OptionError("open", "no model is open");
  const bool search_stale = session_.stale().test(static_cast<int>(Stage::kSearch)) ||
                            session_.stale().test(static_cast<int>(Stage::kRanking));
  session_.update(progress);
  const int n = static_cast<int>(session_.candidates().size());
  if (n > 0 && (!session_.has_selection() || search_stale))
    session_.select(1);  // a new ranking: its best
  refresh_markers();
  publish();
}

void Studio::collect_view() {
  ViewDirection d = camera().direction();
  collected_.push_back(d);
  publish();
}

void Studio::clear_views() {
  collected_.clear();
  publish();
}

void Studio::generate_from_view(const Progress& progress) {
  std::vector<ViewDirection> views = collected_;
  const ViewDirection here = camera().direction();
  const bool have = std::any_of(views.begin(), views.end(), [&](const ViewDirection& v) {
    return v.azimuth_deg == here.azimuth_deg && v.elevation_deg == here.elevation_deg;
  });
  if (!have) views.push_back(here);
  nlohmann::json names = nlohmann::json::array();
  for (const ViewDirection& v : views) names.push_back(v.name);
  set({{"view", names}});
  generate(progress);
}

void Studio::select(int rank) {
  session_.select(rank);
  refresh_markers();
  publish();
}

#define WS_STUDIO_EDIT(call) \
  do {                       \
    call;                    \
    refresh_markers();       \
    publish();               \
  } while (0)

void Studio::add_site(const Vec3& p) { WS_STUDIO_EDIT(session_.add_site(p)); }
void Studio::remove_site(int site) { WS_STUDIO_EDIT(session_.remove_site(site)); }
void Studio::drag(const Vec3& p) { WS_STUDIO_EDIT(session_.drag(p)); }
void Studio::lock(const std::vector<int>& pieces) { WS_STUDIO_EDIT(session_.lock(pieces)); }
void Studio::unlock(const std::vector<int>& pieces) { WS_STUDIO_EDIT(session_.unlock(pieces)); }
void Studio::move_start(double arc) { WS_STUDIO_EDIT(session_.move_start(arc)); }
void Studio::set_smoothness(double v) { WS_STUDIO_EDIT(session_.set_smoothness(v)); }
void Studio::undo() { WS_STUDIO_EDIT(session_.undo()); }
void Studio::redo() { WS_STUDIO_EDIT(session_.redo()); }
#undef WS_STUDIO_EDIT

nlohmann::json Studio::fabricate(const std::filesystem::path& dir, const Progress& progress) {
  if (!session_.has_selection()) throw OptionError("candidate", "no candidate is chosen");
  nlohmann::json report = session_.fabricate(dir, fabrication_, 0, progress);
  report_ = report;
  report_dir_ = dir;
  publish();
  return report;
}

void Studio::export_file(const std::filesystem::path& file, const Progress& progress) {
  if (!session_.has_selection()) throw OptionError("candidate", "no candidate is chosen");
  const std::string ext = lower_extension(file);
  const UpAxis up = session_.params().generate.features.camera.up;
  const FabricateOptions options = fabrication_.resolve(up_vector(up));
  const Fabrication f = fabricate_wire(session_.edited().candidate.fit.spline, options, progress);
  const double diameter = options.wire_mm;
  if (ext == ".obj") {
    write_file_atomically(file, wire_obj(f.wire_mm, f.wire_mm.sample_by_arc_length(diameter)));
  } else if (ext == ".ma") {
    MayaOptions mo;
    mo.file_name = file.filename().string();
    write_file_atomically(file, wire_maya_ascii(f.wire_mm, diameter / 2.0, mo));
  } else if (ext == ".usda") {
    write_file_atomically(file, wire_usda(f.wire_mm, diameter, up));
  } else if (ext == ".stl") {
    write_stl(file, f.tube);
  } else if (ext == ".ply") {
    write_ply(file, f.tube);
  } else if (ext == ".off") {
    write_off(file, f.tube);
  } else {
    throw OptionError("export", file.string() +
                                    ": unknown export format (.obj .ma .usda for the curve, "
                                    ".stl .ply .off for the tube)");
  }
}

void Studio::refresh_markers() {
  markers_ = {};
  if (!session_.has_selection()) return;
  try {
    const ClosedBSpline& spline = session_.edited().candidate.fit.spline;
    const UpAxis up = session_.params().generate.features.camera.up;
    const FabricateOptions options = fabrication_.resolve(up_vector(up));
    const ScaledWire sw = scale_to_size(spline, options.size);
    auto to_model = [&](const Vec3& mm) -> Vec3 { return (mm - sw.translation) / sw.scale; };
    for (const TightSpot& t : find_tight_runs(sw.spline_mm, options.min_bend_radius()))
      markers_.tight_spots.push_back(to_model(t.position_mm));
    ContactOptions co;
    co.diameter_mm = options.wire_mm;
    for (const Contact& c : find_contacts(sw.spline_mm, co))
      markers_.contacts.push_back(to_model(c.midpoint_mm));
  } catch (const Error&) {
    // A wire the make-it options cannot size (flat) has no markers; the panel shows the error
    // when the user fabricates.
    markers_ = {};
  }
}

void Studio::publish() {
  auto p = std::make_shared<Published>();
  if (session_.is_open()) {
    p->model_file = session_.model_file();
    p->params = to_json(session_.params());
    p->up = session_.params().generate.features.camera.up;
    p->stale = stage_names(session_.stale());
    p->snapshot = session_.snapshot();  // the latest results, even while some are stale
    if (!session_.stale().test(static_cast<int>(Stage::kSplines))) {
      p->timings = session_.timings();
      p->complete_wires = session_.complete_wires();
    }
    if (session_.has_selection()) {
      p->selected = session_.edited().rank;
      p->edits = session_.edited().edits;
    }
    p->can_undo = session_.can_undo();
    p->can_redo = session_.can_redo();
  } else {
    GenerateParams g;
    set_params(g, preset_);
    p->params = to_json(g);
  }
  p->fabrication = to_json(fabrication_);
  p->collected_views = collected_;
  p->markers = markers_;
  p->report = report_;
  p->report_dir = report_dir_;
  std::lock_guard lock(mutex_);
  published_ = std::move(p);
}

std::shared_ptr<const Published> Studio::published() const {
  std::lock_guard lock(mutex_);
  return published_;
}

Camera Studio::camera() const {
  std::lock_guard lock(mutex_);
  return camera_;
}

void Studio::set_camera(const Camera& camera) {
  std::lock_guard lock(mutex_);
  camera_ = camera;
}

void Studio::set_view(const ViewDirection& view) {
  std::lock_guard lock(mutex_);
  camera_.azimuth_deg = view.azimuth_deg;
  camera_.elevation_deg = view.elevation_deg;
}

nlohmann::json Studio::state_json() const {
  nlohmann::json s;
  s["open"] = session_.is_open();
  s["model"] = session_.is_open() ? session_.model_file().string() : "";
  s["stale"] = session_.is_open() ? stage_names(session_.stale()) : std::vector<std::string>{};
  nlohmann::json cands = nlohmann::json::array();
  if (session_.is_open() && !session_.stale().test(static_cast<int>(Stage::kSplines))) {
    int rank = 0;
    for (const Candidate& c : session_.candidates()) {
      cands.push_back({{"rank", ++rank},
                       {"E", c.energy.E},
                       {"length", c.metrics.wire_length},
                       {"coverage", c.metrics.feature_coverage},
                       {"sites", c.path.site_order.size()}});
    }
    s["views"] = nlohmann::json::array();
    for (const ViewDirection& v : session_.resolved_views()) s["views"].push_back(v.name);
  }
  s["candidates"] = cands;
  s["selected"] = session_.is_open() && session_.has_selection() ? session_.edited().rank : 0;
  nlohmann::json edits = nlohmann::json::array();
  if (session_.is_open() && session_.has_selection()) {
    const EditedCandidate& e = session_.edited();
    for (const EditRecord& r : e.edits) edits.push_back({{"op", r.op}, {"args", r.args}});
    s["edited"] = {{"E", e.candidate.energy.E},
                   {"length", e.candidate.metrics.wire_length},
                   {"coverage", e.candidate.metrics.feature_coverage},
                   {"pieces", e.wire.num_pieces()},
                   {"smoothness", e.smoothness}};
  }
  s["edits"] = edits;
  nlohmann::json timings = nlohmann::json::array();
  if (session_.is_open())
    for (const StageTiming& t : session_.timings())
      timings.push_back({{"stage", t.stage}, {"seconds", t.seconds}});
  s["timings"] = timings;  // of the last update: the stages it ran
  s["can_undo"] = session_.is_open() && session_.can_undo();
  s["can_redo"] = session_.is_open() && session_.can_redo();
  s["markers"] = {{"tight_spots", markers_.tight_spots.size()},
                  {"contacts", markers_.contacts.size()}};
  const Camera c = camera();
  s["camera"] = {{"azimuth", c.azimuth_deg}, {"elevation", c.elevation_deg}};
  if (!report_.is_null()) s["report_dir"] = report_dir_.string();
  return s;
}

void Studio::run(const nlohmann::json& action, ViewportHooks* viewport, const Progress& progress) {
  if (!action.is_object() || action.size() != 1)
    throw OptionError("action", "an action is an object with one key, as {\"generate\": {}}");
  const std::string& key = action.begin().key();
  const nlohmann::json& v = action.begin().value();
  auto need_viewport = [&]() -> ViewportHooks& {
    if (!viewport) throw OptionError(key, key + " needs the window (not available here)");
    return *viewport;
  };
  if (key == "open") {
    open(text_arg(v, "open"), progress);
  } else if (key == "view") {
    if (!v.is_string()) throw OptionError("view", "view must be a preset or \"AZ,EL\"");
    set_view(parse_view(v.get<std::string>()));
  } else if (key == "collect_view") {
    collect_view();
  } else if (key == "set") {
    set(v);
  } else if (key == "fabrication") {
    set_fabrication(v);
  } else if (key == "generate") {
    if (!v.is_object() && !v.is_null())
      throw OptionError("generate", "generate takes {} or {\"from_view\": true}");
    if (v.is_object() && v.value("from_view", false))
      generate_from_view(progress);
    else
      generate(progress);
  } else if (key == "select") {
    if (!v.is_number_integer()) throw OptionError("select", "select needs a rank (1 = best)");
    select(v.get<int>());
  } else if (key == "add_site") {
    add_site(point_arg(v, "add_site"));
  } else if (key == "remove_site") {
    if (!v.is_number_integer()) throw OptionError("remove_site", "remove_site needs a site index");
    remove_site(v.get<int>());
  } else if (key == "drag") {
    drag(point_arg(v, "drag"));
  } else if (key == "lock") {
    lock(pieces_arg(v));
  } else if (key == "unlock") {
    unlock(pieces_arg(v));
  } else if (key == "move_start") {
    if (!v.is_number()) throw OptionError("move_start", "move_start needs an arc length");
    move_start(v.get<double>());
  } else if (key == "smoothness") {
    if (!v.is_number()) throw OptionError("smoothness", "smoothness needs a number");
    set_smoothness(v.get<double>());
  } else if (key == "undo") {
    undo();
  } else if (key == "redo") {
    redo();
  } else if (key == "fabricate") {
    fabricate(text_arg(v, "fabricate"), progress);
  } else if (key == "export") {
    export_file(text_arg(v, "export"), progress);
  } else if (key == "state") {
    write_file_atomically(text_arg(v, "state"), state_json().dump(2) + "\n");
  } else if (key == "screenshot") {
    need_viewport().screenshot(text_arg(v, "screenshot"));
  } else if (key == "orbit") {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number_integer() ||
        v[1].get<int>() < 1)
      throw OptionError("orbit", "orbit needs [degrees, frames] with frames >= 1");
    need_viewport().orbit(v[0].get<double>(), v[1].get<int>());
  } else {
    throw OptionError("action", "unknown action \"" + key + "\"");
  }
}

// --- Worker

Worker::Worker() : thread_([this] { loop(); }) {}

Worker::~Worker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  cancel_ = true;
  cv_.notify_all();
  thread_.join();
}

void Worker::submit(std::string label, Job job) {
  std::lock_guard lock(mutex_);
  queue_.emplace_back(std::move(label), std::move(job));
  cv_.notify_all();
}

void Worker::cancel() {
  std::lock_guard lock(mutex_);
  queue_.clear();
  if (running_) cancel_ = true;
}

bool Worker::busy() const {
  std::lock_guard lock(mutex_);
  return running_ || !queue_.empty();
}

void Worker::wait_idle() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return !running_ && queue_.empty(); });
}

Worker::Status Worker::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::vector<std::string> Worker::take_messages() {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  out.swap(messages_);
  return out;
}

std::optional<std::string> Worker::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

void Worker::loop() {
  for (;;) {
    std::pair<std::string, Job> job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      running_ = true;
      cancel_ = false;
      last_error_.reset();
      status_ = {job.first, "", 0.0};
    }
    Progress progress;
    progress.cancel = &cancel_;
    progress.on_progress = [this](std::string_view stage, double fraction) {
      std::lock_guard lock(mutex_);
      status_.stage = std::string(stage);
      status_.fraction = fraction;
    };
    progress.on_log = [this](LogLevel level, std::string_view message) {
      if (level != LogLevel::kWarning) return;
      std::lock_guard lock(mutex_);
      messages_.push_back("warning: " + std::string(message));
    };
    std::optional<std::string> error;
    try {
      job.second(progress);
    } catch (...) {
      error = describe_error(std::current_exception());
    }
    {
      std::lock_guard lock(mutex_);
      running_ = false;
      status_ = {};
      last_error_ = error;
      if (error) messages_.push_back(job.first + ": " + *error);
    }
    cv_.notify_all();
  }
}

// --- Scripts and recent files

nlohmann::json read_script(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot open the script");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(file.string(), "the script is not valid JSON");
  if (!j.is_array())
    throw InputError(file.string(), "a script is a JSON array of actions ([{\"open\": ...}, ...])");
  return j;
}

std::string script_failure(std::size_t index, const nlohmann::json& action,
                           const std::string& reason) {
  std::string key = action.is_object() && action.size() == 1 ? action.begin().key() : "?";
  return "action " + std::to_string(index + 1) + " (" + key + "): " + reason;
}

std::vector<std::filesystem::path> recent_files() {
  std::vector<std::filesystem::path> out;
  const std::filesystem::path f = config_file();
  if (f.empty()) return out;
  std::ifstream in(f);
  if (!in) return out;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("recent") || !j["recent"].is_array()) return out;
  for (const auto& r : j["recent"])
    if (r.is_string()) out.emplace_back(r.get<std::string>());
  return out;
}

void add_recent_file(const std::filesystem::path& model) {
  const std::filesystem::path f = config_file();
  if (f.empty()) return;
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(model, ec);
  std::vector<std::filesystem::path> list = recent_files();
  list.erase(std::remove(list.begin(), list.end(), abs), list.end());
  list.insert(list.begin(), abs);
  if (list.size() > 10) list.resize(10);
  nlohmann::json j = {{"recent", nlohmann::json::array()}};
  for (const auto& p : list) j["recent"].push_back(p.string());
  try {
    prepare_output_dir(f.parent_path());
    write_file_atomically(f, j.dump(2) + "\n");
  } catch (const Error&) {
    // A read-only home: the list is not kept, nothing else changes.
  }
}

}  // namespace ws::studio

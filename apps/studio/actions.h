// The studio's action layer (docs/studio.md): everything a button, a key or a `--script` line does,
// as plain calls on a ws::Session, with no window and no OpenGL. The window (app.cpp) and the
// scripts call the same functions, so a script replays exactly what a user does, and the tests
// drive this layer without a display.
//
// Threads: a Studio is driven by one thread at a time (the worker, below). What the window draws
// comes from published(): an immutable copy of the session's state, swapped under a mutex after
// every action, so drawing never waits for the engine. The camera is shared (the window orbits it,
// a "view" action sets it) and guarded by its own mutex.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/features/view.h"
#include "wiresculpt/pipeline/session.h"

namespace ws::studio {

// The viewport's camera: it looks at the model's centre from the direction (azimuth, elevation)
// of features/view.h, so the camera's view is a view the library understands ("AZ,EL").
struct Camera {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  double zoom = 1.0;            // distance factor (smaller is closer), > 0
  Vec3 pan = Vec3::Zero();      // offset of the target, in model units
  ViewDirection direction() const;  // named "AZ,EL" (or the preset's name when it is one)
};

// Wire markers of the chosen wire at the make-it options: where it bends tighter than the wire
// allows and where two parts would touch, in model units.
struct Markers {
  std::vector<Vec3> tight_spots;
  std::vector<Vec3> contacts;
};

// What the window shows, made after every action.
struct Published {
  std::shared_ptr<const SessionSnapshot> snapshot;  // null before the first generation
  std::filesystem::path model_file;
  nlohmann::json params;       // to_json(GenerateParams)
  nlohmann::json fabrication;  // to_json(FabricationParams)
  std::vector<std::string> stale;  // stage names
  std::vector<StageTiming> timings;
  int complete_wires = 0;
  int selected = 0;  // rank of the chosen candidate, 0 when none
  bool can_undo = false, can_redo = false;
  std::vector<EditRecord> edits;
  UpAxis up = UpAxis::kY;
  std::vector<ViewDirection> collected_views;
  Markers markers;
  nlohmann::json report;  // the last fabrication's report.json; null before
  std::filesystem::path report_dir;
};

// The viewport-only actions of a script ("orbit", "screenshot"), done by the window. Without one
// (tests), these actions fail with a clear reason.
class ViewportHooks {
 public:
  virtual ~ViewportHooks() = default;
  virtual void orbit(double degrees, int frames) = 0;
  virtual void screenshot(const std::filesystem::path& file) = 0;
};

// An error as the command line words it: "error: <what>" for bad input, options and outputs
// ("error: cannot write PATH: reason"), "cancelled", "internal error: <what>" otherwise.
std::string describe_error(const std::exception_ptr& error);

class Studio {
 public:
  Studio();

  // --- The session (each runs on the calling thread and publishes when done).
  // Chooses a model and reads it (update to the model stage), keeping the parameters already set.
  void open(const std::filesystem::path& model, const Progress& progress = {});
  StageSet set(const nlohmann::json& options);  // params keys of generate
  void set_fabrication(const nlohmann::json& options);  // params keys of fabrication
  // Runs what is stale (the whole pipeline the first time) and chooses candidate 1 when nothing
  // was chosen or the candidates were searched or ranked anew.
  void generate(const Progress& progress = {});
  // The camera's view (and the collected ones) become the "view" parameter; then generate.
  void generate_from_view(const Progress& progress = {});
  void collect_view();  // adds the camera's view to the collection
  void clear_views();
  void select(int rank);
  void add_site(const Vec3& point);
  void remove_site(int site);
  void drag(const Vec3& point);
  void lock(const std::vector<int>& pieces);
  void unlock(const std::vector<int>& pieces);
  void move_start(double arc);
  void set_smoothness(double value);
  void undo();
  void redo();
  // The pack of the chosen candidate into `dir` (as `fabricate`); returns report.json.
  nlohmann::json fabricate(const std::filesystem::path& dir, const Progress& progress = {});
  // The chosen wire at the make-it size (mm), by extension: .obj (curve), .ma (Maya), .usda (USD),
  // .stl / .ply / .off (the tube).
  void export_file(const std::filesystem::path& file, const Progress& progress = {});
  // Writes the state as JSON (what tests check): model, candidates with E, length, coverage,
  // selected, edits, undo/redo, stale stages.
  nlohmann::json state_json() const;

  // --- Scripts: one action, a one-key JSON object (docs/studio.md lists them). Throws what the
  // call throws, or OptionError for an unknown or malformed action.
  void run(const nlohmann::json& action, ViewportHooks* viewport, const Progress& progress = {});

  // --- For the window (any thread).
  std::shared_ptr<const Published> published() const;
  Camera camera() const;
  void set_camera(const Camera& camera);
  void set_view(const ViewDirection& view);  // keeps zoom and pan

  Session& session() { return session_; }
  const Session& session() const { return session_; }

 private:
  void publish();
  void refresh_markers();
  Session session_;
  nlohmann::json preset_ = nlohmann::json::object();  // set before a model was opened
  FabricationParams fabrication_;
  std::vector<ViewDirection> collected_;
  Markers markers_;
  nlohmann::json report_;
  std::filesystem::path report_dir_;
  mutable std::mutex mutex_;
  std::shared_ptr<const Published> published_;
  Camera camera_;
};

// One worker thread that runs jobs in order, with the progress of the running one and a cancel
// that stops it (the session is then as it was) and drops the queued ones.
class Worker {
 public:
  using Job = std::function<void(const Progress&)>;
  Worker();
  ~Worker();  // cancels and joins
  void submit(std::string label, Job job);
  void cancel();
  bool busy() const;
  // Waits until no job runs or is queued.
  void wait_idle();
  struct Status {
    std::string label;  // of the running job, empty when idle
    std::string stage;
    double fraction = 0.0;
  };
  Status status() const;
  // The messages of finished jobs (errors as describe_error words them, and the library's
  // warnings), oldest first; taking them empties the list.
  std::vector<std::string> take_messages();
  // The error of the last finished job, if it failed (kept until the next job starts).
  std::optional<std::string> last_error() const;

 private:
  void loop();
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<std::string, Job>> queue_;
  Status status_;
  std::vector<std::string> messages_;
  std::optional<std::string> last_error_;
  std::atomic<bool> cancel_{false};
  bool running_ = false, stop_ = false;
  std::thread thread_;
};

// A script: a JSON array of one-key objects, read from `file`. Throws InputError naming the file.
nlohmann::json read_script(const std::filesystem::path& file);
// "action N (KEY): reason" for the N-th action (1-based) of a script.
std::string script_failure(std::size_t index, const nlohmann::json& action,
                           const std::string& reason);

// Recent model files (newest first, at most 10), kept in $XDG_CONFIG_HOME/wiresculpt/studio.json
// (or ~/.config/...); missing or unreadable files give an empty list.
std::vector<std::filesystem::path> recent_files();
void add_recent_file(const std::filesystem::path& model);

}  // namespace ws::studio

// A live session (docs/method.md §9): one model, its parameters, every stage's result cached, and
// the chosen candidate with an undoable history of edits. Every front end (the CLI, `wiresculpt
// serve` for Blender and Maya, the studio) drives this one class, so a parameter or an edit means
// the same everywhere.
//
// - set(options) changes parameters by their params keys and marks stale only the stages
//   downstream of what changed (lambda or sigma: ranking; smoothness or tolerance: splines; a, b:
//   attraction on; a*, b*, K, M, site-edge: search on; feature options and views: feature lines
//   on; landmark options: landmarks on; resolution or components: everything). update() re-runs
//   the stale stages only. An update works on a copy and commits at the end, so a cancelled or
//   failed update leaves the session as it was.
// - select(rank) chooses a candidate to edit. Edits (add or remove a site, drag through a point,
//   lock or unlock pieces, move the start, smoothness) are commands with unbounded undo and redo;
//   each re-routes only the pieces it touches and re-scores the wire. An edit that cannot be done
//   throws OptionError and changes nothing. Regenerating (an update that re-runs the search)
//   keeps the locked pieces of the edited wire in every new candidate and starts a new history.
//
// Not thread-safe: one thread drives it. snapshot() gives other threads (a viewport) an immutable
// view of the latest results that stays valid while the session goes on.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wiresculpt/core/progress.h"
#include "wiresculpt/pipeline/fabrication_pack.h"
#include "wiresculpt/pipeline/generate.h"
#include "wiresculpt/pipeline/params.h"
#include "wiresculpt/route/wire_edit.h"

namespace ws {

// One edit as recorded in the history and in candidates.json ("edits").
struct EditRecord {
  std::string op;       // "add_site", "remove_site", "drag", "lock", "unlock", "move_start",
                        // "smoothness"
  nlohmann::json args;  // {"point": [x, y, z]}, {"site": 3}, {"pieces": [1, 2]}, {"arc": 0.2},
                        // {"value": 20}
};

// The chosen candidate as edited: its wire, the candidate it makes (path, spline, energy,
// metrics), where it came from and the edits that made it.
struct EditedCandidate {
  int rank = 0;  // the candidate it was made from (1-based)
  EditableWire wire;
  Candidate candidate;
  double smoothness = 0.0;
  std::vector<EditRecord> edits;  // in order; undone edits are not listed
};

// What a viewport needs, immutable once made.
struct SessionSnapshot {
  std::shared_ptr<const Model> model;
  std::shared_ptr<const FeatureStage> features;  // views, lines, landmarks, attraction
  std::shared_ptr<const std::vector<Candidate>> candidates;
  std::shared_ptr<const EditedCandidate> edited;  // null when nothing is selected
  double mean_edge_length = 0.0;
};

// The pieces of an edited wire from its start, as candidates.json and `serve` list them: index,
// site (or null), locked, via (the pinned point or null), from, to, start_arc, length.
nlohmann::json pieces_json(const EditableWire& wire, const TriMesh& mesh);

class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;

  // Chooses the model file and the options (params keys; defaults for the rest). Nothing is read
  // until update(). Throws OptionError for bad options.
  void open(const std::filesystem::path& model, const nlohmann::json& options = {});
  void open(const std::filesystem::path& model, const GenerateParams& params);
  // A mesh given in memory (a host application's), called `name` in messages and files.
  void open(const TriMesh& mesh, const std::string& name, const GenerateParams& params);
  // Worker threads of the search and the splines (0: all cores). Results do not depend on it, so
  // it is not a parameter and makes nothing stale.
  void set_threads(int threads);
  bool is_open() const;
  const std::filesystem::path& model_file() const;

  // Changes options by params key; returns the stages that became stale (empty when nothing
  // changed). Throws OptionError naming the key; nothing changes then.
  StageSet set(const nlohmann::json& options);
  const GenerateParams& params() const;
  StageSet stale() const;

  // Runs the stale stages up to and including `last`. Throws what the stages throw (InputError
  // for an unusable model, Cancelled); the session is then as it was before the call.
  void update(const Progress& progress = {}, Stage last = Stage::kSplines);

  // Results (after update; throw Error when the stage is stale or was never run).
  const Model& model() const;
  const FeatureStage& features() const;
  const std::vector<Candidate>& candidates() const;
  int complete_wires() const;
  double mean_edge_length() const;
  const std::vector<StageTiming>& timings() const;  // of the last update, stages that ran
  // The views the feature lines were made from, resolved ("auto" chosen), in params form.
  std::vector<ViewDirection> resolved_views() const;

  // The chosen candidate and its edits.
  void select(int rank);  // 1-based; throws OptionError ("rank") when out of range
  bool has_selection() const;
  const EditedCandidate& edited() const;  // throws Error when nothing is selected
  void add_site(const Vec3& point);
  void remove_site(int site);
  void drag(const Vec3& point);
  void lock(const std::vector<int>& pieces);
  void unlock(const std::vector<int>& pieces);
  void move_start(double arc);
  void set_smoothness(double value);
  bool can_undo() const;
  bool can_redo() const;
  void undo();  // throws OptionError when there is nothing to undo
  void redo();

  std::shared_ptr<const SessionSnapshot> snapshot() const;

  struct State;  // every stage's result (defined in session.cpp)

  // Writes exactly the files `generate` writes (with the edited candidate, when there is one, in
  // candidates.json as "edited" and as candidate_edited.obj / .svg). Throws OutputError.
  void save(const std::filesystem::path& dir, const Progress& progress = {}) const;
  // The fabrication pack of the edited candidate (or of candidate `rank` when rank > 0).
  nlohmann::json fabricate(const std::filesystem::path& dir, const FabricationParams& params,
                           int rank = 0, const Progress& progress = {}) const;

 private:
  struct History;
  std::shared_ptr<const State> state_;
  std::unique_ptr<History> history_;
  using EditOp = std::function<EditableWire(const EditableWire&, const EditContext&)>;
  void apply_edit(EditRecord record, double smoothness, const EditOp& op);
  void push_edit(EditedCandidate next);
  void require_model() const;
};

}  // namespace ws

// Pieces every wiresculpt command shares: model options, the progress display, cancellation by
// Ctrl-C / SIGTERM, and output files.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wiresculpt/core/files.h"
#include "wiresculpt/core/progress.h"
#include "wiresculpt/pipeline/model.h"

namespace ws::cli {

// Set by SIGINT/SIGTERM; the library polls it through Progress::cancel.
std::atomic<bool>& cancel_flag();
// Installs the SIGINT/SIGTERM handlers and a watchdog that ends the process with exit code 130
// within a second of a cancel request, unless output files are being written.
void install_signal_handlers();

using ws::WritingFiles;  // core/files.h: a cancel waits while output files are written

enum class ProgressMode { kAuto, kBar, kJson, kNone };

struct CommonOptions {
  ProgressMode progress = ProgressMode::kAuto;
  bool quiet = false;  // no info messages (warnings still shown)
};

// Registers --progress and --quiet on a command.
void add_common_options(CLI::App& cmd, CommonOptions& options);

// Registers the model options (--resolution, --no-remesh, --components, --max-faces,
// --weld-tolerance and, with `time_factor`, --time-factor) from the parameter table, and reads
// them back after parsing.
class TableOptions;
void add_model_options(CLI::App& cmd, TableOptions& options, bool time_factor);

// The progress display on stderr: a bar with elapsed time and an estimate of the time left on a
// terminal, one JSON object per line with --progress json, nothing with --progress none.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(const CommonOptions& options);
  ~ProgressDisplay();
  // The callbacks to hand to the library.
  const Progress& progress() const { return progress_; }
  // Ends the current bar line (call before printing results).
  void finish();

 private:
  void on_progress(std::string_view stage, double fraction);
  void on_log(LogLevel level, std::string_view message);

  Progress progress_;
  ProgressMode mode_;
  bool quiet_;
  bool line_open_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point start_, stage_start_, last_draw_;
};

// A point as a JSON array [x, y, z].
inline nlohmann::json json_vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// v with a fixed number of decimals, for tables and reports ("%.*f").
std::string fixed_decimals(double v, int decimals);

// Makes sure the folder of an output file exists and that the output would not overwrite the
// input model. Throws OptionError naming the path.
void check_output_path(const std::filesystem::path& output, const std::filesystem::path& input);

}  // namespace ws::cli

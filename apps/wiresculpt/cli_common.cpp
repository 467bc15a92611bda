#include "cli_common.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_params.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"

namespace ws::cli {

std::atomic<bool>& cancel_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void handle_signal(int) { cancel_flag().store(true); }
}  // namespace

void install_signal_handlers() {
  std::signal(SIGINT, handle_signal);
  std::signal(SIGTERM, handle_signal);
  // The library checks the flag between steps, but a few steps (CGAL's remeshing of a large
  // model, a factorization) run for seconds without a check. The watchdog makes a cancel take
  // effect within a second regardless: 0.7 s after the request it ends the process, unless
  // output files are being written (a few milliseconds; then it waits for them to be complete).
  // Outputs are written only after all computation, each through a temporary file and a rename,
  // so ending the process early leaves no partial file.
  std::thread([] {
    while (!cancel_flag().load()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    while (writes_in_progress().load() > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::fputs("\nwiresculpt: cancelled; no output written\n", stderr);
    std::_Exit(130);
  }).detach();
}

void add_common_options(CLI::App& cmd, CommonOptions& options) {
  const std::map<std::string, ProgressMode> modes{{"auto", ProgressMode::kAuto},
                                                  {"bar", ProgressMode::kBar},
                                                  {"json", ProgressMode::kJson},
                                                  {"none", ProgressMode::kNone}};
  cmd.add_option("--progress", options.progress,
                 "Progress on stderr: auto (a bar on a terminal), bar, json (one object per line: "
                 "stage, fraction, seconds_left), none")
      ->transform(CLI::CheckedTransformer(modes, CLI::ignore_case))
      ->default_str("auto");
  cmd.add_flag("-q,--quiet", options.quiet, "Do not print informational messages");
}

void add_model_options(CLI::App& cmd, TableOptions& options, bool time_factor) {
  options.add(cmd, generate_param_infos(), [time_factor](const ParamInfo& i) {
    return i.group == "model" && (time_factor || i.key != "time-factor");
  });
}

ProgressDisplay::ProgressDisplay(const CommonOptions& options)
    : mode_(options.progress), quiet_(options.quiet) {
  if (mode_ == ProgressMode::kAuto)
    mode_ = isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kNone;
  start_ = stage_start_ = last_draw_ = std::chrono::steady_clock::now();
  progress_.on_progress = [this](std::string_view s, double f) { on_progress(s, f); };
  progress_.on_log = [this](LogLevel l, std::string_view m) { on_log(l, m); };
  progress_.cancel = &cancel_flag();
}

ProgressDisplay::~ProgressDisplay() { finish(); }

void ProgressDisplay::finish() {
  if (line_open_) {
    std::fputs("\r\033[K", stderr);
    line_open_ = false;
  }
}

void ProgressDisplay::on_progress(std::string_view stage, double fraction) {
  using namespace std::chrono;
  const auto now = steady_clock::now();
  if (stage != stage_) {
    stage_ = std::string(stage);
    stage_start_ = now;
  }
  const double in_stage = duration<double>(now - stage_start_).count();
  const double left = fraction > 0.02 ? in_stage * (1.0 - fraction) / fraction : -1.0;
  if (mode_ == ProgressMode::kJson) {
    nlohmann::json j{{"stage", stage_}, {"fraction", fraction}};
    j["seconds_left"] = left >= 0.0 ? nlohmann::json(left) : nlohmann::json(nullptr);
    std::fprintf(stderr, "%s\n", j.dump().c_str());
    return;
  }
  if (mode_ != ProgressMode::kBar) return;
  if (fraction < 1.0 && now - last_draw_ < milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  const double elapsed = duration<double>(now - start_).count();
  char eta[32] = "";
  if (left >= 0.0) std::snprintf(eta, sizeof eta, ", ~%.0fs left", left);
  std::fprintf(stderr, "\r\033[K%-10s [%s] %3.0f%%  %.1fs%s", stage_.c_str(), bar.c_str(),
               100.0 * fraction, elapsed, eta);
  line_open_ = true;
}

void ProgressDisplay::on_log(LogLevel level, std::string_view message) {
  if (level == LogLevel::kInfo && quiet_) return;
  finish();
  std::fprintf(stderr, "%s%.*s\n", level == LogLevel::kWarning ? "warning: " : "",
               static_cast<int>(message.size()), message.data());
}

std::string fixed_decimals(double v, int decimals) { return format_fixed(v, decimals); }

void check_output_path(const std::filesystem::path& output, const std::filesystem::path& input) {
  std::error_code ec;
  if (std::filesystem::exists(output, ec) && std::filesystem::exists(input, ec) &&
      std::filesystem::equivalent(output, input, ec))
    throw OptionError("refusing to overwrite the input model " + input.string() +
                      " with an output");
  const std::filesystem::path parent = output.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw OptionError("output folder " + parent.string() + " does not exist (for " +
                      output.string() + ")");
}

}  // namespace ws::cli

// The studio's window (docs/studio.md): GLFW + Dear ImGui panels over the action layer, with the
// session driven on a worker thread so the window keeps drawing while the engine works.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "actions.h"

namespace ws::studio {

struct AppOptions {
  std::filesystem::path model;       // opened at start when not empty
  std::filesystem::path script;      // replayed, then the app exits
  std::filesystem::path screenshot;  // written after the other actions, then the app exits
  std::filesystem::path frame_times;  // the orbit frames' times (ms) as JSON, for the benchmark
  int width = 1280, height = 800;
};

// Runs the window until it is closed (or the script ends). Returns the exit code: 0, 2 for an
// action that failed (its index and reason on stderr), 1 when the window cannot be made.
int run_app(const AppOptions& options);

}  // namespace ws::studio

// The generate command's options (every key of the library's generate table).
#pragma once

#include <CLI/CLI.hpp>

#include "cli_params.h"

namespace ws::cli {

// Registers every option of the method (model, features, landmarks, attraction, repulsion,
// search, ranking, spline) on a command.
void add_generate_options(CLI::App& cmd, TableOptions& options);

}  // namespace ws::cli

// The fabricate command's options (the library's fabrication table), shared with
// `generate --fabricate`.
#pragma once

#include <CLI/CLI.hpp>

#include "cli_params.h"

namespace ws::cli {

// Registers the fabrication options (--size-mm, --height-mm, --wire-mm, --gauge, ...).
void add_fabricate_options(CLI::App& cmd, TableOptions& options);

}  // namespace ws::cli

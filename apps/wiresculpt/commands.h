// The wiresculpt commands. Each registers its subcommand and returns the function that runs it;
// the function returns the process exit code (errors are thrown and mapped in main.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace ws::cli {

using Command = std::function<int()>;

Command register_info(CLI::App& app);
Command register_geodesic(CLI::App& app);
Command register_features(CLI::App& app);
Command register_generate(CLI::App& app);
Command register_fabricate(CLI::App& app);
Command register_serve(CLI::App& app);

}  // namespace ws::cli

// wiresculpt: the command-line front end over the wiresculpt library.
// Exit codes: 0 success, 2 bad input, options or an output that cannot be written, 1 internal
// error, 130 cancelled.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <map>

#include "cli_common.h"
#include "cli_params.h"
#include "commands.h"
#include "wiresculpt/core/error.h"

int main(int argc, char** argv) {
  // The fields, factors and output text are tens of MB each, allocated and freed per stage and
  // per batch. glibc would map each one fresh from the kernel and fault its pages in again (a
  // quarter of the run time of 100 fields on 50k vertices, measured with perf); keeping freed
  // memory in the heap lets later allocations reuse it.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{
      "WireSculpt: designs for wire sculptures bent from a single wire, made from 3D models",
      "wiresculpt"};
  app.set_version_flag("--version", "wiresculpt 0.1.0");
  app.require_subcommand(1);
  app.get_formatter()->column_width(34);

  std::map<std::string, ws::cli::Command> commands;
  commands["info"] = ws::cli::register_info(app);
  commands["geodesic"] = ws::cli::register_geodesic(app);
  commands["features"] = ws::cli::register_features(app);
  commands["generate"] = ws::cli::register_generate(app);
  commands["fabricate"] = ws::cli::register_fabricate(app);
  commands["serve"] = ws::cli::register_serve(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  ws::cli::install_signal_handlers();
  try {
    for (CLI::App* sub : app.get_subcommands()) return commands.at(sub->get_name())();
    return 2;
  } catch (const ws::Cancelled&) {
    std::fputs("\nwiresculpt: cancelled; no output written\n", stderr);
    return 130;
  } catch (const ws::InputError& e) {
    std::fprintf(stderr, "wiresculpt: error: %s\n", e.what());
    return 2;
  } catch (const ws::OptionError& e) {
    std::fprintf(stderr, "wiresculpt: error: %s\n", ws::cli::with_flag(e).c_str());
    return 2;
  } catch (const ws::OutputError& e) {
    std::fprintf(stderr, "wiresculpt: error: cannot write %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fputs("wiresculpt: internal error: out of memory\n", stderr);
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wiresculpt: internal error: %s\n", e.what());
    return 1;
  }
}

// The command line's options from the library's parameter table (pipeline/params.h): every key
// becomes its flag with the table's help text, default and range, and what the user gives is set
// through the table (so the command line, a params file, `serve` and the front ends check values
// the same way). Errors name the flag, not the key.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/pipeline/params.h"

namespace ws::cli {

// The text each table option received on the command line.
class TableOptions {
 public:
  // Registers the entries of `infos` accepted by `keep` on `cmd`.
  void add(CLI::App& cmd, const std::vector<ParamInfo>& infos,
           const std::function<bool(const ParamInfo&)>& keep);
  // The options given on the command line as a JSON object of params keys.
  nlohmann::json given() const;

 private:
  struct Slot {
    const ParamInfo* info = nullptr;
    CLI::Option* option = nullptr;
    std::vector<std::string> texts;
    bool flag = false;
    bool value = false;  // a flag given
  };
  std::vector<std::unique_ptr<Slot>> slots_;
};

// The generate parameters from an optional params file and the command line (which wins). A bad
// params file throws InputError naming it.
GenerateParams generate_params_from(const TableOptions& cli,
                                    const std::filesystem::path& params_file);
FabricationParams fabrication_params_from(const TableOptions& cli,
                                          const std::filesystem::path& params_file);

// The command-line flag of a params key ("a-star" -> "--a-star", "K" -> "-K"); "--KEY" for a key
// that is not in a table (an option of the command itself, "candidate").
std::string flag_of_key(const std::string& key);

// An OptionError's message with its leading params key shown as the flag.
std::string with_flag(const OptionError& e);

}  // namespace ws::cli

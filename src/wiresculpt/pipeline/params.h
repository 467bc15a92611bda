// Every option of a run in one place: the parameters of `generate` (model, features, landmarks,
// attraction, repulsion, search, ranking, spline) and of fabrication, each under its params key
// ("a", "a-star", "K", "size-mm": the keys of a params file and of `serve`'s options), with its
// type, default, range, group, help text and the first pipeline stage a change of it makes stale.
//
// This table is the one source of truth for every front end: the CLI registers its options from
// it, a params file and `serve` set values through it, and the Blender add-on, the Maya plug-in
// and the studio build their sliders and tooltips from `param_table_json()`. Values are kept in
// the library's own option structs (typed members; GenerateParams / FabricationParams), and the
// table maps each key to its member.
#pragma once

#include <bitset>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "wiresculpt/geometry/heat_geodesics.h"
#include "wiresculpt/pipeline/fabrication_pack.h"
#include "wiresculpt/pipeline/generate.h"
#include "wiresculpt/pipeline/model.h"

namespace ws {

// The stages of a run, in pipeline order. A parameter's stage is the first one a change of it
// makes stale; every stage downstream of it is stale too (see downstream_of).
enum class Stage {
  kModel,         // read, repair, working mesh
  kGeodesics,     // the heat method's factorization
  kCurvature,     // principal curvatures and their derivatives
  kFeatureLines,  // views and feature lines
  kLandmarks,     // landmark sites and the user's site edits
  kAttraction,    // distance to the feature lines and attraction weights
  kSearch,        // the multi-path search (or the tour)
  kRanking,       // the energies, their order, near-duplicate collapse, the count kept
  kSplines,       // the closed splines and the metrics measured on them
  kCount
};
inline constexpr int kNumStages = static_cast<int>(Stage::kCount);
using StageSet = std::bitset<kNumStages>;

// "model", "geodesics", "curvature", "feature lines", "landmarks", "attraction", "search",
// "ranking", "splines".
const char* stage_name(Stage s);
// The stage and every stage that uses its result, directly or not.
StageSet downstream_of(Stage s);
// The names of the stages in a set, in pipeline order.
std::vector<std::string> stage_names(const StageSet& stages);

enum class ParamType {
  kNumber,       // a JSON number
  kInteger,      // a JSON integer
  kBool,         // true or false (a flag on the command line)
  kChoice,       // one of `choices`
  kText,         // free text, parsed by the option's own rules (a feature-family list)
  kTextList,     // a list of texts (views)
  kIntegerList,  // a list of integers (site indices)
  kPointList,    // a list of points [x, y, z] ("X,Y,Z" on the command line)
};

// What front ends need to know about a parameter to show it.
struct ParamInfo {
  std::string key;    // the params key
  std::string flag;   // the command-line flag ("--a-star", "-K")
  std::string group;  // "model", "features", "landmarks", "attraction", "repulsion", "search",
                      // "ranking", "spline", "fabrication"
  ParamType type = ParamType::kNumber;
  std::string help;  // one sentence, with the unit
  // Range of numbers and integers (inclusive unless *_open); +-inf where unbounded.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;
  std::vector<std::string> choices;  // kChoice
  bool optional = false;             // may be null (unset: a default that depends on others)
  Stage stage = Stage::kModel;       // generate parameters only
  nlohmann::json default_value;      // as a params file writes it
};

// With --no-remesh, an input with fewer vertices than this is solved by the heat method on its
// 1-to-4 split, split again until it has this many (HeatOptions::refine_below): under ~20k
// vertices its resolution, not its triangles, limits the distances' accuracy (docs/method.md §2).
inline constexpr int kRefineInputBelow = 20000;

// The options of a generation, as typed library structs. Defaults are the structs' own.
struct GenerateParams {
  ModelOptions model;
  GenerateOptions generate;
  double time_factor = 1.0;  // "time-factor": the heat method's m (HeatOptions::time_factor)

  HeatOptions heat_options() const;
  // Throws OptionError naming the key of the first bad or inconsistent value.
  void validate() const;
};

// The two tables, in the order front ends list them (grouped).
const std::vector<ParamInfo>& generate_param_infos();
const std::vector<ParamInfo>& fabrication_param_infos();
// The entry of a key; nullptr for an unknown key. '_' may stand for '-' ("a_star").
const ParamInfo* find_generate_param(std::string_view key);
const ParamInfo* find_fabrication_param(std::string_view key);

// The params as a params file writes them: every key of the table with its value.
nlohmann::json to_json(const GenerateParams& params);
nlohmann::json to_json(const FabricationParams& params);

// Sets the keys of `values` (a JSON object of params keys; '_' may stand for '-') and returns the
// stages the change makes stale (empty when every value was already as given). Unknown keys,
// values of the wrong type, out of their range or not among the choices throw OptionError naming
// the key; on a throw nothing is changed. Cross-field checks (validate()) are run too.
StageSet set_params(GenerateParams& params, const nlohmann::json& values);
void set_params(FabricationParams& params, const nlohmann::json& values);

// A value as the command line gives it (one text per occurrence; lists take several) turned into
// the JSON value of its key's type. Throws OptionError naming the key for text that does not
// parse ("abc" for a number).
nlohmann::json param_value_from_text(const ParamInfo& info, const std::vector<std::string>& texts);

// Reads a params file: a JSON object of params keys (a file written as params.json by `generate`,
// or by hand). Throws InputError naming the file for unreadable JSON, and for an unknown key or
// a bad value (with the key). `allowed` says which table's keys it may hold.
enum class ParamTables { kGenerate, kFabrication, kBoth };
nlohmann::json read_params_file(const std::filesystem::path& file, ParamTables allowed);

// Both tables for front ends: {"generate": [...], "fabrication": [...], "stages": [...]}, each
// entry {key, flag, group, type, help, default, min, max, min_open, max_open, choices, optional,
// stage} (absent bounds omitted).
nlohmann::json param_table_json();

}  // namespace ws

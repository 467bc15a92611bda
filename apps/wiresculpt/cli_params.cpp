#include "cli_params.h"

#include <cmath>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"

namespace ws::cli {

namespace {

// Flags a command line has besides the table's own: a short alias, and "--no-KEY" for a switch
// that is on by default.
std::string flag_names(const ParamInfo& i) {
  if (i.key == "time-factor") return "-m,--time-factor";
  if (i.type == ParamType::kBool && i.default_value == true) return i.flag + ",!--no-" + i.key;
  return i.flag;
}

std::string default_text(const ParamInfo& i) {
  const nlohmann::json& d = i.default_value;
  if (d.is_null()) return "";
  if (d.is_string()) return d.get<std::string>();
  if (d.is_number_float()) return format_shortest(d.get<double>());
  if (d.is_array()) {
    std::string s;
    for (const auto& e : d)
      s += (s.empty() ? "" : " ") + (e.is_string() ? e.get<std::string>() : e.dump());
    return s;
  }
  return d.dump();
}

const char* value_name(const ParamInfo& i) {
  switch (i.type) {
    case ParamType::kNumber:
      return "NUMBER";
    case ParamType::kInteger:
      return "INT";
    case ParamType::kIntegerList:
      return "INT ...";
    case ParamType::kPointList:
      return "X,Y,Z ...";
    case ParamType::kTextList:
      return "VIEW ...";
    default:
      return "TEXT";
  }
}

std::string help_text(const ParamInfo& i) {
  std::string h = i.help;
  const bool lo = std::isfinite(i.min), hi = std::isfinite(i.max);
  if (i.type == ParamType::kNumber || i.type == ParamType::kInteger) {
    if (lo && hi)
      h += std::string(" (") + (i.min_open ? "(" : "[") + format_shortest(i.min) + ", " +
           format_shortest(i.max) + (i.max_open ? ")" : "]") + ")";
    else if (lo)
      h += " (>= " + format_shortest(i.min) + ")";
  }
  return h;
}

template <class P>
P params_from(const TableOptions& cli, const std::filesystem::path& file, ParamTables table) {
  P params;
  const nlohmann::json given = cli.given();
  if (!file.empty()) {
    nlohmann::json from_file = read_params_file(file, table);
    for (const auto& [key, value] : given.items()) {
      std::string k = key;
      from_file.erase(k);
      std::replace(k.begin(), k.end(), '-', '_');
      from_file.erase(k);
    }
    // Keys of the other table (a generate params.json given to fabricate) are not ours.
    nlohmann::json mine = nlohmann::json::object();
    for (const auto& [key, value] : from_file.items()) {
      const bool ours = table == ParamTables::kGenerate ? find_generate_param(key) != nullptr
                                                        : find_fabrication_param(key) != nullptr;
      if (ours) mine[key] = value;
    }
    try {
      set_params(params, mine);
    } catch (const OptionError& e) {
      throw InputError(file.string(), e.what());
    }
  }
  set_params(params, given);
  return params;
}

}  // namespace

void TableOptions::add(CLI::App& cmd, const std::vector<ParamInfo>& infos,
                       const std::function<bool(const ParamInfo&)>& keep) {
  for (const ParamInfo& info : infos) {
    if (!keep(info)) continue;
    auto slot = std::make_unique<Slot>();
    slot->info = &info;
    Slot* s = slot.get();
    if (info.type == ParamType::kBool) {
      s->flag = true;
      s->option = cmd.add_flag(flag_names(info), s->value, help_text(info));
    } else if (info.type == ParamType::kTextList || info.type == ParamType::kIntegerList ||
               info.type == ParamType::kPointList) {
      s->option = cmd.add_option(flag_names(info), s->texts, help_text(info));
      s->option->default_str(default_text(info))->type_name(value_name(info));
    } else {
      s->option = cmd.add_option_function<std::string>(
          flag_names(info), [s](const std::string& v) { s->texts = {v}; }, help_text(info));
      s->option->default_str(default_text(info))->type_name(value_name(info));
      if (!info.choices.empty()) s->option->check(CLI::IsMember(info.choices));
    }
    slots_.push_back(std::move(slot));
  }
}

nlohmann::json TableOptions::given() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : slots_) {
    if (s->option->count() == 0) continue;
    j[s->info->key] =
        s->flag ? nlohmann::json(s->value) : param_value_from_text(*s->info, s->texts);
  }
  return j;
}

GenerateParams generate_params_from(const TableOptions& cli, const std::filesystem::path& file) {
  return params_from<GenerateParams>(cli, file, ParamTables::kGenerate);
}

FabricationParams fabrication_params_from(const TableOptions& cli,
                                          const std::filesystem::path& file) {
  return params_from<FabricationParams>(cli, file, ParamTables::kFabrication);
}

std::string flag_of_key(const std::string& key) {
  if (const ParamInfo* i = find_generate_param(key)) return i->flag;
  if (const ParamInfo* i = find_fabrication_param(key)) return i->flag;
  return "--" + key;  // an option of the command itself (--candidate)
}

std::string with_flag(const OptionError& e) {
  const std::string msg = e.what();
  if (e.key().empty() || msg.rfind(e.key(), 0) != 0) return msg;
  return flag_of_key(e.key()) + msg.substr(e.key().size());
}

}  // namespace ws::cli

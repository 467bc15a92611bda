#include "wiresculpt/pipeline/params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"

namespace ws {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One key of a table: what front ends see, and how to read and write its member.
template <class P>
struct Entry {
  ParamInfo info;
  std::function<nlohmann::json(const P&)> get;
  std::function<void(P&, const nlohmann::json&)> set;  // the value is already checked
};

template <class P>
ParamInfo make_info(const char* key, const char* flag, const char* group, ParamType type,
                    Stage stage, const char* help, double lo = -kInf, double hi = kInf) {
  ParamInfo i;
  i.key = key;
  i.flag = flag;
  i.group = group;
  i.type = type;
  i.stage = stage;
  i.help = help;
  i.min = lo;
  i.max = hi;
  return i;
}

// A number or integer member reached through `ref` (a generic lambda returning a reference).
template <class P, class Ref>
Entry<P> number(const char* key, const char* flag, const char* group, Stage stage, const char* help,
                double lo, double hi, Ref ref, bool integer = false) {
  Entry<P> e;
  e.info = make_info<P>(key, flag, group, integer ? ParamType::kInteger : ParamType::kNumber, stage,
                        help, lo, hi);
  e.get = [ref](const P& p) { return nlohmann::json(ref(p)); };
  e.set = [ref](P& p, const nlohmann::json& v) {
    using T = std::remove_reference_t<decltype(ref(p))>;
    ref(p) = v.get<T>();
  };
  return e;
}

template <class P, class Ref>
Entry<P> integer(const char* key, const char* flag, const char* group, Stage stage,
                 const char* help, double lo, double hi, Ref ref) {
  return number<P>(key, flag, group, stage, help, lo, hi, ref, true);
}

// A boolean member; `inverted` for flags that switch something off ("no-remesh").
template <class P, class Ref>
Entry<P> boolean(const char* key, const char* flag, const char* group, Stage stage,
                 const char* help, Ref ref, bool inverted = false) {
  Entry<P> e;
  e.info = make_info<P>(key, flag, group, ParamType::kBool, stage, help);
  e.get = [ref, inverted](const P& p) { return nlohmann::json(ref(p) != inverted); };
  e.set = [ref, inverted](P& p, const nlohmann::json& v) { ref(p) = v.get<bool>() != inverted; };
  return e;
}

template <class P>
Entry<P> custom(ParamInfo info, std::function<nlohmann::json(const P&)> get,
                std::function<void(P&, const nlohmann::json&)> set) {
  return Entry<P>{std::move(info), std::move(get), std::move(set)};
}

std::string join_families(const std::vector<FeatureFamily>& families) {
  std::string s;
  for (FeatureFamily f : families) {
    if (!s.empty()) s += ',';
    s += feature_family_name(f);
  }
  return s;
}

std::vector<Entry<GenerateParams>> make_generate_table();
std::vector<Entry<FabricationParams>> make_fabrication_table();

const std::vector<Entry<GenerateParams>>& generate_table() {
  static const std::vector<Entry<GenerateParams>> t = make_generate_table();
  return t;
}

const std::vector<Entry<FabricationParams>>& fabrication_table() {
  static const std::vector<Entry<FabricationParams>> t = make_fabrication_table();
  return t;
}

std::vector<Entry<GenerateParams>> feature_entries() {
  using P = GenerateParams;
  const Stage L = Stage::kFeatureLines;
  std::vector<Entry<P>> t;
  {
    ParamInfo i = make_info<P>("view", "--view", "features", ParamType::kTextList, L,
                               "View: front back left right top bottom, AZIMUTH,ELEVATION in "
                               "degrees, or auto (chosen from the model); several views unite "
                               "their feature lines");
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          nlohmann::json a = nlohmann::json::array();
          for (const ViewDirection& v : p.generate.features.views) a.push_back(v.name);
          return a;
        },
        [](P& p, const nlohmann::json& v) {
          std::vector<ViewDirection> views;
          for (const auto& s : v) views.push_back(parse_view(s.get<std::string>()));
          p.generate.features.views = std::move(views);
        }));
  }
  {
    ParamInfo i = make_info<P>("up", "--up", "features", ParamType::kChoice, L,
                               "Up axis of the model: y or z (many STL files are z-up)");
    i.choices = {"y", "z"};
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          return nlohmann::json(p.generate.features.camera.up == UpAxis::kZ ? "z" : "y");
        },
        [](P& p, const nlohmann::json& v) {
          p.generate.features.camera.up = parse_up_axis(v.get<std::string>());
        }));
  }
  t.push_back(number<P>(
      "fov", "--fov", "features", L, "Field of view of the perspective camera, radians", 0.01, 3.1,
      [](auto& p) -> auto& { return p.generate.features.camera.fov; }));
  t.push_back(boolean<P>(
      "ortho", "--ortho", "features", L, "Orthographic camera instead of perspective",
      [](auto& p) -> auto& { return p.generate.features.camera.orthographic; }));
  {
    ParamInfo i = make_info<P>("features", "--features", "features", ParamType::kText, L,
                               "Feature-line families, comma-separated from contours,suggestive,"
                               "ridges,valleys,apparent");
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          return nlohmann::json(join_families(p.generate.features.features.families));
        },
        [](P& p, const nlohmann::json& v) {
          p.generate.features.features.families = parse_feature_families(v.get<std::string>());
        }));
  }
  t.push_back(number<P>(
      "ridge-threshold", "--ridge-threshold", "features", L,
      "Ridges/valleys: least |curvature| x feature size", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.features.features.ridge_threshold; }));
  t.push_back(number<P>(
      "suggestive-threshold", "--suggestive-threshold", "features", L,
      "Suggestive contours: least strength (DeCarlo et al.'s derivative test)", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.features.features.suggestive_threshold; }));
  t.push_back(number<P>(
      "apparent-threshold", "--apparent-threshold", "features", L,
      "Apparent ridges: least view-dependent curvature x feature size", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.features.features.apparent_threshold; }));
  t.push_back(number<P>(
      "min-line-length", "--min-line-length", "features", L,
      "Drop feature-line fragments shorter than this, in mean edge lengths", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.features.features.min_length; }));
  t.push_back(number<P>(
      "curvature-smoothing", "--curvature-smoothing", "features", Stage::kCurvature,
      "Curvature smoothing radius, in mean edge lengths (0: none)", 0.0, 20.0,
      [](auto& p) -> auto& { return p.generate.features.curvature.smoothing; }));
  return t;
}

std::vector<Entry<GenerateParams>> landmark_entries() {
  using P = GenerateParams;
  const Stage S = Stage::kLandmarks;
  std::vector<Entry<P>> t;
  t.push_back(number<P>(
      "proximity", "--proximity", "landmarks", S,
      "Least geodesic distance between two sites, x bounding-box diagonal", 0.001, 1.0,
      [](auto& p) -> auto& { return p.generate.features.landmarks.proximity; }));
  t.push_back(number<P>(
      "max-val", "--max-val", "landmarks", S,
      "Least prominence of a site above its neighbourhood (MaxVal)", 0.0, 0.999,
      [](auto& p) -> auto& { return p.generate.features.landmarks.max_val; }));
  t.push_back(boolean<P>(
      "no-concavity-filter", "--no-concavity-filter", "landmarks", S,
      "Also accept sites in concave regions",
      [](auto& p) -> auto& { return p.generate.features.landmarks.concavity_filter; }, true));
  t.push_back(number<P>(
      "concavity-threshold", "--concavity-threshold", "landmarks", S,
      "How concave a neighbourhood may be before a site there is skipped", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.features.landmarks.concavity_threshold; }));
  t.push_back(integer<P>(
      "max-sites", "--max-sites", "landmarks", S, "At most this many sites", 1, 10000,
      [](auto& p) -> auto& { return p.generate.features.landmarks.max_count; }));
  t.push_back(integer<P>(
      "min-sites", "--min-sites", "landmarks", S,
      "Fill up to this many sites with farthest-point samples", 0, 10000,
      [](auto& p) -> auto& { return p.generate.features.landmarks.min_count; }));
  {
    ParamInfo i = make_info<P>("add-site", "--add-site", "landmarks", ParamType::kPointList, S,
                               "Add a landmark site at X,Y,Z (model coordinates; snapped to the "
                               "surface; repeatable)");
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          // As points [x, y, z] (a value may also be given as "X,Y,Z", the command line's form).
          nlohmann::json a = nlohmann::json::array();
          for (const Vec3& v : p.generate.features.edits.add) a.push_back({v.x(), v.y(), v.z()});
          return a;
        },
        [](P& p, const nlohmann::json& v) {
          std::vector<Vec3> pts;
          for (const auto& e : v)
            pts.emplace_back(e[0].get<double>(), e[1].get<double>(), e[2].get<double>());
          p.generate.features.edits.add = std::move(pts);
        }));
  }
  {
    ParamInfo i =
        make_info<P>("remove-site", "--remove-site", "landmarks", ParamType::kIntegerList, S,
                     "Remove detected site I (0-based, as numbered in features.json; "
                     "repeatable)",
                     0.0, kInf);
    t.push_back(custom<P>(
        i, [](const P& p) { return nlohmann::json(p.generate.features.edits.remove); },
        [](P& p, const nlohmann::json& v) {
          p.generate.features.edits.remove = v.get<std::vector<int>>();
        }));
  }
  return t;
}

std::vector<Entry<GenerateParams>> model_entries() {
  using P = GenerateParams;
  const Stage M = Stage::kModel;
  std::vector<Entry<P>> t;
  t.push_back(number<P>(
      "resolution", "--resolution", "model", M,
      "Working-mesh resolution rho: target edge length = bounding-box diagonal / rho", 10.0, 2000.0,
      [](auto& p) -> auto& { return p.model.working.resolution; }));
  {
    ParamInfo i = make_info<P>(
        "resolution-mode", "--resolution-mode", "model", ParamType::kChoice, M,
        "fixed: edge length = diagonal / resolution; auto: from the input's own detail, at most "
        "that fine and at most diagonal / 60 coarse");
    i.choices = {"fixed", "auto"};
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          return nlohmann::json(p.model.working.mode == ResolutionMode::kAuto ? "auto" : "fixed");
        },
        [](P& p, const nlohmann::json& v) {
          p.model.working.mode =
              v.get<std::string>() == "auto" ? ResolutionMode::kAuto : ResolutionMode::kFixed;
        }));
  }
  t.push_back(boolean<P>(
      "no-remesh", "--no-remesh", "model", M,
      "Use the repaired input as the working mesh (no isotropic remeshing)",
      [](auto& p) -> auto& { return p.model.working.remesh; }, true));
  {
    ParamInfo i = make_info<P>("components", "--components", "model", ParamType::kChoice, M,
                               "Connected components to keep: largest (by area) or all");
    i.choices = {"largest", "all"};
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          return nlohmann::json(p.model.repair.keep_all_components ? "all" : "largest");
        },
        [](P& p, const nlohmann::json& v) {
          p.model.repair.keep_all_components = v.get<std::string>() == "all";
        }));
  }
  t.push_back(integer<P>(
      "max-faces", "--max-faces", "model", M, "Refuse models with more triangles than this", 1, 1e9,
      [](auto& p) -> auto& { return p.model.read.max_faces; }));
  t.push_back(number<P>(
      "weld-tolerance", "--weld-tolerance", "model", M,
      "Weld vertices closer than this fraction of the bounding-box diagonal", 0.0, 0.01,
      [](auto& p) -> auto& { return p.model.repair.weld_tolerance; }));
  t.push_back(number<P>(
      "time-factor", "--time-factor", "model", Stage::kGeodesics,
      "Heat method time step t = m * h^2 (m, this factor; h, the mean edge "
      "length)",
      0.01, 1000.0, [](auto& p) -> auto& { return p.time_factor; }));
  return t;
}

std::vector<Entry<GenerateParams>> search_entries() {
  using P = GenerateParams;
  const Stage S = Stage::kSearch;
  std::vector<Entry<P>> t;
  t.push_back(number<P>(
      "a", "--a", "attraction", Stage::kAttraction,
      "Attraction range a, in [0, 2]: on a feature line edges shrink to 1 - a/2", 0.0, 2.0,
      [](auto& p) -> auto& { return p.generate.features.attraction.a; }));
  t.push_back(number<P>(
      "b", "--b", "attraction", Stage::kAttraction,
      "Attraction steepness b, >= 0: larger is a narrower attraction", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.features.attraction.b; }));
  {
    Entry<P> e = number<P>(
        "a-star", "--a-star", "repulsion", S,
        "Repulsion range a*, in [0, 2): near the wire edges grow to 1/(1 - a*/2)", 0.0, 2.0,
        [](auto& p) -> auto& { return p.generate.search.repulsion.a_star; });
    e.info.max_open = true;
    t.push_back(std::move(e));
  }
  t.push_back(number<P>(
      "b-star", "--b-star", "repulsion", S, "Repulsion steepness b*, >= 0", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.search.repulsion.b_star; }));
  t.push_back(integer<P>(
      "K", "-K", "search", S, "Sites each partial wire is extended to per step (nearest unvisited)",
      1, 100000, [](auto& p) -> auto& { return p.generate.search.k_nearest; }));
  t.push_back(integer<P>(
      "M", "-M", "search", S, "Partial wires kept per step (the beam width)", 1, 100000,
      [](auto& p) -> auto& { return p.generate.search.beam_width; }));
  t.push_back(number<P>(
      "site-edge", "--site-edge", "search", S,
      "Length of the site edge across each landmark, in mean edge lengths (0: none)", 0.0, 1000.0,
      [](auto& p) -> auto& { return p.generate.search.site_edge_length; }));
  {
    ParamInfo i = make_info<P>("method", "--method", "search", ParamType::kChoice, S,
                               "Search: dtsp (multi-path beam search) or tour (2-opt/Or-opt "
                               "baseline)");
    i.choices = {"dtsp", "tour"};
    t.push_back(custom<P>(
        i, [](const P& p) { return nlohmann::json(search_method_name(p.generate.method)); },
        [](P& p, const nlohmann::json& v) {
          p.generate.method = parse_search_method(v.get<std::string>());
        }));
  }
  {
    ParamInfo i = make_info<P>("beam-score", "--beam-score", "search", ParamType::kChoice, S,
                               "What the beam keeps the best of: warped (the partial wire's "
                               "warped length) or ratio (warped / plain length)");
    i.choices = {"warped", "ratio"};
    t.push_back(custom<P>(
        i,
        [](const P& p) {
          return nlohmann::json(p.generate.search.beam_score == BeamScore::kWarpedLength ? "warped"
                                                                                         : "ratio");
        },
        [](P& p, const nlohmann::json& v) {
          p.generate.search.beam_score = v.get<std::string>() == "ratio" ? BeamScore::kCoverageRatio
                                                                         : BeamScore::kWarpedLength;
        }));
  }
  t.push_back(integer<P>(
      "seed", "--seed", "search", S,
      "Seed of the tour baseline's random restarts (the beam search is "
      "deterministic)",
      0, 9007199254740991.0,  // 2^53 - 1: every such integer is exact in JSON
      [](auto& p) -> auto& { return p.generate.search.seed; }));
  t.push_back(integer<P>(
      "tour-restarts", "--tour-restarts", "search", S,
      "Random restarts of the tour baseline's 2-opt/Or-opt", 0, 100000,
      [](auto& p) -> auto& { return p.generate.search.tour_restarts; }));
  return t;
}

std::vector<Entry<GenerateParams>> ranking_entries() {
  using P = GenerateParams;
  std::vector<Entry<P>> t;
  t.push_back(number<P>(
      "lambda", "--lambda", "ranking", Stage::kRanking,
      "Weight of the redundancy term: E = Ec + lambda Er", 0.0, kInf,
      [](auto& p) -> auto& { return p.generate.rank.lambda; }));
  t.push_back(number<P>(
      "sigma", "--sigma", "ranking", Stage::kRanking,
      "Width of the ranking's Gaussian fields, in mean edge lengths", 0.1, 1000.0,
      [](auto& p) -> auto& { return p.generate.rank.sigma_factor; }));
  t.push_back(integer<P>(
      "candidates", "--candidates", "ranking", Stage::kRanking,
      "Candidates to keep (0: as many as M)", 0, 100000,
      [](auto& p) -> auto& { return p.generate.candidates; }));
  t.push_back(number<P>(
      "smoothness", "--smoothness", "spline", Stage::kSplines,
      "Spline smoothing weight (dimensionless; larger is smoother)", 0.0, 1e6,
      [](auto& p) -> auto& { return p.generate.fit.smoothness; }));
  t.push_back(number<P>(
      "tolerance", "--tolerance", "spline", Stage::kSplines,
      "The spline stays within this many mean edge lengths of the surface path", 0.05, 100.0,
      [](auto& p) -> auto& { return p.generate.fit.tolerance_factor; }));
  return t;
}

std::vector<Entry<GenerateParams>> make_generate_table() {
  std::vector<Entry<GenerateParams>> t;
  for (auto part :
       {model_entries, feature_entries, landmark_entries, search_entries, ranking_entries})
    for (auto& e : part()) t.push_back(std::move(e));
  const GenerateParams defaults;
  for (auto& e : t) e.info.default_value = e.get(defaults);
  return t;
}

template <class P, class T>
Entry<P> optional_number(const char* key, const char* help, double lo, double hi,
                         std::optional<T> P::*member) {
  Entry<P> e;
  e.info = make_info<P>(key, "", "fabrication",
                        std::is_integral_v<T> ? ParamType::kInteger : ParamType::kNumber,
                        Stage::kModel, help, lo, hi);
  e.info.flag = std::string("--") + key;
  e.info.optional = true;
  e.get = [member](const P& p) {
    return (p.*member) ? nlohmann::json(*(p.*member)) : nlohmann::json(nullptr);
  };
  e.set = [member](P& p, const nlohmann::json& v) {
    if (v.is_null())
      (p.*member).reset();
    else
      p.*member = v.get<T>();
  };
  return e;
}

std::vector<Entry<FabricationParams>> make_fabrication_table() {
  using P = FabricationParams;
  const Stage none = Stage::kModel;  // fabrication is not a stage of generation
  std::vector<Entry<P>> t;
  t.push_back(optional_number<P, double>(
      "size-mm", "Longest side of the sculpture, mm (200 when height-mm is not given)", 1.0,
      100000.0, &P::size_mm));
  t.push_back(optional_number<P, double>(
      "height-mm", "Height of the sculpture along the up axis, mm (instead of size-mm)", 1.0,
      100000.0, &P::height_mm));
  t.push_back(optional_number<P, double>(
      "wire-mm", "Wire diameter, mm (1.628, AWG 14, when gauge is not given)", 0.01, 100.0,
      &P::wire_mm));
  t.push_back(
      optional_number<P, int>("gauge", "Wire gauge, AWG (-3 for 4/0 .. 40)", -3, 40, &P::gauge));
  t.push_back(number<P>(
      "min-bend-radius-mm", "--min-bend-radius-mm", "fabrication", none,
      "Smallest bend radius the wire takes, to its centre line, mm (0: 2 x "
      "the diameter)",
      0.0, 100000.0, [](auto& p) -> auto& { return p.min_bend_radius_mm; }));
  t.push_back(number<P>(
      "allowance-mm", "--allowance-mm", "fabrication", none, "Extra wire for joining the ends, mm",
      0.0, 100000.0, [](auto& p) -> auto& { return p.allowance_mm; }));
  t.push_back(number<P>(
      "max-bend-deg", "--max-bend-deg", "fabrication", none,
      "Largest bend a step may have, degrees (0: no limit; machines have one)", 0.0, 179.0,
      [](auto& p) -> auto& { return p.max_bend_deg; }));
  t.push_back(number<P>(
      "bend-tolerance-mm", "--bend-tolerance-mm", "fabrication", none,
      "The straight feeds stay within this distance of the curve, mm", 0.001, 100.0,
      [](auto& p) -> auto& { return p.bend_tolerance_mm; }));
  {
    ParamInfo i = make_info<P>("paper", "--paper", "fabrication", ParamType::kChoice, none,
                               "Paper for the templates: a4 or letter");
    i.choices = {"a4", "letter"};
    t.push_back(custom<P>(
        i, [](const P& p) { return nlohmann::json(p.paper); },
        [](P& p, const nlohmann::json& v) { p.paper = v.get<std::string>(); }));
  }
  t.push_back(integer<P>(
      "tube-sides", "--tube-sides", "fabrication", none, "Vertices around the tube mesh", 3, 1024,
      [](auto& p) -> auto& { return p.tube_sides; }));
  t.push_back(boolean<P>(
      "relax-bends", "--relax-bends", "fabrication", none,
      "Smooth the wire locally until every bend meets the minimum bend radius",
      [](auto& p) -> auto& { return p.relax_bends; }));
  t.push_back(number<P>(
      "relax-max-move-mm", "--relax-max-move-mm", "fabrication", none,
      "How far relax-bends may move the wire, mm (0: 3 x the minimum bend "
      "radius)",
      0.0, 100000.0, [](auto& p) -> auto& { return p.relax_max_move_mm; }));
  t.push_back(boolean<P>(
      "jig", "--jig", "fabrication", none,
      "Write jig.stl, a printable holder for the wire (base plate, posts, snap-in clips; in "
      "keyed parts jig_part_A.stl ... when larger than the bed)",
      [](auto& p) -> auto& { return p.jig; }));
  t.push_back(number<P>(
      "jig-clearance-mm", "--jig-clearance-mm", "fabrication", none,
      "Print clearance of the jig's grooves: groove diameter = wire diameter + this, mm", 0.0, 2.0,
      [](auto& p) -> auto& { return p.jig_clearance_mm; }));
  t.push_back(number<P>(
      "jig-span-mm", "--jig-span-mm", "fabrication", none,
      "Longest stretch of wire the jig leaves unsupported, mm (0: 25 x the wire diameter, at "
      "least 25 mm)",
      0.0, 100000.0, [](auto& p) -> auto& { return p.jig_span_mm; }));
  t.push_back(number<P>(
      "jig-bed-mm", "--jig-bed-mm", "fabrication", none,
      "Side of the printer's square bed, mm; a larger jig is split into parts", 20.0, 10000.0,
      [](auto& p) -> auto& { return p.jig_bed_mm; }));
  const P defaults;
  for (auto& e : t) e.info.default_value = e.get(defaults);
  return t;
}

std::string normalized_key(std::string_view key) {
  std::string k(key);
  std::replace(k.begin(), k.end(), '_', '-');
  return k;
}

template <class P>
const Entry<P>* find_entry(const std::vector<Entry<P>>& table, std::string_view key) {
  const std::string k = normalized_key(key);
  for (const auto& e : table)
    if (e.info.key == k) return &e;
  return nullptr;
}

std::string range_text(const ParamInfo& i) {
  const bool lo = std::isfinite(i.min), hi = std::isfinite(i.max);
  if (lo && hi)
    return std::string(i.min_open ? "(" : "[") + format_shortest(i.min) + ", " +
           format_shortest(i.max) + (i.max_open ? ")" : "]");
  if (lo) return std::string(i.min_open ? "> " : ">= ") + format_shortest(i.min);
  if (hi) return std::string(i.max_open ? "< " : "<= ") + format_shortest(i.max);
  return {};
}

bool in_range(const ParamInfo& i, double v) {
  if (!std::isfinite(v)) return false;
  if (i.min_open ? !(v > i.min) : !(v >= i.min)) return false;
  if (i.max_open ? !(v < i.max) : !(v <= i.max)) return false;
  return true;
}

[[noreturn]] void bad_value(const ParamInfo& i, const std::string& what, const nlohmann::json& v) {
  throw OptionError(i.key, i.key + " " + what + ", got " + v.dump());
}

void check_number(const ParamInfo& i, const nlohmann::json& v, bool integer) {
  if (!v.is_number()) bad_value(i, integer ? "must be an integer" : "must be a number", v);
  const double d = v.get<double>();
  if (integer && (!std::isfinite(d) || d != std::floor(d))) bad_value(i, "must be an integer", v);
  if (!in_range(i, d)) bad_value(i, "must be in " + range_text(i), v);
}

// The value in its canonical JSON form for the key's type, or OptionError naming the key.
nlohmann::json checked_value(const ParamInfo& i, const nlohmann::json& v) {
  if (i.optional && v.is_null()) return v;
  switch (i.type) {
    case ParamType::kNumber:
      check_number(i, v, false);
      return v.get<double>();
    case ParamType::kInteger:
      check_number(i, v, true);
      return static_cast<std::int64_t>(v.get<double>());
    case ParamType::kBool:
      if (!v.is_boolean()) bad_value(i, "must be true or false", v);
      return v;
    case ParamType::kChoice: {
      if (!v.is_string() ||
          std::find(i.choices.begin(), i.choices.end(), v.get<std::string>()) == i.choices.end()) {
        std::string list;
        for (const auto& c : i.choices) list += (list.empty() ? "" : ", ") + c;
        bad_value(i, "must be one of " + list, v);
      }
      return v;
    }
    case ParamType::kText:
      if (!v.is_string()) bad_value(i, "must be a text", v);
      return v;
    case ParamType::kTextList: {
      nlohmann::json a = v.is_array() ? v : nlohmann::json::array({v});
      if (a.empty()) bad_value(i, "needs at least one value", v);
      for (const auto& e : a)
        if (!e.is_string()) bad_value(i, "must be a list of texts", v);
      return a;
    }
    case ParamType::kIntegerList: {
      nlohmann::json a = v.is_array() ? v : nlohmann::json::array({v});
      nlohmann::json out = nlohmann::json::array();
      for (const auto& e : a) {
        check_number(i, e, true);
        out.push_back(static_cast<std::int64_t>(e.get<double>()));
      }
      return out;
    }
    case ParamType::kPointList: {
      nlohmann::json a =
          v.is_array() && (v.empty() || !v[0].is_number()) ? v : nlohmann::json::array({v});
      nlohmann::json out = nlohmann::json::array();
      for (const auto& e : a) {
        if (e.is_string()) {
          out.push_back(param_value_from_text(i, {e.get<std::string>()})[0]);
          continue;
        }
        if (!e.is_array() || e.size() != 3 ||
            !std::all_of(e.begin(), e.end(), [](const nlohmann::json& x) {
              return x.is_number() && std::isfinite(x.get<double>());
            }))
          bad_value(i, "must be a list of points [x, y, z] (or \"X,Y,Z\")", v);
        out.push_back(e);
      }
      return out;
    }
  }
  return v;
}

void validate_params(const GenerateParams& p) { p.validate(); }
void validate_params(const FabricationParams& p) {
  const FabricateOptions o = p.resolve(Vec3::UnitY());
  p.resolve_paper();
  p.resolve_jig(o.wire_mm);
}

template <class P>
std::vector<std::string> apply(const std::vector<Entry<P>>& table, P& params,
                               const nlohmann::json& values) {
  if (!values.is_object())
    throw OptionError("options must be a JSON object of params keys, got " + values.dump());
  P next = params;
  std::vector<std::string> changed;
  for (const auto& [key, raw] : values.items()) {
    const Entry<P>* e = find_entry(table, key);
    if (!e) throw OptionError(key, key + " is not an option (see the params keys)");
    const nlohmann::json v = checked_value(e->info, raw);
    const nlohmann::json before = e->get(next);
    try {
      e->set(next, v);
    } catch (const OptionError& err) {
      if (!err.key().empty()) throw;
      throw OptionError(e->info.key, e->info.key + ": " + err.what());
    }
    if (e->get(next) != before) changed.push_back(e->info.key);
  }
  validate_params(next);
  params = std::move(next);
  return changed;
}

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::kModel:
      return "model";
    case Stage::kGeodesics:
      return "geodesics";
    case Stage::kCurvature:
      return "curvature";
    case Stage::kFeatureLines:
      return "feature lines";
    case Stage::kLandmarks:
      return "landmarks";
    case Stage::kAttraction:
      return "attraction";
    case Stage::kSearch:
      return "search";
    case Stage::kRanking:
      return "ranking";
    case Stage::kSplines:
      return "splines";
    case Stage::kCount:
      break;
  }
  return "?";
}

StageSet downstream_of(Stage s) {
  auto bit = [](Stage x) { return StageSet().set(static_cast<int>(x)); };
  const StageSet after_search = bit(Stage::kSearch) | bit(Stage::kRanking) | bit(Stage::kSplines);
  switch (s) {
    case Stage::kModel:
      return StageSet().set();
    case Stage::kGeodesics:
      return bit(Stage::kGeodesics) | bit(Stage::kLandmarks) | bit(Stage::kAttraction) |
             after_search;
    case Stage::kCurvature:
      return bit(Stage::kCurvature) | bit(Stage::kFeatureLines) | bit(Stage::kAttraction) |
             after_search;
    case Stage::kFeatureLines:
      return bit(Stage::kFeatureLines) | bit(Stage::kAttraction) | after_search;
    case Stage::kLandmarks:
      return bit(Stage::kLandmarks) | after_search;
    case Stage::kAttraction:
      return bit(Stage::kAttraction) | after_search;
    case Stage::kSearch:
      return after_search;
    case Stage::kRanking:
      return bit(Stage::kRanking);
    case Stage::kSplines:
      return bit(Stage::kSplines);
    case Stage::kCount:
      break;
  }
  return {};
}

std::vector<std::string> stage_names(const StageSet& stages) {
  std::vector<std::string> out;
  for (int i = 0; i < kNumStages; ++i)
    if (stages.test(i)) out.emplace_back(stage_name(static_cast<Stage>(i)));
  return out;
}

HeatOptions GenerateParams::heat_options() const {
  HeatOptions h;
  h.time_factor = time_factor;
  // The input itself (no remeshing) gets the intrinsic Delaunay triangulation whatever its
  // shape; a remeshed working mesh gets it only when badly shaped (docs/method.md §2).
  h.triangulation = model.working.remesh ? HeatTriangulation::kAuto
                                          : HeatTriangulation::kIntrinsicDelaunay;
  // The input itself, when coarse, is solved at half its edge length (docs/method.md §2).
  if (!model.working.remesh) h.refine_below = kRefineInputBelow;
  return h;
}

void GenerateParams::validate() const {
  generate.validate();
  const double r = model.working.resolution;
  if (!(r >= 10.0 && r <= 2000.0))
    throw OptionError("resolution", "resolution must be in [10, 2000], got " + format_shortest(r));
  if (!(time_factor >= 0.01 && time_factor <= 1000.0))
    throw OptionError("time-factor",
                      "time-factor must be in [0.01, 1000], got " + format_shortest(time_factor));
}

const std::vector<ParamInfo>& generate_param_infos() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& e : generate_table()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const std::vector<ParamInfo>& fabrication_param_infos() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const auto& e : fabrication_table()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const ParamInfo* find_generate_param(std::string_view key) {
  const auto* e = find_entry(generate_table(), key);
  return e ? &e->info : nullptr;
}

const ParamInfo* find_fabrication_param(std::string_view key) {
  const auto* e = find_entry(fabrication_table(), key);
  return e ? &e->info : nullptr;
}

nlohmann::json to_json(const GenerateParams& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : generate_table()) j[e.info.key] = e.get(params);
  return j;
}

nlohmann::json to_json(const FabricationParams& params) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : fabrication_table()) j[e.info.key] = e.get(params);
  return j;
}

StageSet set_params(GenerateParams& params, const nlohmann::json& values) {
  StageSet stale;
  for (const std::string& key : apply(generate_table(), params, values))
    stale |= downstream_of(find_generate_param(key)->stage);
  return stale;
}

void set_params(FabricationParams& params, const nlohmann::json& values) {
  apply(fabrication_table(), params, values);
}

namespace {

double parse_number(const ParamInfo& i, const std::string& text) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(*b))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(e[-1]))) --e;
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || b == e)
    throw OptionError(i.key, i.key + " must be a number, got '" + text + "'");
  return v;
}

nlohmann::json number_json(const ParamInfo& i, const std::string& text) {
  const double v = parse_number(i, text);
  if (i.type == ParamType::kInteger || i.type == ParamType::kIntegerList) {
    if (v != std::floor(v) || !std::isfinite(v))
      throw OptionError(i.key, i.key + " must be an integer, got '" + text + "'");
    return static_cast<std::int64_t>(v);
  }
  return v;
}

}  // namespace

nlohmann::json param_value_from_text(const ParamInfo& i, const std::vector<std::string>& texts) {
  auto one = [&]() -> const std::string& {
    if (texts.size() != 1)
      throw OptionError(i.key, i.key + " takes one value, got " + std::to_string(texts.size()));
    return texts[0];
  };
  switch (i.type) {
    case ParamType::kNumber:
    case ParamType::kInteger:
      if (i.optional && (one() == "none" || one().empty())) return nullptr;
      return number_json(i, one());
    case ParamType::kBool:
      if (one() == "true" || one() == "1" || one() == "on") return true;
      if (one() == "false" || one() == "0" || one() == "off") return false;
      throw OptionError(i.key, i.key + " must be true or false, got '" + one() + "'");
    case ParamType::kChoice:
    case ParamType::kText:
      return one();
    case ParamType::kTextList:
      return texts;
    case ParamType::kIntegerList: {
      nlohmann::json a = nlohmann::json::array();
      for (const std::string& t : texts) a.push_back(number_json(i, t));
      return a;
    }
    case ParamType::kPointList: {
      nlohmann::json a = nlohmann::json::array();
      for (const std::string& t : texts) {
        std::stringstream in(t);
        std::string part;
        nlohmann::json p = nlohmann::json::array();
        while (std::getline(in, part, ',')) p.push_back(parse_number(i, part));
        if (p.size() != 3 || !std::all_of(p.begin(), p.end(), [](const nlohmann::json& x) {
              return std::isfinite(x.get<double>());
            }))
          throw OptionError(i.key,
                            i.key + " expects X,Y,Z in the model's coordinates, got '" + t + "'");
        a.push_back(p);
      }
      return a;
    }
  }
  return nullptr;
}

nlohmann::json read_params_file(const std::filesystem::path& file, ParamTables allowed) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot open the parameters file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(file.string(), std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object())
    throw InputError(file.string(),
                     "a parameters file is one JSON object of params keys and values");
  for (const auto& [key, value] : j.items()) {
    const bool gen = find_generate_param(key) != nullptr;
    const bool fab = find_fabrication_param(key) != nullptr;
    const bool ok = allowed == ParamTables::kBoth       ? (gen || fab)
                    : allowed == ParamTables::kGenerate ? gen
                                                        : fab;
    if (!ok)
      throw InputError(file.string(), "unknown key '" + key + "' (keys are the params keys)");
    const ParamInfo& info = gen ? *find_generate_param(key) : *find_fabrication_param(key);
    try {
      checked_value(info, value);
    } catch (const OptionError& e) {
      throw InputError(file.string(), "key '" + key + "': " + e.what());
    }
  }
  return j;
}

namespace {

const char* type_name(ParamType t) {
  switch (t) {
    case ParamType::kNumber:
      return "number";
    case ParamType::kInteger:
      return "integer";
    case ParamType::kBool:
      return "bool";
    case ParamType::kChoice:
      return "choice";
    case ParamType::kText:
      return "text";
    case ParamType::kTextList:
      return "text list";
    case ParamType::kIntegerList:
      return "integer list";
    case ParamType::kPointList:
      return "point list";
  }
  return "?";
}

nlohmann::json info_json(const ParamInfo& i, bool with_stage) {
  nlohmann::json j{{"key", i.key},          {"flag", i.flag},
                   {"group", i.group},      {"type", type_name(i.type)},
                   {"help", i.help},        {"default", i.default_value},
                   {"optional", i.optional}};
  if (std::isfinite(i.min)) j["min"] = i.min, j["min_open"] = i.min_open;
  if (std::isfinite(i.max)) j["max"] = i.max, j["max_open"] = i.max_open;
  if (!i.choices.empty()) j["choices"] = i.choices;
  if (with_stage) j["stage"] = stage_name(i.stage);
  return j;
}

}  // namespace

nlohmann::json param_table_json() {
  nlohmann::json j;
  j["schema"] = "wiresculpt.params-table/1";
  j["generate"] = nlohmann::json::array();
  for (const ParamInfo& i : generate_param_infos()) j["generate"].push_back(info_json(i, true));
  j["fabrication"] = nlohmann::json::array();
  for (const ParamInfo& i : fabrication_param_infos())
    j["fabrication"].push_back(info_json(i, false));
  j["stages"] = nlohmann::json::array();
  for (int s = 0; s < kNumStages; ++s) j["stages"].push_back(stage_name(static_cast<Stage>(s)));
  return j;
}

}  // namespace ws

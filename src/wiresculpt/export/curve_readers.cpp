#include "wiresculpt/export/curve_readers.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "wiresculpt/core/error.h"
#include "wiresculpt/core/format.h"
#include "wiresculpt/curve/fit.h"

namespace ws {

namespace {

// A B-spline curve as a file gives it: degree, control points and the full knot vector
// (#knots = #CVs + degree + 1), non-rational.
struct GeneralBSpline {
  int degree = 3;
  std::vector<Vec3> cvs;
  std::vector<double> knots;
};

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot open the curve file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double scale_of(const std::vector<Vec3>& pts) {
  if (pts.empty()) return 1.0;
  Vec3 lo = pts[0], hi = pts[0];
  for (const Vec3& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return std::max((hi - lo).norm(), 1e-300);
}

// de Boor's algorithm at u (knots[degree] <= u <= knots[#cvs]).
Vec3 de_boor(const GeneralBSpline& s, double u) {
  const int p = s.degree, n = static_cast<int>(s.cvs.size());
  int k = p;
  while (k + 1 < n && s.knots[k + 1] <= u) ++k;
  std::vector<Vec3> d(p + 1);
  for (int j = 0; j <= p; ++j) d[j] = s.cvs[k - p + j];
  for (int r = 1; r <= p; ++r)
    for (int j = p; j >= r; --j) {
      const int i = k - p + j;
      const double den = s.knots[i + p - r + 1] - s.knots[i];
      const double a = den > 0.0 ? (u - s.knots[i]) / den : 0.0;
      d[j] = (1.0 - a) * d[j - 1] + a * d[j];
    }
  return d[p];
}

// A closed spline fitted to points along a closed curve (the last point not repeating the first).
CurveFile fitted(const std::filesystem::path& file, const Eigen::MatrixX3d& points,
                 std::string kind) {
  if (points.rows() < 4)
    throw InputError(file.string(),
                     kind + ": a closed wire needs at least 4 distinct points, the file has " +
                         std::to_string(points.rows()));
  FitOptions o;
  o.tolerance_factor = 0.25;  // a quarter of the mean distance between the points
  CurveFile c;
  try {
    const FitResult f = fit_closed_bspline(points, o);
    c.spline = f.spline;
    c.fit_deviation = std::max(f.max_deviation, f.max_curve_to_path);
  } catch (const Error& e) {
    throw InputError(file.string(), kind + ": " + e.what());
  }
  c.kind = std::move(kind);
  return c;
}

CurveFile from_points(const std::filesystem::path& file, std::vector<Vec3> pts, std::string kind) {
  const double eps = 1e-9 * scale_of(pts);
  std::vector<Vec3> clean;
  for (const Vec3& p : pts)
    if (clean.empty() || (p - clean.back()).norm() > eps) clean.push_back(p);
  if (clean.size() > 1 && (clean.front() - clean.back()).norm() <= eps) clean.pop_back();
  Eigen::MatrixX3d m(static_cast<Eigen::Index>(clean.size()), 3);
  for (std::size_t i = 0; i < clean.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = clean[i].transpose();
  return fitted(file, m, std::move(kind));
}

bool uniform(const std::vector<double>& knots) {
  if (knots.size() < 2) return false;
  const double step = knots[1] - knots[0];
  if (!(step > 0.0)) return false;
  for (std::size_t i = 1; i < knots.size(); ++i)
    if (std::abs(knots[i] - knots[i - 1] - step) > 1e-9 * std::max(1.0, std::abs(step)))
      return false;
  return true;
}

// The curve of a file's B-spline: exact when it is a closed uniform cubic (its last three CVs
// repeating the first three), else sampled over its domain and fitted. Open curves are refused.
CurveFile from_bspline(const std::filesystem::path& file, const GeneralBSpline& s,
                       const std::string& kind) {
  const int p = s.degree, n = static_cast<int>(s.cvs.size());
  if (p < 1 || n <= p || static_cast<int>(s.knots.size()) != n + p + 1)
    throw InputError(file.string(), kind + ": degree " + std::to_string(p) + " with " +
                                        std::to_string(n) + " control points needs " +
                                        std::to_string(n + p + 1) + " knots, the file has " +
                                        std::to_string(s.knots.size()));
  const double eps = 1e-9 * scale_of(s.cvs);
  bool wrapped = p == 3 && n >= 6 && uniform(s.knots);
  for (int j = 0; wrapped && j < 3; ++j) wrapped = (s.cvs[n - 3 + j] - s.cvs[j]).norm() <= eps;
  if (wrapped) {
    Eigen::MatrixX3d P(n - 3, 3);
    for (int i = 0; i < n - 3; ++i) P.row(i) = s.cvs[i].transpose();
    CurveFile c;
    c.spline = make_closed_bspline(P);
    c.exact = true;
    c.kind = kind;
    return c;
  }
  const double u0 = s.knots[p], u1 = s.knots[n];
  const Vec3 a = de_boor(s, u0), b = de_boor(s, u1);
  const double gap = (a - b).norm();
  if (gap > 1e-6 * scale_of(s.cvs))
    throw InputError(file.string(), kind + ": the curve is open (its ends are " +
                                        format_shortest(gap) +
                                        " apart); a wire is one closed loop");
  const int samples = std::max(400, 24 * (n - p));
  std::vector<Vec3> pts;
  for (int k = 0; k < samples; ++k) pts.push_back(de_boor(s, u0 + (u1 - u0) * k / samples));
  return from_points(file, pts, kind);
}

// ---- OBJ -------------------------------------------------------------------------------------

std::vector<std::string> obj_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line, joined;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.back() == '\\') {  // OBJ's line continuation
      joined += line.substr(0, line.size() - 1) + ' ';
      continue;
    }
    lines.push_back(joined + line);
    joined.clear();
  }
  if (!joined.empty()) lines.push_back(joined);
  return lines;
}

int obj_index(const std::filesystem::path& file, std::size_t line, const std::string& word,
              int nv) {
  const std::string head = word.substr(0, word.find('/'));
  int i = 0;
  const auto r = std::from_chars(head.data(), head.data() + head.size(), i);
  if (r.ec != std::errc() || i == 0)
    throw InputError(file.string(), "bad vertex index '" + word + "'", {line, {}});
  const int k = i > 0 ? i - 1 : nv + i;
  if (k < 0 || k >= nv)
    throw InputError(
        file.string(),
        "vertex index " + head + " is out of range (" + std::to_string(nv) + " vertices so far)",
        {line, {}});
  return k;
}

double obj_number(const std::filesystem::path& file, std::size_t line, const std::string& word) {
  double v = 0.0;
  const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
  if (r.ec != std::errc() || r.ptr != word.data() + word.size() || !std::isfinite(v))
    throw InputError(file.string(), "not a number: '" + word + "'", {line, {}});
  return v;
}

// `l` segments chained end to end into one loop.
std::vector<int> chain(const std::filesystem::path& file, std::vector<std::vector<int>> parts) {
  std::vector<int> loop = parts.front();
  parts.erase(parts.begin());
  while (!parts.empty()) {
    auto it = std::find_if(parts.begin(), parts.end(), [&](const std::vector<int>& q) {
      return q.front() == loop.back() || q.back() == loop.back();
    });
    if (it == parts.end())
      throw InputError(file.string(), "the `l` elements do not join into one wire");
    if (it->front() != loop.back()) std::reverse(it->begin(), it->end());
    loop.insert(loop.end(), it->begin() + 1, it->end());
    parts.erase(it);
  }
  return loop;
}

CurveFile read_obj_curve(const std::filesystem::path& file, const std::string& text) {
  std::vector<Vec3> v;
  GeneralBSpline curve;
  bool have_curve = false, rational = false;
  std::vector<std::vector<int>> lines;
  int degree = 3;
  const std::vector<std::string> all = obj_lines(text);
  for (std::size_t ln = 0; ln < all.size(); ++ln) {
    std::istringstream s(all[ln]);
    std::vector<std::string> w;
    for (std::string t; s >> t;) w.push_back(t);
    if (w.empty() || w[0][0] == '#') continue;
    const std::size_t at = ln + 1;
    if (w[0] == "v") {
      if (w.size() < 4) throw InputError(file.string(), "a vertex needs x y z", {at, {}});
      v.emplace_back(obj_number(file, at, w[1]), obj_number(file, at, w[2]),
                     obj_number(file, at, w[3]));
    } else if (w[0] == "cstype") {
      rational = w.size() > 2 && w[1] == "rat";
      if (w.back() != "bspline")
        throw InputError(file.string(), "curve type '" + w.back() + "' is not read (bspline is)",
                         {at, {}});
    } else if (w[0] == "deg" && w.size() >= 2) {
      degree = static_cast<int>(obj_number(file, at, w[1]));
    } else if (w[0] == "curv" && !have_curve && w.size() > 3) {
      curve.degree = degree;
      for (std::size_t i = 3; i < w.size(); ++i)
        curve.cvs.push_back(v[obj_index(file, at, w[i], static_cast<int>(v.size()))]);
      have_curve = true;
    } else if (w[0] == "parm" && have_curve && curve.knots.empty() && w.size() > 2) {
      for (std::size_t i = 2; i < w.size(); ++i) curve.knots.push_back(obj_number(file, at, w[i]));
    } else if (w[0] == "l" && w.size() >= 3) {
      std::vector<int> part;
      for (std::size_t i = 1; i < w.size(); ++i)
        part.push_back(obj_index(file, at, w[i], static_cast<int>(v.size())));
      lines.push_back(std::move(part));
    }
  }
  if (have_curve) {
    if (rational)
      throw InputError(file.string(), "rational curves are not read (a wire is a plain B-spline)");
    return from_bspline(file, curve, "OBJ curv");
  }
  if (lines.empty())
    throw InputError(file.string(), "no `curv` or `l` element: no curve in the file");
  std::vector<Vec3> pts;
  for (int i : chain(file, std::move(lines))) pts.push_back(v[i]);
  return from_points(file, pts, "OBJ polyline");
}

// ---- USD ASCII -------------------------------------------------------------------------------

// The text of `name = ...` up to the end of the value (a token in quotes, or a bracketed list).
std::string usd_value(const std::string& block, const std::string& name) {
  const std::size_t at = block.find(name);
  if (at == std::string::npos) return {};
  const std::size_t eq = block.find('=', at + name.size());
  if (eq == std::string::npos) return {};
  std::size_t b = block.find_first_not_of(" \t\r\n", eq + 1);
  if (b == std::string::npos) return {};
  if (block[b] == '"') return block.substr(b + 1, block.find('"', b + 1) - b - 1);
  if (block[b] == '[') {
    int depth = 0;
    for (std::size_t i = b; i < block.size(); ++i) {
      depth += block[i] == '[' ? 1 : block[i] == ']' ? -1 : 0;
      if (depth == 0) return block.substr(b + 1, i - b - 1);
    }
  }
  return block.substr(b, block.find_first_of(" \t\r\n", b) - b);
}

std::vector<double> numbers_in(const std::string& text) {
  std::vector<double> out;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    if (std::isdigit(static_cast<unsigned char>(*p)) || *p == '-' || *p == '+' || *p == '.') {
      double v = 0.0;
      const auto r = std::from_chars(p, end, v);
      if (r.ec == std::errc()) {
        out.push_back(v);
        p = r.ptr;
        continue;
      }
    }
    ++p;
  }
  return out;
}

CurveFile read_usd_curve(const std::filesystem::path& file, const std::string& text) {
  const std::size_t prim = text.find("BasisCurves");
  if (prim == std::string::npos)
    throw InputError(file.string(), "no BasisCurves prim: no curve in the file");
  const std::string block = text.substr(prim);
  const std::string type = usd_value(block, "type"), basis = usd_value(block, "basis");
  const std::string wrap = usd_value(block, "wrap");
  const std::vector<double> counts = numbers_in(usd_value(block, "curveVertexCounts"));
  const std::vector<double> xyz = numbers_in(usd_value(block, "points"));
  if (xyz.size() < 12 || xyz.size() % 3 != 0)
    throw InputError(file.string(), "BasisCurves: the points are missing or not (x, y, z) triples");
  const std::size_t n = counts.empty() ? xyz.size() / 3 : static_cast<std::size_t>(counts[0]);
  if (n * 3 > xyz.size())
    throw InputError(file.string(), "BasisCurves: curveVertexCounts exceeds the points");
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) pts.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  CurveFile c;
  if (type == "linear") {
    c = from_points(file, pts, "USD BasisCurves (linear)");
  } else if (type == "cubic" && (basis == "bspline" || basis.empty())) {
    GeneralBSpline s;
    s.degree = 3;
    s.cvs = pts;
    if (wrap == "periodic")
      for (int j = 0; j < 3; ++j) s.cvs.push_back(pts[j]);
    for (std::size_t k = 0; k < s.cvs.size() + 4; ++k) s.knots.push_back(static_cast<double>(k));
    c = from_bspline(file, s, "USD BasisCurves");
  } else {
    throw InputError(file.string(), "BasisCurves of type '" + type + "' and basis '" + basis +
                                        "' are not read (cubic bspline or linear are)");
  }
  const std::vector<double> mpu = numbers_in(usd_value(text.substr(0, prim), "metersPerUnit"));
  if (!mpu.empty() && mpu[0] > 0.0) c.units_mm = 1000.0 * mpu[0];
  return c;
}

// ---- Maya ASCII ------------------------------------------------------------------------------

std::optional<double> maya_unit_mm(const std::string& text) {
  const std::size_t at = text.find("currentUnit");
  if (at == std::string::npos) return 10.0;  // Maya's default linear unit, cm
  const std::size_t l = text.find("-l", at);
  if (l == std::string::npos) return 10.0;
  std::istringstream s(text.substr(l + 2, 40));
  std::string unit;
  s >> unit;
  const std::pair<const char*, double> units[] = {
      {"mm", 1.0},   {"millimeter", 1.0}, {"cm", 10.0},  {"centimeter", 10.0},
      {"m", 1000.0}, {"meter", 1000.0},   {"in", 25.4},  {"inch", 25.4},
      {"ft", 304.8}, {"foot", 304.8},     {"yd", 914.4}, {"yard", 914.4}};
  for (const auto& [name, mm] : units)
    if (unit == name || unit == std::string(name) + ";") return mm;
  return std::nullopt;
}

CurveFile read_maya_curve(const std::filesystem::path& file, const std::string& text) {
  const std::size_t at = text.find("-type \"nurbsCurve\"");
  if (at == std::string::npos)
    throw InputError(file.string(), "no nurbsCurve `.cc` attribute: no curve in the file");
  const std::vector<double> v = numbers_in(text.substr(at + 18, text.find(';', at) - at - 18));
  // degree spans form rational(no/yes is a word, so absent here) dimension, then knots, CVs.
  const std::string head = text.substr(at + 18, 80);
  const bool rational = head.find("yes") != std::string::npos;
  if (v.size() < 5) throw InputError(file.string(), "nurbsCurve: the `.cc` data is incomplete");
  GeneralBSpline s;
  s.degree = static_cast<int>(v[0]);
  const int dim = static_cast<int>(v[3]);
  const std::size_t nk = static_cast<std::size_t>(v[4]);
  if (rational)
    throw InputError(file.string(), "rational curves are not read (a wire is a plain B-spline)");
  if (dim != 3 || v.size() < 6 + nk)
    throw InputError(file.string(), "nurbsCurve: a 3D curve with its knots is needed");
  std::vector<double> maya_knots(v.begin() + 5, v.begin() + 5 + static_cast<std::ptrdiff_t>(nk));
  const std::size_t ncv = static_cast<std::size_t>(v[5 + nk]);
  if (v.size() < 6 + nk + 3 * ncv)
    throw InputError(file.string(), "nurbsCurve: fewer CVs than it says");
  for (std::size_t i = 0; i < ncv; ++i) {
    const std::size_t b = 6 + nk + 3 * i;
    s.cvs.emplace_back(v[b], v[b + 1], v[b + 2]);
  }
  // Maya omits the first and last knot of the usual vector; put them back one step out.
  if (maya_knots.size() >= 2) {
    s.knots.push_back(2 * maya_knots[0] - maya_knots[1]);
    s.knots.insert(s.knots.end(), maya_knots.begin(), maya_knots.end());
    s.knots.push_back(2 * maya_knots.back() - maya_knots[maya_knots.size() - 2]);
  }
  CurveFile c = from_bspline(file, s, "Maya nurbsCurve");
  c.units_mm = maya_unit_mm(text);
  return c;
}

// ---- JSON ------------------------------------------------------------------------------------

std::vector<Vec3> json_points(const std::filesystem::path& file, const nlohmann::json& a) {
  if (!a.is_array()) throw InputError(file.string(), "expected a list of points [[x, y, z], ...]");
  std::vector<Vec3> pts;
  for (const auto& p : a) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
      throw InputError(file.string(), "point " + std::to_string(pts.size()) + " is not [x, y, z]");
    pts.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!pts.back().allFinite())
      throw InputError(file.string(), "point " + std::to_string(pts.size() - 1) + " is not finite");
  }
  return pts;
}

CurveFile read_json_curve(const std::filesystem::path& file, const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(file.string(), std::string("not valid JSON: ") + e.what());
  }
  if (j.is_object() && j.contains("control_points")) {
    const std::vector<Vec3> cps = json_points(file, j["control_points"]);
    if (cps.size() < 4)
      throw InputError(file.string(), "a closed cubic needs at least 4 control points");
    Eigen::MatrixX3d P(static_cast<Eigen::Index>(cps.size()), 3);
    for (std::size_t i = 0; i < cps.size(); ++i)
      P.row(static_cast<Eigen::Index>(i)) = cps[i].transpose();
    CurveFile c;
    c.spline = make_closed_bspline(P);
    c.exact = true;
    c.kind = "JSON control points";
    return c;
  }
  return from_points(file,
                     json_points(file, j.is_object() && j.contains("points") ? j["points"] : j),
                     "JSON points");
}

std::string lower_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return e;
}

}  // namespace

CurveFile read_curve_file(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".obj" && ext != ".usda" && ext != ".ma" && ext != ".json")
    throw InputError(file.string(),
                     "unknown curve format '" + ext + "' (.obj .usda .ma .json are read)");
  const std::string text = read_text(file);
  if (text.empty()) throw InputError(file.string(), "the file is empty");
  if (ext == ".obj") return read_obj_curve(file, text);
  if (ext == ".usda") return read_usd_curve(file, text);
  if (ext == ".ma") return read_maya_curve(file, text);
  return read_json_curve(file, text);
}

}  // namespace ws

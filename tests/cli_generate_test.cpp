// End-to-end tests of `wiresculpt generate`: the files it writes, determinism across thread
// counts, the --params file, refused options and cancellation.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "support/cli.h"
#include "support/models.h"

namespace ws {
namespace {

using test::quoted;
using test::run_cli;
using test::RunResult;
using test::slurp;

// Quick settings: a coarse working mesh and a narrow beam.
const std::string kQuick = " --resolution 60 -M 5 -K 3 --max-sites 8 --progress none";

std::string generate_cmd(const std::filesystem::path& out, const std::string& extra = "") {
  return "generate " + quoted(test::bundled_spot()) + " -o " + quoted(out) + kQuick + " " + extra;
}

TEST(CliGenerate, WritesEveryFileWithTheDocumentedSchema) {
  const std::filesystem::path dir = test::temp_dir("gen_files");
  const RunResult r = run_cli(generate_cmd(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("rank"), std::string::npos) << "no ranked table:\n" << r.out;
  EXPECT_NE(r.out.find("overview.svg"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "candidates.json"));
  EXPECT_EQ(j["schema"], "wiresculpt.candidates/1");
  EXPECT_EQ(j["model"]["vertices"].get<int>(), 2930);
  EXPECT_FALSE(j["parameters"].contains("threads"));
  EXPECT_EQ(j["parameters"]["M"].get<int>(), 5);
  EXPECT_EQ(j["parameters"]["a-star"].get<double>(), 1.98);
  const int n_sites = static_cast<int>(j["landmarks"].size());
  ASSERT_GE(n_sites, 2);
  const auto& cands = j["candidates"];
  ASSERT_GE(cands.size(), 1u);
  double last_e = -1.0;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const auto& c = cands[i];
    EXPECT_EQ(c["rank"].get<int>(), static_cast<int>(i) + 1);
    EXPECT_TRUE(c["closed"].get<bool>());
    EXPECT_GE(c["E"].get<double>(), last_e);
    last_e = c["E"].get<double>();
    EXPECT_NEAR(c["E"].get<double>(), c["Ec"].get<double>() + c["Er"].get<double>(), 1e-9);
    EXPECT_EQ(static_cast<int>(c["site_order"].size()), n_sites);
    EXPECT_EQ(c["metrics"]["sites_visited"].get<int>(), n_sites);
    const auto& s = c["spline"];
    EXPECT_EQ(s["degree"].get<int>(), 3);
    const std::size_t n = s["control_points"].size();
    EXPECT_EQ(s["knots"].size(), n + 1);
    EXPECT_GT(s["samples"].size(), n);
    EXPECT_GT(c["path"].size(), 3u);
    for (const char* key :
         {"wire_length", "min_bend_radius_lbar", "feature_coverage", "redundancy"})
      EXPECT_TRUE(c["metrics"].contains(key)) << key;
    const std::string nn = (i + 1 < 10 ? "0" : "") + std::to_string(i + 1);
    const std::string obj = slurp(dir / "out" / ("candidate_" + nn + ".obj"));
    EXPECT_NE(obj.find("\nl "), std::string::npos);
    EXPECT_NE(obj.find("\ncurv 0 "), std::string::npos);
    EXPECT_NE(obj.find("\nparm u "), std::string::npos);
    const std::string svg = slurp(dir / "out" / ("candidate_" + nn + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("top"), std::string::npos);
  }
  EXPECT_NE(slurp(dir / "out" / "overview.svg").find("#1 "), std::string::npos);
  const nlohmann::json t = nlohmann::json::parse(slurp(dir / "out" / "timings.json"));
  EXPECT_GE(t["stages"].size(), 5u);
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, OutputIsByteIdenticalForOneAndTwoThreads) {
  const std::filesystem::path dir = test::temp_dir("gen_threads");
  ASSERT_EQ(run_cli(generate_cmd(dir / "t1", "--threads 1")).exit_code, 0);
  ASSERT_EQ(run_cli(generate_cmd(dir / "t2", "--threads 2")).exit_code, 0);
  const std::string a = slurp(dir / "t1" / "candidates.json");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == slurp(dir / "t2" / "candidates.json"));
  EXPECT_TRUE(slurp(dir / "t1" / "overview.svg") == slurp(dir / "t2" / "overview.svg"));
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, ParamsFileIsAppliedAndItsOwnOutputRoundTrips) {
  const std::filesystem::path dir = test::temp_dir("gen_params");
  const std::filesystem::path params = dir / "p.json";
  std::ofstream(params) << R"({"a": 1.2, "b_star": 0.7, "K": 2, "M": 3, "candidates": 2,
                             "view": ["left"], "no-concavity-filter": true})";
  const RunResult r =
      run_cli("generate " + quoted(test::bundled_spot()) + " -o " + quoted(dir / "a") +
              " --params " + quoted(params) + " --resolution 60 --max-sites 8 --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "a" / "candidates.json"));
  const auto& p = j["parameters"];
  EXPECT_EQ(p["a"].get<double>(), 1.2);
  EXPECT_EQ(p["b-star"].get<double>(), 0.7);
  EXPECT_EQ(p["K"].get<int>(), 2);
  EXPECT_EQ(p["M"].get<int>(), 3);
  EXPECT_EQ(p["view"], nlohmann::json::array({"left"}));
  EXPECT_TRUE(p["no-concavity-filter"].get<bool>());
  EXPECT_LE(j["candidates"].size(), 2u);
  // The command line wins over the file.
  const RunResult r2 = run_cli("generate " + quoted(test::bundled_spot()) + " -o " +
                               quoted(dir / "b") + " --params " + quoted(params) + " -K 1" +
                               " --resolution 60 --max-sites 8 --progress none");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "b" / "candidates.json"))["parameters"]["K"], 1);
  // params.json, fed back alone, gives the same candidates.
  const RunResult r3 =
      run_cli("generate " + quoted(test::bundled_spot()) + " -o " + quoted(dir / "c") +
              " --params " + quoted(dir / "a" / "params.json") + " --progress none");
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  EXPECT_TRUE(slurp(dir / "a" / "candidates.json") == slurp(dir / "c" / "candidates.json"));
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, ProgressJsonIsOneObjectPerLineWithStageFractionAndTimeLeft) {
  const std::filesystem::path dir = test::temp_dir("gen_progress");
  const RunResult r =
      run_cli("generate " + quoted(test::bundled_spot()) + " -o " + quoted(dir / "out") +
              " --resolution 60 -M 3 -K 3 --max-sites 8" + " --progress json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.err);
  std::string line, stage;
  double last = 0.0;
  std::set<std::string> stages;
  int n = 0;
  while (std::getline(lines, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);  // every line is one object
    ASSERT_TRUE(j.contains("stage") && j.contains("fraction") && j.contains("seconds_left"));
    const double f = j["fraction"].get<double>();
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    EXPECT_TRUE(j["seconds_left"].is_null() || j["seconds_left"].get<double>() >= 0.0);
    if (j["stage"] == stage) EXPECT_GE(f, last) << line;
    stage = j["stage"].get<std::string>();
    last = f;
    stages.insert(stage);
    ++n;
  }
  EXPECT_GT(n, 10);
  for (const char* s : {"read", "remesh", "factor", "landmarks", "search", "spline", "pictures"})
    EXPECT_TRUE(stages.count(s)) << s;
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, TourMethodWritesOneCandidate) {
  const std::filesystem::path dir = test::temp_dir("gen_tour");
  const RunResult r = run_cli(generate_cmd(dir / "out", "--method tour"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "out" / "candidates.json"));
  EXPECT_EQ(j["parameters"]["method"], "tour");
  ASSERT_EQ(j["candidates"].size(), 1u);
  EXPECT_TRUE(j["candidates"][0]["closed"].get<bool>());
  EXPECT_EQ(j["candidates"][0]["site_order"].size(), j["landmarks"].size());
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, InvalidOptionsAreRefusedClearlyWithoutOutput) {
  const std::filesystem::path dir = test::temp_dir("gen_bad");
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {{"-K 0", "-K"},
                        {"--a 2.5", "--a"},
                        {"--a -0.1", "--a"},
                        {"--a-star 2", "--a-star"},
                        {"-M 0", "-M"},
                        {"--method greedy", "--method"},
                        {"--lambda -1", "--lambda"}};
  for (const Case& c : cases) {
    const RunResult r = run_cli(generate_cmd(dir / "out", c.args));
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
  }
  // Params files: an unknown key, a bad value, broken JSON; each names the file.
  const std::pair<std::string, std::string> files[] = {
      {R"({"a": 1.0, "alpha": 3})", "unknown key 'alpha'"},
      {R"({"a-star": 2.0})", "a-star"},
      {R"({"lambda": -1})", "lambda"},
      {R"({"a": 1.0,)", "not valid JSON"},
      {R"({"a": 1e99999})", "not valid JSON"},
      {R"([1, 2])", "one JSON object"},
      {R"({"output": "/tmp/x"})", "unknown key 'output'"}};
  int k = 0;
  for (const auto& [text, says] : files) {
    const std::filesystem::path p = dir / ("params" + std::to_string(k++) + ".json");
    std::ofstream(p) << text;
    const RunResult r = run_cli(generate_cmd(dir / "out", "--params " + quoted(p)));
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(says), std::string::npos) << text << ": " << r.err;
    EXPECT_NE(r.err.find(p.filename().string()), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "candidates.json"));
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, AnOutputThatCannotBeWrittenIsAnOutputErrorWithThePathAndTheReason) {
  const std::filesystem::path dir = test::temp_dir("gen_unwritable");
  std::ofstream(dir / "a_file") << "not a folder";
  // A folder inside a regular file cannot be made: the OS says "Not a directory".
  const RunResult r = run_cli(generate_cmd(dir / "a_file" / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a_file/out"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

// Starts `wiresculpt generate` on the bundled model with extra options, sends SIGTERM after
// `after_ms` and checks that it ends promptly with 130 and without output.
void expect_clean_cancel(const char* opt, const char* value, int after_ms) {
  const std::filesystem::path dir = test::temp_dir("gen_cancel");
  const std::filesystem::path out = dir / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string model = test::bundled_spot().string(), o = out.string();
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
    execl(WS_CLI_PATH, WS_CLI_PATH, "generate", model.c_str(), "-o", o.c_str(), "--progress",
          "none", opt, value, static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  // Not a timing assertion of speed: a cancel that is not honoured would run for many seconds.
  EXPECT_LT(waited, 5.0);
  EXPECT_FALSE(std::filesystem::exists(out / "candidates.json"));
  EXPECT_FALSE(std::filesystem::exists(out / "overview.svg"));
  std::filesystem::remove_all(dir);
}

TEST(CliGenerate, SigtermDuringTheSearchStopsAndLeavesNoFiles) {
  expect_clean_cancel("-M", "30", 2500);
}

// Remeshing to a fine working mesh runs for seconds inside CGAL without a cancel check: the
// watchdog still ends the run.
TEST(CliGenerate, SigtermDuringRemeshingStopsAndLeavesNoFiles) {
  expect_clean_cancel("--resolution", "800", 1200);
}

}  // namespace
}  // namespace ws

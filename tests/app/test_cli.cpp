// The tsg program as a user runs it.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "interact/tracking.h"

namespace {

struct Result {
  int status;
  std::string output;
};

Result run_command(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// stderr goes where `errors` says: with stdout ("&1") or into a file.
Result run(const std::string& args, const std::string& errors = "&1") {
  return run_command(std::string(TSG_BINARY) + " " + args + " 2>" + errors);
}

// A job that draws loads Mesa's OpenGL driver, which leaks 112 bytes when it is unloaded at
// exit; LeakSanitizer cannot name the unloaded library to ignore only that, so the sanitizer
// build checks no leaks in these jobs (tests/CMakeLists.txt, OPENGL).
Result run_drawing(const std::string& args) {
  return run_command("LSAN_OPTIONS=detect_leaks=0 " + std::string(TSG_BINARY) + " " + args +
                     " 2>&1");
}

// The same with stdout alone in `output` and stderr in `errors` (for --json -).
struct SplitResult {
  int status;
  std::string output, errors;
};

SplitResult run_split(const std::string& args) {
  const std::filesystem::path errors = std::filesystem::temp_directory_path() /
                                       ("tsg_cli_stderr_" + std::to_string(::getpid()));
  const Result r = run(args, errors.string());
  std::ifstream in(errors);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(errors);
  return {r.status, r.output, text};
}

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("tsg_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Cli, DemoSaysWhatItDidAndWhereTheOutputsAre) {
  const auto dir = temp_dir() / "demo";
  const Result r = run_drawing("demo --swarm-cycles 100 --bend-cycles 2000 --view-frames 3 --out " +
                               dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("128 objects, 12800 particles, 5632 anchors"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("EI_sim = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("and reference differ by at most"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("The simulated stick decoded 2160 of 2160 commands"), std::string::npos)
      << r.output;
  for (const char* f :
       {"mt_swarm_128.xyz", "mt_swarm_128.csv", "cantilever.xyz", "cantilever.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_NE(r.output.find((dir / f).string()), std::string::npos) << f;
  }
  if (std::getenv("DISPLAY"))
    EXPECT_NE(r.output.find("The viewer showed 3 frames"), std::string::npos) << r.output;
  else
    EXPECT_TRUE(std::filesystem::exists(dir / "mt_swarm_128.png")) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BenchWritesTheDocumentedJson) {
  const auto file = temp_dir() / "bench.json";
  const Result r = run("bench --quick --json " + file.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_TRUE(doc["machine"].contains("cpu"));
  // 5 chain swarms, the 128-filament scene, then the cost of two hands
  ASSERT_EQ(doc["results"].size(), 7u);
  EXPECT_EQ(doc["results"][5]["name"], "mt_swarm_128");
  const nlohmann::json& hands = doc["results"][6];
  EXPECT_EQ(hands["name"], "hands_push");
  for (const char* key : {"added_per_cycle_s", "latency_mean_s", "latency_max_s", "frame_budget_s"})
    EXPECT_TRUE(hands.contains(key)) << key;
  EXPECT_NE(hands["stick"].get<std::string>().find("decoded 60 of 60"), std::string::npos)
      << "5 frames x 12 sites";
  for (std::size_t i = 0; i < 6; ++i) {
    const nlohmann::json& res = doc["results"][i];
    for (const char* key :
         {"name", "backend", "nodes", "springs", "cycles", "cycles_per_s", "node_cycles_per_s"})
      EXPECT_TRUE(res.contains(key)) << key;
    EXPECT_GT(res["cycles"].get<double>(), 0);
    EXPECT_NEAR(res["node_cycles_per_s"].get<double>(),
                res["cycles_per_s"].get<double>() * res["nodes"].get<double>(),
                1e-6 * res["node_cycles_per_s"].get<double>());
  }
  std::size_t leftovers = 0;
  for (const auto& e : std::filesystem::directory_iterator(file.parent_path()))
    leftovers += e.path().filename().string().find(".tmp") != std::string::npos;
  EXPECT_EQ(leftovers, 0u) << "no temporary file left behind";
  std::filesystem::remove_all(file.parent_path());
}

TEST(Cli, RunWritesTrajectoryAndSummary) {
  const auto dir = temp_dir() / "run";
  const SplitResult r = run_split("run " + std::string(TSG_EXAMPLES_DIR) +
                                  "/cantilever.toml --cycles 300 --json - --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output << r.errors;
  const nlohmann::json s = nlohmann::json::parse(r.output);  // stdout is the JSON alone
  EXPECT_NE(r.errors.find("Trajectory: "), std::string::npos) << "the text on stderr";
  for (const char* key :
       {"nodes", "particles", "anchors", "springs", "cycles", "wall_s", "cycles_per_s"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["cycles"], 300);
  EXPECT_EQ(s["particles"], 100);
  EXPECT_EQ(s["anchors"], 44);
  EXPECT_EQ(s["nodes"], 144);
  EXPECT_TRUE(std::filesystem::exists(dir / "cantilever.xyz"));
  EXPECT_TRUE(std::filesystem::exists(dir / "cantilever.csv"));
  EXPECT_EQ(s["trajectory"]["frames"], 2);  // cycles 0 and 300 (every 1000)
  std::filesystem::remove_all(dir);
}

// SIGTERM (timeout, a batch system) stops a run between chunks: it keeps the frames written so
// far and a restart file, exits with 128 + 15, and --resume goes on from there to the end.
TEST(Cli, AStoppedRunKeepsItsResultsAndResumes) {
  const auto dir = temp_dir() / "stopped";
  std::filesystem::remove_all(dir);
  const std::string scene = std::string(TSG_EXAMPLES_DIR) + "/cantilever.toml";
  const Result stopped = run_command(
      "timeout --preserve-status -s TERM 2 " + std::string(TSG_BINARY) + " run " + scene +
      " --cycles 1000000000 --quiet --out " + dir.string() + " 2>&1");
  EXPECT_EQ(stopped.status, 128 + 15) << stopped.output;
  const std::string said = "Stopped by SIGTERM at cycle ";
  const std::size_t at = stopped.output.find(said);
  ASSERT_NE(at, std::string::npos) << stopped.output;
  const std::uint64_t cycle = std::stoull(stopped.output.substr(at + said.size()));
  EXPECT_TRUE(std::filesystem::exists(dir / "cantilever.xyz"));
  ASSERT_TRUE(std::filesystem::exists(dir / "cantilever.restart")) << stopped.output;
  const SplitResult resumed = run_split("run " + scene + " --quiet --json - --out " + dir.string() +
                                        " --cycles " + std::to_string(cycle + 2000) + " --resume " +
                                        (dir / "cantilever.restart").string());
  ASSERT_EQ(resumed.status, 0) << resumed.errors;
  const nlohmann::json s = nlohmann::json::parse(resumed.output);
  EXPECT_EQ(s["cycle"], cycle + 2000);
  EXPECT_EQ(s["cycles"], 2000);
  EXPECT_EQ(s["resumed_from"]["cycle"], cycle);
  // Frames every 10,000 cycles from 0, and the last: as one run to that cycle would write.
  EXPECT_EQ(s["trajectory"]["frames"], (cycle + 2000) / 10000 + 1 + ((cycle + 2000) % 10000 != 0));
  const SplitResult past = run_split("run " + scene + " --quiet --out " + dir.string() +
                                     " --cycles 1 --resume " +
                                     (dir / "cantilever.restart").string());
  EXPECT_EQ(past.status, 2);
  EXPECT_NE(past.errors.find("past the run's end"), std::string::npos) << past.errors;
  std::filesystem::remove_all(dir);
}

TEST(Cli, NegativeOrOverflowingCountsAreRefused) {
  const std::string scene = std::string(TSG_EXAMPLES_DIR) + "/cantilever.toml";
  for (const char* cycles : {"-1", "-5", "99999999999999999999", "1e5"}) {
    const Result r = run("run " + scene + " --cycles " + cycles);
    EXPECT_EQ(r.status, 2) << cycles;
    EXPECT_NE(r.output.find("--cycles"), std::string::npos) << r.output;
  }
  EXPECT_EQ(run("render " + scene + " --frames -1").status, 2);
  EXPECT_EQ(run("haptics replay procedural:push " + scene + " --frames -1").status, 2);
  // An --out that would create a folder at the root of the file system is refused.
  const Result out = run("run " + scene + " --cycles 1 --out /tsg-nonexistent-folder/run");
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.output.find("does not exist"), std::string::npos) << out.output;
  EXPECT_FALSE(std::filesystem::exists("/tsg-nonexistent-folder"));
}

TEST(Cli, BadSceneNamesFileAndLine) {
  const auto dir = temp_dir();
  const auto file = dir / "bad.toml";
  std::ofstream(file) << "[environment]\ndrag = 0.05\ncolision_strength = 1\n";
  const Result r = run("run " + file.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("bad.toml:3:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'collision_strength'"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BendReportsRigidityAsJson) {
  const SplitResult r = run_split("bend --method static --json -");
  ASSERT_EQ(r.status, 0) << r.errors;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_NE(r.errors.find("EI_sim = "), std::string::npos) << r.errors;
  for (const char* key : {"ei_sim", "ei_si", "length", "deflection_end", "profile_max_error",
                          "converged", "method", "params"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "static");
  EXPECT_NEAR(j["deflection_ratio"].get<double>(), 0.01, 1e-6);  // the automatic push
  EXPECT_NEAR(j["ei_si"].get<double>() / j["ei_sim"].get<double>(),
              6.4761023597e-21 * 24e-9 * 24e-9 * 24e-9 / std::pow(4e-6 / 90, 2), 1e-30);
  const SplitResult dyn = run_split("bend --n-sections 4 --section-length 5 --json -");
  ASSERT_EQ(dyn.status, 0) << dyn.errors;
  const nlohmann::json d = nlohmann::json::parse(dyn.output);
  for (const char* key : {"retardation_cycles", "relaxation_cycles", "converged"})
    EXPECT_TRUE(d.contains(key)) << key;
  EXPECT_EQ(d["method"], "dynamic");
  EXPECT_TRUE(d["converged"].get<bool>());
  EXPECT_GT(d["retardation_cycles"].get<double>(), 0);
  const Result from_scene = run("bend --method static --scene " + std::string(TSG_EXAMPLES_DIR) +
                                "/cantilever.toml --object microtubule");
  EXPECT_EQ(from_scene.status, 0) << from_scene.output;
  const Result bad = run("bend --n-sections 0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("n_sections"), std::string::npos) << bad.output;
}

TEST(Cli, MechanicsJobsWriteTheirJsonKeys) {
  const auto dir = temp_dir() / "mech";
  std::filesystem::create_directories(dir);
  struct Job {
    std::string args, file;
    std::vector<std::string> keys;
  } jobs[] = {{"creep --n-sections 4 --section-length 5",
               "creep.json",
               {"tau_load", "tau_recovery", "r2_load", "r2_recovery", "permanent_deformation"}},
              {"calibrate --ei 1e-26",
               "calibrate.json",
               {"params", "ei_target", "ei_measured", "relative_error"}},
              {"stability --n-sections 4 --section-length 5 --kaa-values 0.1,1.2 --kap-values 0.1",
               "stability.json",
               {"cells", "disagreements", "units"}}};
  for (const Job& j : jobs) {
    const Result r = run(j.args + " --json " + (dir / j.file).string());
    ASSERT_EQ(r.status, 0) << j.args << "\n" << r.output;
    std::ifstream in(dir / j.file);
    const nlohmann::json doc = nlohmann::json::parse(in);
    for (const std::string& key : j.keys) EXPECT_TRUE(doc.contains(key)) << j.file << " " << key;
  }
  const Result far = run("calibrate --ei 1e-18 --fix-length");
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.output.find("outside what this formation reaches"), std::string::npos)
      << far.output;
  std::filesystem::remove_all(dir);
}

// The real microtubule for the overdamped dynamics: no stability limit, k_ap alone at the
// default anchor distance (2 diameters), one k_pa for every set; the dynamic check refused.
TEST(Cli, CalibrateForTheOverdampedDynamicsReachesTheRealMicrotubule) {
  const auto file = temp_dir() / "calibrate_overdamped.json";
  const Result r = run("calibrate --ei 2.2e-23 --overdamped --json " + file.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["dynamics"], "overdamped");
  EXPECT_NEAR(doc["ei_measured"].get<double>() / 2.2e-23, 1.0, 0.005);  // the tolerance asked
  EXPECT_EQ(doc["params"]["anchor_distance"].get<double>(), 2.0);
  EXPECT_EQ(doc["params"]["k_pa"].get<double>(), 0.05);  // 1 / (2 section_length)
  EXPECT_EQ(doc["params"]["section_length"].get<int>(), 10);
  std::filesystem::remove(file);
  const Result verify = run("calibrate --ei 2.2e-23 --overdamped --verify");
  EXPECT_EQ(verify.status, 2);
  EXPECT_NE(verify.output.find("--verify"), std::string::npos) << verify.output;
}

TEST(Cli, PdbInfoAndCoarseGrainIntoARunnableScene) {
  const std::string fixture = std::string(TSG_FIXTURES_DIR) + "/tubulin_fragment.pdb";
  const SplitResult info = run_split("pdb info " + fixture + " --json -");
  ASSERT_EQ(info.status, 0) << info.errors;
  const nlohmann::json j = nlohmann::json::parse(info.output);
  EXPECT_EQ(j["atoms"], 56);
  EXPECT_EQ(j["hetero_groups"], nlohmann::json({"MG", "ZN"}));
  EXPECT_EQ(j["length_unit"], "angstrom");
  const auto dir = temp_dir() / "pdb";
  std::filesystem::create_directories(dir);
  const Result cg = run("pdb coarse-grain " + fixture + " --grains 3 --out " +
                        (dir / "cg").string());
  ASSERT_EQ(cg.status, 0) << cg.output;
  EXPECT_NE(cg.output.find("grain 2:"), std::string::npos) << cg.output;
  const auto scene = dir / "cg" / "tubulin_fragment_coarse.toml";  // the folder was created
  ASSERT_TRUE(std::filesystem::exists(scene)) << cg.output;
  const SplitResult ran = run_split("run " + scene.string() + " --cycles 50 --json - --out " +
                                    dir.string());
  ASSERT_EQ(ran.status, 0) << ran.errors;
  EXPECT_EQ(nlohmann::json::parse(ran.output)["particles"], 3);
  const Result bad = run("pdb info " + scene.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("tubulin_fragment_coarse.toml"), std::string::npos) << bad.output;
  std::filesystem::remove_all(dir);
}

// One convention in every job: `--json -` puts the JSON alone on stdout (a JSON parser reads
// it whole) and the job's text on stderr.
TEST(Cli, JsonDashIsTheJsonAloneOnStdout) {
  const std::string ex = TSG_EXAMPLES_DIR;
  const std::string jobs[] = {
      "creep --n-sections 4 --section-length 5",
      "calibrate --ei 1e-26",
      "stability --n-sections 4 --section-length 5 --kaa-values 0.1 --kap-values 0.1",
      "sweep",
      "pdb coarse-grain " + std::string(TSG_FIXTURES_DIR) + "/tubulin_fragment.pdb --grains 3",
      "haptics replay procedural:push " + ex + "/hands_push.toml --frames 20",
      "bench --quick --case mt_swarm"};
  for (const std::string& job : jobs) {
    const SplitResult r = run_split(job + " --json -");
    ASSERT_EQ(r.status, 0) << job << "\n" << r.errors;
    nlohmann::json doc;
    EXPECT_NO_THROW(doc = nlohmann::json::parse(r.output)) << job << "\n" << r.output;
    EXPECT_TRUE(doc.is_object()) << job;
    EXPECT_FALSE(r.errors.empty()) << job << ": the text goes to stderr";
  }
}

// sweep and stability take the filament flags and --units as the other jobs do.
TEST(Cli, SweepAndStabilityTakeTheFilamentFlagsAndUnits) {
  const SplitResult sweep = run_split(
      "sweep --n-sections 5 --k-aa 0.2 --units simulation --json -");
  ASSERT_EQ(sweep.status, 0) << sweep.errors;
  const nlohmann::json s = nlohmann::json::parse(sweep.output);
  EXPECT_EQ(s["units"], "simulation");
  EXPECT_EQ(s["params"]["n_sections"], 5);
  EXPECT_EQ(s["params"]["k_aa"], 0.2);
  ASSERT_FALSE(s["series"].empty());
  for (const nlohmann::json& series : s["series"])
    EXPECT_EQ(series["ei_si"], series["ei_sim"]) << "simulation units: EI in SI is EI_sim";
  EXPECT_NE(sweep.errors.find("k_pp             no effect"), std::string::npos) << sweep.errors;
  const SplitResult stab = run_split(
      "stability --n-sections 4 --section-length 5 --kaa-values "
      "0.1 --kap-values 0.1 --units simulation --json -");
  ASSERT_EQ(stab.status, 0) << stab.errors;
  const nlohmann::json m = nlohmann::json::parse(stab.output);
  EXPECT_EQ(m["units"], "simulation");
  EXPECT_EQ(m["params"]["n_sections"], 4);
  EXPECT_EQ(m["cycles_s"], m["cycles"]) << "simulation units: a cycle is a second";
}

// --out is always a folder, created when missing (with its parents).
TEST(Cli, OutIsAFolderThatIsCreated) {
  const auto dir = temp_dir() / "out" / "deeper";
  const Result fit = run("fit --out " + (dir / "fit").string());
  ASSERT_EQ(fit.status, 0) << fit.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "fit" / "ei_fit.json")) << fit.output;
  const Result run_ = run("run " + std::string(TSG_EXAMPLES_DIR) +
                          "/cantilever.toml --cycles 10 --out " + (dir / "run").string());
  ASSERT_EQ(run_.status, 0) << run_.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "cantilever.xyz")) << run_.output;
  std::filesystem::remove_all(dir.parent_path());
}

std::string file_start(const std::filesystem::path& file, std::size_t bytes) {
  std::ifstream in(file, std::ios::binary);
  std::string text(bytes, '\0');
  in.read(text.data(), std::streamsize(bytes));
  text.resize(std::size_t(in.gcount()));
  return text;
}

// --plot FILE draws with the plotting script (src/plot/tsg_plot.py): PNG or SVG by the suffix,
// the JSON and CSV written as asked; no temporary file is left beside the figure.
TEST(Cli, PlotWritesPngOrSvgBySuffix) {
  const auto dir = temp_dir() / "plot";
  std::filesystem::create_directories(dir);
  const std::string bend = "bend --method static --n-sections 4 --section-length 5 ";
  const Result png = run(bend + "--plot " + (dir / "b.png").string() + " --json " +
                         (dir / "b.json").string() + " --csv " + (dir / "b.csv").string());
  ASSERT_EQ(png.status, 0) << png.output;
  EXPECT_EQ(file_start(dir / "b.png", 8), "\x89PNG\r\n\x1a\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "b.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "b.csv"));
  const Result svg = run(bend + "--plot " + (dir / "b.svg").string());
  ASSERT_EQ(svg.status, 0) << svg.output;
  EXPECT_NE(file_start(dir / "b.svg", 4096).find("<svg"), std::string::npos);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.is_regular_file();
  EXPECT_EQ(files, 4u) << "b.png, b.json, b.csv, b.svg and nothing else";
  const Result pdf = run(bend + "--plot " + (dir / "b.pdf").string());
  EXPECT_EQ(pdf.status, 2) << pdf.output;
  EXPECT_NE(pdf.output.find(".png or .svg"), std::string::npos) << pdf.output;
  std::filesystem::remove_all(dir);
}

// Without Python (or matplotlib) --plot fails naming Debian's package, with a nonzero status,
// and nothing measured is lost: the CSV is written and the JSON is kept beside the figure.
TEST(Cli, PlotWithoutPythonNamesThePackageAndKeepsTheResults) {
  const auto dir = temp_dir() / "no_python";
  std::filesystem::create_directories(dir);
  const Result r = run_command(
      "TSG_PYTHON=" + (dir / "no_such_python3").string() + " " + TSG_BINARY +
      " bend --method static --n-sections 4 --section-length 5 --plot " + (dir / "b.png").string() +
      " --csv " + (dir / "b.csv").string() + " 2>&1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("python3-matplotlib"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "b.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "b.csv"));
  ASSERT_TRUE(std::filesystem::exists(dir / "b.json")) << r.output;
  std::ifstream in(dir / "b.json");
  EXPECT_GT(nlohmann::json::parse(in)["ei_sim"].get<double>(), 0);
  std::filesystem::remove_all(dir);
}

// Every usage error exits with 2; --help with 0.
TEST(Cli, UsageErrorsExitWithTwo) {
  for (const char* args : {"frobnicate", "", "bend --no-such-flag", "run", "bend --n-sections x",
                           "bend --units furlongs", "pdb", "haptics replay"}) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << "tsg " << args << "\n" << r.output;
    EXPECT_FALSE(r.output.empty()) << "tsg " << args << " says why";
  }
  EXPECT_NE(run("frobnicate").output.find("unknown subcommand 'frobnicate'"), std::string::npos);
  EXPECT_EQ(run("--help").status, 0);
  EXPECT_EQ(run("bend --help").status, 0);
  EXPECT_EQ(run("--version").status, 0);
}

TEST(Cli, UnknownBackendIsAClearError) {
  const Result r = run("bench --quick --backend warp9");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown backend 'warp9'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reference, cpu"), std::string::npos) << r.output;
}

TEST(Cli, UnwritableOutputNamesTheFile) {
  const Result r = run("bench --quick --json /nonexistent-dir/out.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("/nonexistent-dir/out.json"), std::string::npos) << r.output;
}

TEST(Cli, HapticsReplayDrivesTheDeviceAndSummarises) {
  const auto dir = temp_dir();
  const std::string ex = TSG_EXAMPLES_DIR;
  const Result r = run("haptics replay " + ex + "/recordings/hand_push.hands " + ex +
                       "/hands_push.toml --device log:" + (dir / "glove.csv").string() +
                       " --json " + (dir / "replay.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("tracking lost, the hand is frozen at 2.20 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Latency from tracking sample"), std::string::npos) << r.output;
  std::ifstream json(dir / "replay.json");
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["frames"], 360);
  EXPECT_EQ(j["commands_sent"], 2160);
  EXPECT_GT(j["hands"]["right"]["peak_feedback"]["index"]["pressure"].get<int>(), 0);
  std::ifstream csv(dir / "glove.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 2161u) << "a header and every command";

  const Result gen = run("haptics generate sweep --rate 10 --out " + (dir / "rec").string());
  ASSERT_EQ(gen.status, 0) << gen.output;
  EXPECT_EQ(tsg::read_recording((dir / "rec" / "sweep.hands").string()).size(), 41u);
  const Result bad_gesture = run("haptics generate wave --out " + (dir / "w").string());
  EXPECT_EQ(bad_gesture.status, 2);
  EXPECT_NE(bad_gesture.output.find("known: push pinch sweep"), std::string::npos)
      << bad_gesture.output;
  std::ofstream(dir / "broken.hands") << "tsg-hands 1\nframe 0 right tracked\n1 2 3\n";
  const Result broken = run("haptics replay " + (dir / "broken.hands").string() + " " + ex +
                            "/hands_push.toml");
  EXPECT_EQ(broken.status, 2);
  EXPECT_NE(broken.output.find("broken.hands:3"), std::string::npos) << broken.output;
  const Result no_port = run("haptics replay procedural:push " + ex +
                             "/hands_push.toml --device /dev/ttyUSB-not-here");
  EXPECT_EQ(no_port.status, 2);
  EXPECT_NE(no_port.output.find("/dev/ttyUSB-not-here"), std::string::npos) << no_port.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, ListsBackends) {
  const Result r = run("backends");
  EXPECT_EQ(r.status, 0);
  // Then cuda where it was built, saying why it cannot run when there is no device.
  EXPECT_EQ(r.output.substr(0, 14), "reference\ncpu\n") << r.output;
  const std::string cuda = r.output.substr(std::min<std::size_t>(14, r.output.size()));
  EXPECT_TRUE(cuda.empty() || cuda == "cuda\n" ||
              cuda.rfind("cuda (unavailable: no CUDA device", 0) == 0)
      << r.output;
}

}  // namespace

TEST(Cli, ViewAndRenderSayWhatIsWrong) {
  EXPECT_EQ(run("view /no/such/scene.toml --frames 1").output,
            "tsg: error: /no/such/scene.toml: cannot read the scene file (does it exist?)\n");
  const std::string scene = std::string(TSG_EXAMPLES_DIR) + "/cantilever.toml";
  Result r = run("render " + scene + " --size 12by3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("expected WIDTHxHEIGHT"), std::string::npos) << r.output;
  r = run("view " + scene + " --screenshot x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--screenshot needs --frames"), std::string::npos) << r.output;
  if (std::getenv("DISPLAY")) {  // an OpenGL that is too old, as Mesa can pretend
    ::setenv("MESA_GL_VERSION_OVERRIDE", "3.3", 1);
    // Mesa's GLX leaks 128 bytes when it refuses the context, in a driver it unloads before
    // LeakSanitizer reports (no frame to suppress by name): no leak check for this one, as for
    // the OpenGL tests (tests/CMakeLists.txt).
    const char* lsan = std::getenv("LSAN_OPTIONS");
    const std::string kept = lsan ? lsan : "";
    ::setenv("LSAN_OPTIONS", "detect_leaks=0", 1);
    r = run("view " + scene + " --frames 1");
    if (lsan)
      ::setenv("LSAN_OPTIONS", kept.c_str(), 1);
    else
      ::unsetenv("LSAN_OPTIONS");
    ::unsetenv("MESA_GL_VERSION_OVERRIDE");
    if (r.status == 0) {  // a display whose OpenGL is not Mesa's ignores the override
      std::printf("note: this display's OpenGL ignores MESA_GL_VERSION_OVERRIDE; not checked\n");
    } else {
      EXPECT_EQ(r.status, 2);
      EXPECT_NE(r.output.find("no OpenGL 4.1 core context"), std::string::npos) << r.output;
    }
  }
}

TEST(Cli, RenderWritesThePicture) {
  const auto dir = temp_dir();
  const std::string out = (dir / "pictures" / "mt_swarm_128.png").string();
  const Result r = run_drawing("render " + std::string(TSG_EXAMPLES_DIR) +
                               "/mt_swarm_128.toml --frames 2 --size 64x36 --out " +
                               (dir / "pictures").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("1 picture: " + out), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int png_width(const std::filesystem::path& png) {
  std::ifstream in(png, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), sizeof b);  // the IHDR chunk's width, big-endian
  return (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
}

// tsg report gallery pictures every scene of a folder (a hands example with its recording),
// and docs/gallery.md, which it wrote, shows every example of the project with its picture.
TEST(Cli, TheGalleryPicturesEveryExampleAndTheDocsShowThem) {
  const auto dir = temp_dir();
  const std::filesystem::path examples(TSG_EXAMPLES_DIR);
  std::filesystem::create_directories(dir / "scenes");
  for (const char* name : {"hinge.toml", "hands_push.toml"})
    std::filesystem::copy_file(examples / name, dir / "scenes" / name);
  std::filesystem::copy(examples / "recordings", dir / "scenes" / "recordings");
  const Result r = run_drawing("report gallery --examples " + (dir / "scenes").string() +
                               " --size 96x54 --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string md = read_file(dir / "out" / "gallery.md");
  for (const char* name : {"hinge", "hands_push"}) {
    EXPECT_NE(md.find(std::string("\n## ") + name + "\n"), std::string::npos) << md;
    EXPECT_EQ(png_width(dir / "out" / "gallery" / (std::string(name) + ".png")), 96);
  }
  EXPECT_NE(md.find("with its recorded hands"), std::string::npos) << md;

  const std::filesystem::path docs = examples / ".." / "docs";
  const std::string shipped = read_file(docs / "gallery.md");
  for (const auto& e : std::filesystem::directory_iterator(examples)) {
    if (e.path().extension() != ".toml") continue;
    const std::string name = e.path().stem().string();
    EXPECT_NE(shipped.find("\n## " + name + "\n"), std::string::npos)
        << "docs/gallery.md does not show " << name << ": run ./tsg report gallery --out docs";
    EXPECT_TRUE(std::filesystem::exists(docs / "gallery" / (name + ".png"))) << name;
  }
  std::filesystem::remove_all(dir);
}

// With --hands and no --cycles-per-frame the scene's [hands] pace (100 cycles a frame in
// hands_pinch.toml, not the default 10); frames run exactly frames x cycles; bad camera and
// background values say what they expect.
TEST(Cli, RenderTakesTheScenesHandsPaceAndSaysWhatIsWrong) {
  const auto dir = temp_dir();
  const std::string scene = std::string(TSG_EXAMPLES_DIR) + "/hands_pinch.toml";
  Result r = run_drawing("render " + scene + " --hands procedural:pinch --frames 2 --size 32x18 " +
                         "--no-overlay --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 frames, 200 cycles"), std::string::npos) << r.output;
  r = run_drawing("render " + scene + " --hands procedural:pinch --frames 2 --size 32x18 " +
                  "--cycles-per-frame 7 --no-overlay --out " + dir.string());
  EXPECT_NE(r.output.find("2 frames, 14 cycles"), std::string::npos) << r.output;
  r = run("render " + scene + " --camera 30");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("expected AZIMUTH,ELEVATION"), std::string::npos) << r.output;
  r = run("render " + scene + " --camera 30,95");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("elevation"), std::string::npos) << r.output;
  r = run("render " + scene + " --background pink");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("expected #RRGGBB"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BenchViewMeasuresTheRendererOnBothSwarms) {
  const auto file = temp_dir() / "bench_view.json";
  const Result r = run_drawing("bench --view --quick --json " + file.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(file);
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["results"].size(), 2u);
  EXPECT_EQ(doc["results"][0]["name"], "view_mt_swarm_128");
  EXPECT_EQ(doc["results"][1]["name"], "view_mt_swarm_512");
  for (const auto& res : doc["results"])
    for (const char* key :
         {"frames_per_s", "draw_ms_per_frame", "simulate_ms_per_frame", "paused_frames_per_s",
          "draw_alone_ms_per_frame", "simulate_alone_ms_per_cycle", "gl"})
      EXPECT_TRUE(res.contains(key)) << key;
  std::filesystem::remove(file);
}

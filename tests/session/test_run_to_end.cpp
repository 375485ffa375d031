// The headless run of `tsg run`: trajectory frames and observable rows land on their cycles
// (and the last), the totals add up, and a run stopped by its caller keeps what it wrote and goes
// on from its restart file. Its clock
// only sizes the chunks: a clock that stands still or leaps gives the same outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "backends/registry.h"
#include "core/error.h"
#include "io/checkpoint.h"
#include "session/run_to_end.h"

namespace tsg::test {
namespace {

const char* scene_text = R"(
[environment]
drag = 0.05
temperature = 1e-4
exclude_bonded_contacts = false  # neighbours at one diameter jiggle in and out of touch

[run]
cycles = 250

[output]
trajectory = "t.xyz"
trajectory_every = 100
observables = "o.csv"
observables_every = 30

[[object]]
name = "filament"
type = "tensegrity"
n_sections = 3
section_length = 5
)";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A clock that leaps a second at each reading: every chunk looks slow.
class LeapingClock final : public Clock {
 public:
  double now_s() const override { return t_ += 1; }

 private:
  mutable double t_ = 0;
};

TEST(RunToEnd, OutputsLandOnTheirCyclesWhateverTheClock) {
  const Scene scene = parse_scene(scene_text, "run.toml");
  const auto dir = std::filesystem::temp_directory_path() / "tsg_run_to_end";
  std::filesystem::remove_all(dir);
  std::vector<std::string> csv;
  std::uint64_t calls = 0;
  const FrameClock still(1);
  const LeapingClock leaping;
  const std::vector<const Clock*> clocks = {&still, &leaping};
  for (const Clock* clock : clocks) {
    const EndResult r = run_to_end(scene, make_backend("cpu", {1}), scene.cycles, dir.string(),
                                   *clock, [&](const RunProgress& p) {
                                     EXPECT_LE(p.cycle, p.cycles);
                                     ++calls;
                                     return true;
                                   });
    EXPECT_EQ(r.total.cycles, 250u);
    EXPECT_EQ(r.trajectory_frames, 4u);  // cycles 0, 100, 200 and the last, 250
    EXPECT_EQ(r.trajectory, (dir / "t.xyz").string());
    csv.push_back(read(r.observables));
  }
  EXPECT_GT(calls, 2u);
  // Rows at 0, 30, ..., 240 and 250, the same under both clocks (the noise is keyed by cycle),
  // contacts included (a row's are those of its cycle, not of however many cycles its chunk ran).
  EXPECT_EQ(std::count(csv[0].begin(), csv[0].end(), '\n'), 1 + 9 + 1);
  EXPECT_NE(csv[0].find("\n240,"), std::string::npos);
  std::uint64_t touching = 0;
  for (std::size_t at = csv[0].find('\n'); at != std::string::npos;
       at = csv[0].find('\n', at + 1)) {
    std::istringstream row(csv[0].substr(at + 1, csv[0].find('\n', at + 1) - at - 1));
    std::string field;
    for (int k = 0; k < 5 && std::getline(row, field, ','); ++k) {
    }
    if (!field.empty()) touching = std::max<std::uint64_t>(touching, std::stoull(field));
  }
  EXPECT_GT(touching, 0u);  // contacts were counted, so the comparison below can tell
  EXPECT_NE(csv[0].find("\n240,"), std::string::npos);
  EXPECT_NE(csv[0].find("\n250,"), std::string::npos);
  EXPECT_EQ(csv[0], csv[1]);
  std::filesystem::remove_all(dir);
}

// A run stopped by its caller keeps what it wrote (whole frames and rows up to the cycle it
// stopped at) and its restart file; going on from it gives, byte for byte, the outputs of one
// uninterrupted run (the Brownian forces are keyed by the cycle, the state is exact in double).
TEST(RunToEnd, AStoppedRunKeepsItsOutputsAndGoesOnFromItsRestartFile) {
  const Scene scene = parse_scene(scene_text, "run.toml");
  const auto whole = std::filesystem::temp_directory_path() / "tsg_run_to_end_whole";
  const auto split = std::filesystem::temp_directory_path() / "tsg_run_to_end_split";
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(split);
  const FrameClock clock(1);
  run_to_end(scene, make_backend("cpu", {1}), scene.cycles, whole.string(), clock, {});
  const EndResult stopped = run_to_end(
      scene, make_backend("cpu", {1}), scene.cycles, split.string(), clock,
      [](const RunProgress& p) { return p.cycle < 140; }, {"r.restart"});
  ASSERT_TRUE(stopped.stopped);
  const std::uint64_t at = stopped.total.cycles;
  EXPECT_GE(at, 140u);
  EXPECT_LT(at, scene.cycles);
  // Frames at 0 and 100 so far; rows every 30 cycles up to the stop.
  EXPECT_EQ(stopped.trajectory_frames, 2u);
  const std::string rows = read(split / "o.csv");
  EXPECT_EQ(std::size_t(std::count(rows.begin(), rows.end(), '\n')), 1 + at / 30 + 1);
  const Checkpoint c = read_checkpoint((split / "r.restart").string());
  EXPECT_EQ(c.cycle, at);
  EXPECT_EQ(c.scene, "run.toml");
  Checkpointing go_on{"r.restart", 0, &c};
  const EndResult rest = run_to_end(scene, make_backend("cpu", {1}), scene.cycles, split.string(),
                                    clock, {}, go_on);
  EXPECT_FALSE(rest.stopped);
  EXPECT_EQ(at + rest.total.cycles, scene.cycles);
  EXPECT_EQ(read(split / "t.xyz"), read(whole / "t.xyz"));
  EXPECT_EQ(read(split / "o.csv"), read(whole / "o.csv"));
  // A restart file of another scene, or past the end, is refused by name.
  Checkpoint other = c;
  other.springs += 1;
  EXPECT_THROW(run_to_end(scene, make_backend("cpu", {1}), scene.cycles, split.string(), clock, {},
                          {"", 0, &other}),
               ParameterError);
  EXPECT_THROW(
      run_to_end(scene, make_backend("cpu", {1}), at - 1, split.string(), clock, {}, {"", 0, &c}),
      ParameterError);
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(split);
}

// With periodic restart files the outputs under their names are whole at each one; the last
// one (here at the end of a run to cycle 120, whose extra end-of-run row it leaves out) goes on
// to the bytes of one whole run. (A SIGKILL between two is checked by hand: docs/scenes.md.)
TEST(RunToEnd, PeriodicRestartFilesGoOnToTheWholeRunsBytes) {
  const Scene scene = parse_scene(scene_text, "run.toml");
  const auto whole = std::filesystem::temp_directory_path() / "tsg_run_to_end_whole2";
  const auto killed = std::filesystem::temp_directory_path() / "tsg_run_to_end_killed";
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(killed);
  const FrameClock clock(1);
  run_to_end(scene, make_backend("cpu", {1}), scene.cycles, whole.string(), clock, {});
  run_to_end(scene, make_backend("cpu", {1}), 120, killed.string(), clock, {}, {"r.restart", 60});
  const Checkpoint c = read_checkpoint((killed / "r.restart").string());
  EXPECT_EQ(c.cycle, 120u);
  run_to_end(scene, make_backend("cpu", {1}), scene.cycles, killed.string(), clock, {},
             {"r.restart", 60, &c});
  EXPECT_EQ(read(killed / "t.xyz"), read(whole / "t.xyz"));
  EXPECT_EQ(read(killed / "o.csv"), read(whole / "o.csv"));
  std::filesystem::remove_all(whole);
  std::filesystem::remove_all(killed);
}

}  // namespace
}  // namespace tsg::test

// The headless run of `tsg run`: trajectory frames and observable rows land on their cycles
// (and the last), the totals add up, and a run stopped by its caller writes nothing. Its clock
// only sizes the chunks: a clock that stands still or leaps gives the same outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "backends/registry.h"
#include "session/run_to_end.h"

namespace tsg::test {
namespace {

const char* scene_text = R"(
[environment]
drag = 0.05
temperature = 1e-4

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
  // Rows at 0, 30, ..., 240 and 250, the same under both clocks (the noise is keyed by cycle).
  EXPECT_EQ(std::count(csv[0].begin(), csv[0].end(), '\n'), 1 + 9 + 1);
  EXPECT_NE(csv[0].find("\n240,"), std::string::npos);
  EXPECT_NE(csv[0].find("\n250,"), std::string::npos);
  EXPECT_EQ(csv[0], csv[1]);
  std::filesystem::remove_all(dir);
}

TEST(RunToEnd, AStoppedRunWritesNothing) {
  const Scene scene = parse_scene(scene_text, "run.toml");
  const auto dir = std::filesystem::temp_directory_path() / "tsg_run_to_end_stopped";
  std::filesystem::remove_all(dir);
  const FrameClock clock(1);
  EXPECT_THROW(run_to_end(scene, make_backend("cpu", {1}), scene.cycles, dir.string(), clock,
                          [](const RunProgress& p) { return p.cycle < 60; }),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "t.xyz"));
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tsg::test

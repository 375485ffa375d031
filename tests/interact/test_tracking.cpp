// Hand recordings: write and read back, replay with interpolation, tracking lost freezes the
// hand and says so, malformed recordings name their line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "core/error.h"
#include "interact/tracking.h"

namespace tsg::test {
namespace {

std::filesystem::path temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tsg_track_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

HandSkeleton at(double x) {
  HandSkeleton s{};
  for (std::size_t j = 0; j < hand_joint_count; ++j) {
    s[j].position = {x, 0.01 * double(j), 0};
    s[j].radius = 0.008;
  }
  return s;
}

TEST(Tracking, RecordingRoundTripsAndReplaysWithInterpolation) {
  const std::vector<RecordedFrame> frames = {{0.0, Hand::right, true, at(0.0)},
                                             {0.1, Hand::right, true, at(0.1)},
                                             {0.2, Hand::right, false, at(9.9)},
                                             {0.3, Hand::right, true, at(0.3)}};
  const auto file = temp("push.txt").string();
  write_recording(file, frames);
  const std::vector<RecordedFrame> back = read_recording(file);
  ASSERT_EQ(back.size(), frames.size());
  EXPECT_EQ(back[2].tracked, false);
  EXPECT_DOUBLE_EQ(back[1].skeleton[index_tip].position.y, 0.01 * double(index_tip));
  ReplaySource replay(back);
  const TrackedHand mid = replay.sample(Hand::right, 0.05);
  EXPECT_TRUE(mid.tracked);
  EXPECT_NEAR(mid.skeleton[palm].position.x, 0.05, 1e-12);  // halfway between the frames
  const TrackedHand lost = replay.sample(Hand::right, 0.25);
  EXPECT_FALSE(lost.tracked);
  EXPECT_NEAR(lost.skeleton[palm].position.x, 0.1, 1e-12);  // frozen at the last pose seen
  EXPECT_TRUE(replay.sample(Hand::right, 0.3).tracked);     // and back
  EXPECT_FALSE(replay.sample(Hand::left, 0.1).tracked);     // no left hand in this recording
}

TEST(Tracking, MalformedRecordingsNameTheirLine) {
  const std::string header = "tsg-hands 1\n";
  std::string joints;
  for (int j = 0; j < 26; ++j) joints += "0 0 0 0 0 0 1 0.01\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"nohead.txt", "frame 0 right tracked\n" + joints},
      {"hand.txt", header + "frame 0 middle tracked\n" + joints},
      {"short.txt", header + "frame 0 right tracked\n0 0 0 0 0 0 1 0.01\n"},
      {"letters.txt",
       header + "frame 0 right tracked\n" + std::string("0 0 x 0 0 0 1 0.01\n") + joints},
      {"backwards.txt",
       header + "frame 1 right tracked\n" + joints + "frame 0.5 right tracked\n" + joints},
      {"empty.txt", header},
      {"extra.txt", header + "frame 0 right tracked extra\n" + joints},
      {"zero_q.txt",
       header + "frame 0 right tracked\n" + std::string("0 0 0 0 0 0 0 0.01\n") + joints}};
  for (const auto& [name, text] : cases) {
    const auto file = temp(name);
    std::ofstream(file) << text;
    try {
      read_recording(file.string());
      ADD_FAILURE() << name << " was accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + ":"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_recording("/nonexistent/hands.txt"), ParameterError);
}

// A shipped recording with one byte changed, deleted or duplicated, 400 times: each mutant
// reads or gives one ParameterError naming file and line; nothing else escapes (issue 19).
TEST(Tracking, MutatedRecordingsReadOrNameTheirLine) {
  std::ifstream in(std::string(TSG_EXAMPLES_DIR) + "/recordings/hand_pinch.hands");
  const std::string original{std::istreambuf_iterator<char>(in), {}};
  ASSERT_GT(original.size(), 1000u);
  const std::string bytes = "0123456789.-+e x\n#nanifrtlk";
  std::mt19937 rng(19);
  int refused = 0;
  const auto file = temp("mutant.hands");
  for (int k = 0; k < 400; ++k) {
    std::string m = original;
    const std::size_t at = rng() % m.size();
    switch (k % 3) {
      case 0: m[at] = bytes[rng() % bytes.size()]; break;
      case 1: m.erase(at, 1 + rng() % 8); break;
      case 2: m.insert(at, m.substr(at, 1 + rng() % 40)); break;
    }
    std::ofstream(file) << m;
    try {
      read_recording(file.string());
    } catch (const ParameterError& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ":", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(refused, 100);
}

}  // namespace
}  // namespace tsg::test

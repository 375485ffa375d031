// `tsg vr` end to end through Debian's OpenXR loader: the loader finds our test runtime
// (tests/xr/runtime, a shared library behind XR_RUNTIME_JSON) that plays a headset with OpenGL
// swapchains, scripted session states and hands from our recordings, and logs what the program
// submits. Under Xvfb (./tsg test starts one); skipped without a display.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "view/image.h"

namespace tsg::test {
namespace {

namespace fs = std::filesystem;

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

struct VrRun {
  int status = -1;
  std::string output;            // stdout and stderr
  nlohmann::json report;         // --json
  std::vector<std::string> log;  // the runtime's log, a line per event
  // The log's lines that start with `word`, split at spaces.
  std::vector<std::vector<std::string>> lines(const std::string& word) const {
    std::vector<std::vector<std::string>> out;
    for (const std::string& l : log) {
      std::istringstream in(l);
      std::vector<std::string> w;
      for (std::string s; in >> s;) w.push_back(s);
      if (!w.empty() && w[0] == word) out.push_back(w);
    }
    return out;
  }
};

// Runs `tsg vr SCENE ARGS` against the test runtime with `script`.
VrRun run_vr(const std::string& scene, const std::string& args, const std::string& script,
             const std::string& runtime_json = TSG_XR_TEST_RUNTIME_JSON) {
  const fs::path dir = fs::temp_directory_path() /
                       ("tsg_vr_" + std::to_string(::getpid()) + "_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "script.txt") << script;
  const fs::path json = dir / "report.json", log = dir / "runtime.log";
  // Mesa's OpenGL driver leaks when it is unloaded at exit (tests/CMakeLists.txt, OPENGL).
  const std::string command = "LSAN_OPTIONS=detect_leaks=0 XR_RUNTIME_JSON='" + runtime_json +
                              "' TSG_XR_TEST_SCRIPT='" + (dir / "script.txt").string() +
                              "' TSG_XR_TEST_LOG='" + log.string() + "' " + TSG_BINARY + " vr " +
                              TSG_EXAMPLES_DIR + "/" + scene + " " + args + " --json " +
                              json.string() + " 2>&1";
  VrRun r;
  FILE* p = popen(command.c_str(), "r");
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (std::ifstream in{json}) r.report = nlohmann::json::parse(in, nullptr, false);
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) r.log.push_back(line);
  fs::remove_all(dir);
  return r;
}

const std::string recordings = std::string(TSG_EXAMPLES_DIR) + "/recordings/";
// The hands table's tracking origin sits at xr/room.h's table point (0, 1.3, -0.6).
const std::string at_table = " offset 0 1.3 -0.6\n";

#define REQUIRE_DISPLAY() \
  if (!have_display()) GTEST_SKIP() << "no display (DISPLAY unset); ./tsg test starts Xvfb"

TEST(VrRuntime, EveryFrameIsSubmittedWithBothEyesDrawnAndDepth) {
  REQUIRE_DISPLAY();
  const fs::path eyes = fs::temp_directory_path() /
                        ("tsg_vr_eyes_" + std::to_string(::getpid()) + ".png");
  const VrRun r = run_vr("cantilever.toml",
                         "--frames 40 --hands controllers --screenshot " + eyes.string(),
                         "views 200 160\n");
  ASSERT_EQ(r.status, 0) << r.output;
  // The screenshot: both eyes side by side, each with the filament on the background.
  const Image picture = read_png(eyes.string());
  fs::remove(eyes);
  ASSERT_EQ(picture.width, 400);
  ASSERT_EQ(picture.height, 160);
  for (int eye = 0; eye < 2; ++eye) {
    int drawn = 0;
    for (int y = 0; y < 160; ++y)
      for (int x = eye * 200; x < eye * 200 + 200; ++x)
        drawn += picture.pixel(x, y)[0] != picture.pixel(0, 0)[0] ||
                 picture.pixel(x, y)[1] != picture.pixel(0, 0)[1];
    EXPECT_GT(drawn, 100) << "eye " << eye;
  }
  EXPECT_EQ(r.report["frames"], 40);
  EXPECT_EQ(r.report["frames_rendered"], 40);
  EXPECT_EQ(r.report["runtime"].get<std::string>().rfind("tsg test runtime", 0), 0u);
  EXPECT_EQ(r.report["base_space"], "STAGE");
  EXPECT_EQ(r.report["eye_size"], nlohmann::json::array({200, 160}));
  EXPECT_NEAR(r.report["display_rate_hz"].get<double>(), 90, 1e-6);
  EXPECT_GT(r.report["cycles"].get<int>(), 0);
  ASSERT_EQ(r.lines("frame").size(), 40u);
  const auto views = r.lines("projection");
  ASSERT_EQ(views.size(), 80u);  // two per frame
  for (const auto& v : views) {
    // projection FRAME VIEW nonblank FRACTION depth 0|1 width W height H
    ASSERT_GE(v.size(), 7u);
    EXPECT_EQ(v[5], "depth");
    EXPECT_EQ(v[6], "1") << "no depth layer chained";
  }
  // The filament (1 m long, 1.3 m up, 0.6 m ahead: 27 degrees below the eyes) covers part of each
  // eye's image; the last frame's views show it.
  EXPECT_GT(std::stod(views[78][4]), 0.005);
  EXPECT_GT(std::stod(views[79][4]), 0.005);
  EXPECT_TRUE(r.lines("error").empty()) << r.log.size();
}

TEST(VrRuntime, TrackedHandsFollowTheRecordingAndAPinchGrabsTheFilament) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("hands_pinch.toml", "--frames 300 --scale hands",
                         "hands " + recordings + "hand_pinch.hands" + at_table);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.report["hands"], "openxr hand tracking");
  // The right hand's pinch point reached the filament's free end (within the grab radius of 2
  // diameters) only if its particles followed the recording into the room and back.
  EXPECT_GT(r.report["held"][1].get<int>(), 0) << r.output;
  EXPECT_EQ(r.report["held"][0], 0);  // the left hand is not in the recording: parked
  EXPECT_NE(r.output.find("right hand: pinch holds"), std::string::npos) << r.output;
  EXPECT_GT(r.report["hands_latency_ms"]["count"].get<int>(), 0);
  // The same recording 40 cm further and lower in the room pinches the air.
  const VrRun away = run_vr("hands_pinch.toml", "--frames 300 --scale hands",
                            "hands " + recordings + "hand_pinch.hands offset 0 1.0 -0.3\n");
  ASSERT_EQ(away.status, 0) << away.output;
  EXPECT_EQ(away.report["held"][1], 0) << away.output;
}

TEST(VrRuntime, TouchingTheFilamentVibratesTheController) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("hands_push.toml", "--frames 200 --scale hands",
                         "hands " + recordings + "hand_push.hands" + at_table);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_GT(r.report["vibrations"].get<int>(), 0) << r.output;
  const auto haptics = r.lines("haptic");
  ASSERT_FALSE(haptics.empty());
  // haptic FRAME PATH amplitude A frequency HZ duration_ns D: the right hand's, within 0..1,
  // one display period long.
  EXPECT_EQ(haptics[0][2], "/user/hand/right/output/haptic");
  const double amplitude = std::stod(haptics[0][4]);
  EXPECT_GT(amplitude, 0);
  EXPECT_LE(amplitude, 1);
  EXPECT_NEAR(std::stod(haptics[0][8]), 1e9 / 90, 1e9 / 90 * 1e-3);
  EXPECT_GT(r.report["haptic_latency_ms"]["count"].get<int>(), 0);
}

TEST(VrRuntime, ATriggerGrabsThroughTheControllersPointerHand) {
  REQUIRE_DISPLAY();
  // No hand tracking: the right controller's aim points at the pinch filament's free end
  // (scene (0, 0, 1) with the hands mapping: room (0, 1.3, -0.59)); its trigger goes down at
  // frame 30. The pointer hand's index tip is 3 cm ahead of the aim pose along -z.
  const VrRun r = run_vr("hands_pinch.toml", "--frames 60 --scale hands",
                         "hand_tracking off\n"
                         "pose 0 /user/hand/right/input/aim/pose 0 1.3 -0.56 0 0 0 1\n"
                         "input 30 /user/hand/right/input/select/click 1\n");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.report["hands"], "controllers (pointer hands)");
  EXPECT_NE(r.output.find("no XR_EXT_hand_tracking"), std::string::npos);
  EXPECT_GT(r.report["held"][1].get<int>(), 0) << r.output;
}

TEST(VrRuntime, TheRightRayClicksThePanelInItsQuadLayer) {
  REQUIRE_DISPLAY();
  // Without a left controller the panel stands at (-0.45, 1.4, -0.5), turned 0.6 rad about the
  // vertical (xr/vr_panel.h). Its pause checkbox's label is at pixel (60, 63) of the 360 x 580
  // texture (ImGui's default style: the window at (10, 10), a 19 px title bar, 8 px padding, a
  // line of text, then the checkbox), i.e. room (-0.5160, 1.5513, -0.4548); the right aim pose
  // looks at it from 0.4 m in front of the panel, and its trigger clicks from frame 20 to 30.
  const std::string aim =
      "/user/hand/right/input/aim/pose -0.29017 1.551333 -0.124695 0 0.29552 0 0.955336\n";
  const VrRun r = run_vr("cantilever.toml", "--frames 60 --hands controllers",
                         "pose 0 " + aim +
                             "input 20 /user/hand/right/input/select/click 1\n"
                             "input 30 /user/hand/right/input/select/click 0\n");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.report["paused"], true) << r.output;
  const auto quads = r.lines("quad");
  ASSERT_FALSE(quads.empty());
  // quad FRAME width_m W height_m H: the panel's 0.24 m x 0.387 m.
  EXPECT_NEAR(std::stod(quads.back()[3]), 0.24, 1e-6);
  EXPECT_NEAR(std::stod(quads.back()[5]), 0.24 * 580 / 360, 1e-6);
  // Not pointing at the panel: the same trigger pinches the pointer hand, nothing is paused.
  const VrRun away = run_vr("cantilever.toml", "--frames 60 --hands controllers",
                            "input 20 /user/hand/right/input/select/click 1\n"
                            "input 30 /user/hand/right/input/select/click 0\n");
  ASSERT_EQ(away.status, 0) << away.output;
  EXPECT_EQ(away.report["paused"], false);
}

TEST(VrRuntime, ALostSessionIsRecreatedAndTheSimulationGoesOn) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("cantilever.toml", "--frames 60 --hands controllers", "loss_pending 20\n");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.report["sessions"], 2);
  EXPECT_EQ(r.report["sessions_lost"], 1);
  EXPECT_EQ(r.report["frames"], 60);
  EXPECT_EQ(r.lines("instance").size(), 2u);
  EXPECT_NE(r.output.find("the OpenXR session is back"), std::string::npos) << r.output;
}

TEST(VrRuntime, TheRuntimesExitEndsTheSessionAndTheProgram) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("cantilever.toml", "--hands controllers", "exit 15\n");
  ASSERT_EQ(r.status, 0) << r.output;
  const int frames = r.report["frames"].get<int>();
  EXPECT_GE(frames, 15);
  EXPECT_LE(frames, 17);  // the stopping state arrives with the next frame's events
  EXPECT_EQ(r.lines("session_ended").size(), 1u);
}

TEST(VrRuntime, HiddenFramesSubmitNoLayers) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("cantilever.toml", "--frames 40 --hands controllers",
                         "hide 10 12\ndepth off\n");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.report["frames_not_rendered"], 12);
  EXPECT_EQ(r.report["frames_rendered"], 28);
  int empty = 0;
  for (const auto& f : r.lines("frame")) empty += f.size() >= 4 && f[3] == "0";
  EXPECT_EQ(empty, 12);
  for (const auto& v : r.lines("projection")) EXPECT_EQ(v[6], "0");  // depth off: colour only
  EXPECT_NE(r.output.find("takes no depth"), std::string::npos);
}

TEST(VrRuntime, NoHeadsetYetIsWaitedFor) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("cantilever.toml", "--frames 5 --hands controllers", "no_hmd 2\n");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sees no headset"), std::string::npos) << r.output;
  EXPECT_EQ(r.report["frames"], 5);
}

TEST(VrRuntime, NoRuntimeSaysWhereTheLoaderLooked) {
  REQUIRE_DISPLAY();
  const VrRun r = run_vr("cantilever.toml", "--frames 5", "", "/nonexistent/runtime.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no OpenXR runtime"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("XR_RUNTIME_JSON is '/nonexistent/runtime.json'"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace tsg::test

// The script of the OpenXR test runtime (runtime.cpp): what the pretend headset, controllers and
// hands do, and which errors the runtime plays, read from the file that TSG_XR_TEST_SCRIPT names.
// One directive a line, '#' starts a comment; the directives and their defaults are those of
// the Script fields below (tests/xr/runtime/README.md lists them with their syntax). A bad line
// is recorded in `errors` as "FILE:LINE: message" and the rest is still read.
#pragma once

#include <openxr/openxr.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tsg::xr_runtime {

constexpr int hand_joint_count = XR_HAND_JOINT_COUNT_EXT;
enum Hand { left_hand = 0, right_hand = 1 };

// One frame of a hand recording (docs/haptics.md, "Hand recordings"), in the room: the
// script's offset is added to the positions.
struct HandFrame {
  int64_t time_ns = 0;  // since the session's first predicted display time
  bool tracked = false;
  std::array<XrPosef, hand_joint_count> joints{};
  std::array<float, hand_joint_count> radii{};
};

struct InputChange {  // `input FRAME PATH VALUE`
  int64_t frame = 0;
  std::string path;
  float value = 0.0f;
};

struct PoseChange {  // `pose FRAME PATH X Y Z QX QY QZ QW`
  int64_t frame = 0;
  std::string path;
  XrPosef pose{};
};

// A state change keyed by a session's frame count. It happens once per process (in the first
// session that reaches the frame), as do captures, so that a recovered session runs normally.
struct FrameEvent {
  enum Kind { loss_pending, exit, hide } kind = exit;
  int64_t frame = 0;
  int64_t count = 0;  // hide: frames hidden
  bool done = false;
};

struct Capture {  // `capture F FILE`
  int64_t frame = 0;
  std::string file;
  bool done = false;
};

struct Script {
  uint32_t view_width = 256, view_height = 256;
  XrFovf fov{-0.8f, 0.8f, 0.8f, -0.8f};
  float ipd = 0.064f;
  XrVector3f head{0.0f, 1.6f, 0.0f};
  double display_rate = 90.0;
  bool pace = false, hand_tracking = true, depth = true, stage = true;
  std::string profile = "/interaction_profiles/khr/simple_controller";
  std::array<std::vector<HandFrame>, 2> hands;  // per Hand, by time
  std::array<std::array<bool, hand_joint_count>, 2> invalid_joints{};
  std::vector<InputChange> inputs;
  std::vector<PoseChange> poses;
  int64_t unavailable = 0, no_hmd = 0;
  std::vector<FrameEvent> events;
  std::vector<Capture> captures;
  std::vector<std::string> errors;

  // The value of an input at a session's frame: the last `input` for it at or before the frame
  // (0 when none).
  float input_at(std::string_view path, int64_t frame) const;
  // The pose of a pose input at a frame, or null when the script gives none yet.
  const XrPosef* pose_at(std::string_view path, int64_t frame) const;
  // The last frame of the hand at or before the time, or null before its first.
  const HandFrame* hand_at(Hand hand, int64_t time_ns) const;
};

// Reads the script; an empty file name gives the defaults.
Script read_script(const std::string& file);

// An OpenXR path's form: '/' then components of lower-case letters, digits, '-', '_' and '.',
// not only dots, separated by single '/', no '/' at the end.
bool well_formed_path(std::string_view path);

}  // namespace tsg::xr_runtime

#include "script.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tsg::xr_runtime {
namespace {

std::vector<std::string> words_of(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

bool read_number(const std::string& word, double& out) {
  const char* end = word.data() + word.size();
  auto [p, ec] = std::from_chars(word.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

bool read_count(const std::string& word, int64_t& out) {
  const char* end = word.data() + word.size();
  auto [p, ec] = std::from_chars(word.data(), end, out);
  return ec == std::errc() && p == end && out >= 0;
}

// Reads the numbers words[first..] into out, all of them or fails.
bool read_numbers(const std::vector<std::string>& words, std::size_t first, float* out,
                  std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    double v = 0;
    if (!read_number(words[first + i], v)) return false;
    out[i] = static_cast<float>(v);
  }
  return true;
}

bool unit_quaternion(const XrQuaternionf& q) {
  return std::abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0f) < 1e-3f;
}

// Reads a hand recording into script.hands, with the offset added; returns "" or the error as
// "FILE:LINE: message".
std::string read_hands(const std::string& file, const XrVector3f& offset, Script& script) {
  std::ifstream in(file);
  if (!in) return file + ": cannot read the hand recording";
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& why) { return file + ":" + std::to_string(n) + ": " + why; };
  auto next = [&]() {
    while (std::getline(in, line)) {
      ++n;
      if (!words_of(line).empty()) return true;  // skips comments and blank lines
    }
    return false;
  };
  if (!next() || words_of(line) != std::vector<std::string>{"tsg-hands", "1"})
    return fail("not a hand recording: the first line must be 'tsg-hands 1'");
  double last_time = -INFINITY;
  std::size_t frames = 0;
  while (next()) {
    std::vector<std::string> w = words_of(line);
    double time = 0;
    if (w.size() != 4 || w[0] != "frame" || !read_number(w[1], time))
      return fail("expected 'frame TIME_S left|right tracked|lost'");
    if (w[2] != "left" && w[2] != "right") return fail("hand must be left or right");
    if (w[3] != "tracked" && w[3] != "lost") return fail("state must be tracked or lost");
    if (time < last_time) return fail("time goes backwards");
    last_time = time;
    HandFrame frame;
    frame.time_ns = std::llround(time * 1e9);
    frame.tracked = w[3] == "tracked";
    for (int j = 0; j < hand_joint_count; ++j) {
      if (!next()) return fail("the frame ends after " + std::to_string(j) + " of 26 joints");
      std::vector<std::string> jw = words_of(line);
      float v[8];
      if (jw.size() != 8 || !read_numbers(jw, 0, v, 8))
        return fail("a joint is 8 numbers: x y z qx qy qz qw radius (metres)");
      frame.joints[j].position = {v[0] + offset.x, v[1] + offset.y, v[2] + offset.z};
      frame.joints[j].orientation = {v[3], v[4], v[5], v[6]};
      if (!unit_quaternion(frame.joints[j].orientation))
        return fail("the joint's quaternion is not of unit length");
      frame.radii[j] = v[7];
    }
    script.hands[w[2] == "left" ? left_hand : right_hand].push_back(frame);
    ++frames;
  }
  if (frames == 0) return fail("the recording has no frames");
  return "";
}

bool on_off(const std::string& word, bool& out) {
  if (word != "on" && word != "off") return false;
  out = word == "on";
  return true;
}

// Reads one directive into the script; returns "" or what is wrong with it. Relative files are
// taken from the script's folder.
std::string read_directive(const std::vector<std::string>& w, const std::filesystem::path& folder,
                           Script& s) {
  const std::string& d = w[0];
  const std::size_t args = w.size() - 1;
  auto arguments = [&](std::size_t n, const char* form) {
    return args == n ? std::string() : "expected '" + d + " " + form + "'";
  };
  auto file_of = [&](const std::string& name) {
    std::filesystem::path p(name);
    return (p.is_absolute() ? p : folder / p).string();
  };
  std::string e;
  int64_t frame = 0;
  if (d == "views") {
    if (!(e = arguments(2, "WIDTH HEIGHT")).empty()) return e;
    int64_t width = 0, height = 0;
    if (!read_count(w[1], width) || !read_count(w[2], height) || width < 1 || height < 1 ||
        width > 4096 || height > 4096)
      return "the view's width and height are whole numbers from 1 to 4096";
    s.view_width = static_cast<uint32_t>(width);
    s.view_height = static_cast<uint32_t>(height);
  } else if (d == "fov") {
    if (!(e = arguments(4, "LEFT RIGHT UP DOWN")).empty()) return e;
    float v[4];
    if (!read_numbers(w, 1, v, 4)) return "the field of view is four numbers (radians)";
    if (!(v[0] < v[1] && v[3] < v[2])) return "the field of view needs left < right, down < up";
    s.fov = {v[0], v[1], v[2], v[3]};
  } else if (d == "ipd") {
    if (!(e = arguments(1, "METRES")).empty()) return e;
    if (!read_numbers(w, 1, &s.ipd, 1) || s.ipd < 0) return "the ipd is a distance in metres";
  } else if (d == "head") {
    if (!(e = arguments(3, "X Y Z")).empty()) return e;
    float v[3];
    if (!read_numbers(w, 1, v, 3)) return "the head's position is three numbers (metres)";
    s.head = {v[0], v[1], v[2]};
  } else if (d == "display_rate") {
    if (!(e = arguments(1, "HZ")).empty()) return e;
    if (!read_number(w[1], s.display_rate) || s.display_rate < 1 || s.display_rate > 1000)
      return "the display rate is from 1 to 1000 Hz";
  } else if (d == "pace" || d == "hand_tracking" || d == "depth" || d == "stage") {
    if (!(e = arguments(1, "on|off")).empty()) return e;
    bool& flag = d == "pace"            ? s.pace
                 : d == "hand_tracking" ? s.hand_tracking
                 : d == "depth"         ? s.depth
                                        : s.stage;
    if (!on_off(w[1], flag)) return "expected on or off";
  } else if (d == "profile") {
    if (!(e = arguments(1, "PATH")).empty()) return e;
    if (!well_formed_path(w[1]) || w[1].rfind("/interaction_profiles/", 0) != 0)
      return "not an interaction profile path: '" + w[1] + "'";
    s.profile = w[1];
  } else if (d == "hands") {
    if (!(e = arguments(5, "FILE offset X Y Z")).empty() || w[2] != "offset")
      return "expected 'hands FILE offset X Y Z'";
    float v[3];
    if (!read_numbers(w, 3, v, 3)) return "the offset is three numbers (metres)";
    return read_hands(file_of(w[1]), {v[0], v[1], v[2]}, s);
  } else if (d == "invalid_joint") {
    if (!(e = arguments(2, "left|right JOINT_INDEX")).empty()) return e;
    int64_t joint = 0;
    if (w[1] != "left" && w[1] != "right") return "the hand is left or right";
    if (!read_count(w[2], joint) || joint >= hand_joint_count) return "the joint is 0 to 25";
    s.invalid_joints[w[1] == "left" ? left_hand : right_hand][joint] = true;
  } else if (d == "input") {
    if (!(e = arguments(3, "FRAME PATH VALUE")).empty()) return e;
    InputChange c;
    if (!read_count(w[1], c.frame)) return "the frame is a whole number, 0 or more";
    if (!well_formed_path(w[2])) return "not a path: '" + w[2] + "'";
    if (!read_numbers(w, 3, &c.value, 1)) return "the value is a number";
    c.path = w[2];
    s.inputs.push_back(c);
  } else if (d == "pose") {
    if (!(e = arguments(9, "FRAME PATH X Y Z QX QY QZ QW")).empty()) return e;
    PoseChange c;
    float v[7];
    if (!read_count(w[1], c.frame)) return "the frame is a whole number, 0 or more";
    if (!well_formed_path(w[2])) return "not a path: '" + w[2] + "'";
    if (!read_numbers(w, 3, v, 7)) return "the pose is seven numbers";
    c.path = w[2];
    c.pose = {{v[3], v[4], v[5], v[6]}, {v[0], v[1], v[2]}};
    if (!unit_quaternion(c.pose.orientation)) return "the quaternion is not of unit length";
    s.poses.push_back(c);
  } else if (d == "unavailable" || d == "no_hmd") {
    if (!(e = arguments(1, "N")).empty()) return e;
    if (!read_count(w[1], d == "unavailable" ? s.unavailable : s.no_hmd))
      return "N is a whole number, 0 or more";
  } else if (d == "loss_pending" || d == "exit") {
    if (!(e = arguments(1, "FRAME")).empty()) return e;
    if (!read_count(w[1], frame)) return "the frame is a whole number, 0 or more";
    s.events.push_back({d == "exit" ? FrameEvent::exit : FrameEvent::loss_pending, frame, 0});
  } else if (d == "hide") {
    if (!(e = arguments(2, "FRAME COUNT")).empty()) return e;
    int64_t count = 0;
    if (!read_count(w[1], frame) || !read_count(w[2], count))
      return "the frame and the count are whole numbers, 0 or more";
    s.events.push_back({FrameEvent::hide, frame, count});
  } else if (d == "capture") {
    if (!(e = arguments(2, "FRAME FILE")).empty()) return e;
    if (!read_count(w[1], frame)) return "the frame is a whole number, 0 or more";
    s.captures.push_back({frame, file_of(w[2])});
  } else {
    return "unknown directive '" + d + "'";
  }
  return "";
}

}  // namespace

Script read_script(const std::string& file) {
  Script script;
  if (file.empty()) return script;
  std::ifstream in(file);
  if (!in) {
    script.errors.push_back(file + ":0: cannot read the script");
    return script;
  }
  const std::filesystem::path folder = std::filesystem::path(file).parent_path();
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    std::vector<std::string> words = words_of(line);
    if (words.empty()) continue;
    std::string error = read_directive(words, folder, script);
    if (!error.empty()) script.errors.push_back(file + ":" + std::to_string(n) + ": " + error);
  }
  // Several recordings may give frames of one hand: keep each hand's frames in time order.
  for (auto& frames : script.hands)
    std::stable_sort(frames.begin(), frames.end(),
                     [](const HandFrame& a, const HandFrame& b) { return a.time_ns < b.time_ns; });
  auto by_frame = [](const auto& a, const auto& b) { return a.frame < b.frame; };
  std::stable_sort(script.inputs.begin(), script.inputs.end(), by_frame);
  std::stable_sort(script.poses.begin(), script.poses.end(), by_frame);
  return script;
}

float Script::input_at(std::string_view path, int64_t frame) const {
  float value = 0.0f;
  for (const InputChange& c : inputs)
    if (c.frame <= frame && c.path == path) value = c.value;
  return value;
}

const XrPosef* Script::pose_at(std::string_view path, int64_t frame) const {
  const XrPosef* pose = nullptr;
  for (const PoseChange& c : poses)
    if (c.frame <= frame && c.path == path) pose = &c.pose;
  return pose;
}

const HandFrame* Script::hand_at(Hand hand, int64_t time_ns) const {
  const std::vector<HandFrame>& frames = hands[hand];
  auto after = std::upper_bound(frames.begin(), frames.end(), time_ns,
                                [](int64_t t, const HandFrame& f) { return t < f.time_ns; });
  return after == frames.begin() ? nullptr : &*(after - 1);
}

bool well_formed_path(std::string_view path) {
  if (path.size() < 2 || path.size() >= XR_MAX_PATH_LENGTH || path[0] != '/' || path.back() == '/')
    return false;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = std::min(path.find('/', start), path.size());
    std::string_view component = path.substr(start, end - start);
    if (component.empty() || component.find_first_not_of('.') == std::string_view::npos)
      return false;
    for (char c : component)
      if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.'))
        return false;
    start = end + 1;
  }
  return true;
}

}  // namespace tsg::xr_runtime

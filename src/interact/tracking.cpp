#include "interact/tracking.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"

namespace tsg {

const char* to_string(Hand hand) { return hand == Hand::left ? "left" : "right"; }

std::vector<RecordedFrame> read_recording(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ParameterError(file + ": cannot read the recording (does it exist?)");
  std::vector<RecordedFrame> frames;
  std::string line;
  std::size_t n = 0;
  auto fail = [&](const std::string& why) {
    throw ParameterError(file + ":" + std::to_string(n) + ": " + why);
  };
  auto next = [&]() {
    while (std::getline(in, line)) {
      ++n;
      if (!line.empty() && line[0] != '#') return true;
    }
    return false;
  };
  if (!next() || line.rfind("tsg-hands 1", 0) != 0)
    fail("not a hand recording: the first line must be 'tsg-hands 1'");
  while (next()) {
    std::istringstream f(line);
    std::string word, hand, state;
    RecordedFrame frame;
    if (!(f >> word >> frame.time_s >> hand >> state) || word != "frame")
      fail("expected 'frame TIME_S left|right tracked|lost'");
    std::string rest;
    if (f >> rest) fail("unexpected '" + rest.substr(0, 40) + "' after the frame's state");
    if (hand != "left" && hand != "right") fail("hand must be left or right, got '" + hand + "'");
    if (state != "tracked" && state != "lost")
      fail("state must be tracked or lost, got '" + state + "'");
    if (!frames.empty() && frame.time_s < frames.back().time_s) fail("time goes backwards");
    frame.hand = hand == "left" ? Hand::left : Hand::right;
    frame.tracked = state == "tracked";
    for (std::size_t j = 0; j < hand_joint_count; ++j) {
      if (!next()) fail("the frame ends after " + std::to_string(j) + " of 26 joints");
      std::istringstream jf(line);
      JointPose& p = frame.skeleton[j];
      if (!(jf >> p.position.x >> p.position.y >> p.position.z >> p.orientation[0] >>
            p.orientation[1] >> p.orientation[2] >> p.orientation[3] >> p.radius))
        fail("a joint is 8 numbers: x y z qx qy qz qw radius (metres)");
      std::string extra;
      if (jf >> extra) fail("more than 8 numbers on a joint line");
      const double q2 = p.orientation[0] * p.orientation[0] + p.orientation[1] * p.orientation[1] +
                        p.orientation[2] * p.orientation[2] + p.orientation[3] * p.orientation[3];
      // A tracker's unit quaternions, written with 9 digits: |q| is 1 to far better than 1e-3.
      if (!(std::abs(q2 - 1) < 2e-3))
        fail("a joint's orientation must be a unit quaternion, got |q| = " +
             std::to_string(std::sqrt(q2)));
      if (!(p.radius >= 0)) fail("a joint's radius must be >= 0");
    }
    frames.push_back(frame);
  }
  if (frames.empty()) fail("the recording has no frames");
  return frames;
}

void write_recording(const std::string& file, const std::vector<RecordedFrame>& frames) {
  std::ostringstream out;
  out.precision(9);
  out << "tsg-hands 1\n# frame TIME_S HAND STATE, then 26 joints (OpenXR order): x y z qx qy qz "
         "qw radius, metres\n";
  for (const RecordedFrame& f : frames) {
    out << "frame " << f.time_s << " " << to_string(f.hand) << " "
        << (f.tracked ? "tracked" : "lost") << "\n";
    for (const JointPose& p : f.skeleton)
      out << p.position.x << " " << p.position.y << " " << p.position.z << " " << p.orientation[0]
          << " " << p.orientation[1] << " " << p.orientation[2] << " " << p.orientation[3] << " "
          << p.radius << "\n";
  }
  write_file_atomically(file, out.str());
}

ReplaySource::ReplaySource(std::vector<RecordedFrame> frames) : frames_(std::move(frames)) {}

TrackedHand ReplaySource::sample(Hand hand, double t) {
  const RecordedFrame *before = nullptr, *after = nullptr, *seen = nullptr;
  for (const RecordedFrame& f : frames_) {
    if (f.hand != hand) continue;
    if (f.time_s <= t) {
      before = &f;
      if (f.tracked) seen = &f;
    } else if (!after) {
      after = &f;
    }
  }
  TrackedHand out;
  if (!before)  // not started yet: waiting where the hand will appear
    for (const RecordedFrame& f : frames_)
      if (f.hand == hand && f.tracked) {
        seen = &f;
        break;
      }
  if (seen) out.skeleton = seen->skeleton;  // lost: frozen at the last pose the tracker saw
  out.tracked = before && before->tracked;
  if (out.tracked && after && after->tracked && after->time_s > before->time_s) {
    const double w = (t - before->time_s) / (after->time_s - before->time_s);
    for (std::size_t j = 0; j < hand_joint_count; ++j)
      out.skeleton[j].position = before->skeleton[j].position * (1 - w) +
                                 after->skeleton[j].position * w;
  }
  return out;
}

bool ReplaySource::present(Hand hand) const {
  for (const RecordedFrame& f : frames_)
    if (f.hand == hand && f.tracked) return true;
  return false;
}

double ReplaySource::duration_s() const { return frames_.empty() ? 0 : frames_.back().time_s; }

}  // namespace tsg

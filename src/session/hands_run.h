// A scene touched by tracked hands (SPEC section 5): each frame the hands follow the tracking
// source at the clock's time, grab and let go, the scene advances the frame's cycles, and each
// haptic site's feedback goes to the haptic device. Several users may each bring a source and a
// device (the network server's remote users). Used by the hands replay (`tsg haptics replay`,
// the demo), the viewer, the headset and the server.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "interact/grab.h"
#include "interact/hand_haptics.h"
#include "interact/haptic_device.h"
#include "interact/particle_hand.h"
#include "interact/tracking.h"
#include "session/clock.h"
#include "session/pacer.h"
#include "session/scene_run.h"

namespace tsg {

struct HandFrame {
  bool tracked = false;
  Gesture gesture = Gesture::open;
  std::size_t held = 0;  // particles held by the grab
  std::array<HapticSiteFrame, haptic_site_count> sites{};
};

struct HandsFrame {
  std::uint64_t frame = 0;
  double time_s = 0;     // tracking time at the frame's end
  RunReport run;         // the frame's cycles
  double dropped_s = 0;  // tracking time the simulation skipped (the frame came too late)
  // Per user, left then right (hands[2 u + side]); empty: not in that user's source.
  std::vector<std::optional<HandFrame>> hands;
  std::size_t commands_sent = 0, commands_dropped = 0;
  double latency_s = 0;   // from taking the tracking sample to the last command leaving
  double simulate_s = 0;  // of which advancing the scene
};

// Whose hands: a tracking source (the hands it has), where their feedback goes (null: nowhere)
// and a name its events begin with (empty: none).
struct HandsUser {
  TrackingSource* source = nullptr;
  HapticDevice* device = nullptr;
  std::string name;
};

class HandsRun {
 public:
  // Adds each user's hands to (a copy of) the scene as particle hands, user by user, left before
  // right, and starts it on the backend. Tracking time is the clock's time since now. Throws
  // ParameterError when no source has a hand.
  HandsRun(Scene scene, std::vector<HandsUser> users, std::unique_ptr<Backend> backend,
           const Clock& clock);
  // One user; `device` may be null (no glove).
  HandsRun(Scene scene, TrackingSource& source, std::unique_ptr<Backend> backend,
           HapticDevice* device, const Clock& clock)
      : HandsRun(std::move(scene), {{&source, device, ""}}, std::move(backend), clock) {}
  HandsRun(const HandsRun&) = delete;  // the scene run refers to the scene held here
  HandsRun& operator=(const HandsRun&) = delete;

  // One frame up to the clock's time: the scene's cycles_per_frame cycles per frame period
  // (1 / frame_rate) of clock time since the last frame, at most 4 periods' (Pacer). It is
  // begin_frame(), scene_run().advance(cycles) and end_frame(), which a caller that advances on
  // a thread of its own at its own pace (the viewer) calls separately.
  HandsFrame frame();
  // Samples the tracking at the clock's time, grabs or lets go, and sets the hands moving so
  // that they arrive there after `cycles` cycles (0: they stay where they are).
  void begin_frame(std::uint64_t cycles);
  // After the frame's cycles: each site's feedback, sent to the device.
  HandsFrame end_frame(const RunReport& run);
  bool done() const;  // every user's source has ended
  double time_s() const { return time_s_; }
  SceneRun& scene_run() { return *run_; }
  const Scene& scene() const { return scene_; }
  const std::optional<ParticleHand>& hand(Hand h, std::size_t user = 0) const {
    return hands_[2 * user + std::size_t(h)];
  }
  // What happened that a user should hear about (tracking lost or found, the device gone),
  // each once, with its time; cleared by the caller.
  std::vector<std::string>& events() { return events_; }

 private:
  void begin(double clock_s, std::uint64_t cycles);
  std::string hand_name(std::size_t slot) const;  // "left hand", or "NAME: left hand"

  Scene scene_;
  std::vector<HandsUser> users_;
  std::unique_ptr<SceneRun> run_;
  // Per hand slot 2 u + side:
  std::vector<std::optional<ParticleHand>> hands_;
  std::vector<std::optional<HandHaptics>> haptics_;
  std::vector<Grabber> grabbers_;
  std::vector<bool> tracked_;
  std::vector<std::uint32_t> hand_objects_;
  std::vector<double> b_factor_;  // per node
  std::vector<std::string> events_;
  std::uint64_t frame_ = 0;
  double time_s_ = 0;
  const Clock& clock_;
  double start_s_;      // the clock's time at tracking time 0
  Pacer pacer_;         // of frame()
  HandsFrame pending_;  // begun, not yet ended
  std::chrono::steady_clock::time_point sampled_;
  std::vector<bool> device_lost_reported_;  // per user
};

}  // namespace tsg

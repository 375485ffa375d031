// Everything the viewer does apart from the window and the panel's widgets: the live run, the
// camera, what is shown, mouse and key input (orbit, pan, zoom, grab-and-pull through a trap
// spring), pause / step / reset and trajectory recording. The window (viewer.h), the headless
// renderer (render.h), the headset (xr/vr_run.h) and the tests drive it the same way, one frame
// at a time:
//   begin_frame()  take the batch in flight (the window waits for it; the headset, which never
//                  waits, goes on drawing the last snapshot while it runs), read the state (the
//                  snapshot that is drawn)
//   handle(...)    input; the panel changes the idle simulation here as well
//   end_frame()    start the next batch: cycles_per_frame cycles per 1 / frame_rate of the
//                  clock's time since the last frame (session/pacer.h), then draw the snapshot
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "interact/procedural_hand.h"
#include "io/trajectory.h"
#include "scene/scene.h"
#include "session/clock.h"
#include "session/live_run.h"
#include "session/pacer.h"
#include "view/appearance.h"
#include "view/camera.h"
#include "view/events.h"

namespace tsg {

inline constexpr Rgb grab_colour{1.0f, 0.85f, 0.1f};

struct ViewSettings {
  std::string backend;  // empty: the scene's
  std::uint64_t cycles_per_frame = 10;
  // The frames cycles_per_frame is meant for; 0: the scene's hands frame rate with hands (so
  // that they move as in a replay), else 60.
  double frame_rate_hz = 0;
  // Rather the frame rate than the pace: a frame runs no more cycles than the worker ran in one
  // frame period at its last measured speed (the interactive window; off where frames must be
  // reproducible).
  bool keep_frame_rate = false;
  double trap_stiffness = 0.05;  // of the grab spring, simulation units
  std::string out_dir = ".";     // screenshots and recordings
  // Particle hands (docs/haptics.md): a recording, procedural:push|pinch|sweep, or "mouse" (a
  // stand-in hand under the mouse in hand mode, key h); empty: none. The device their feedback
  // goes to: a serial port, log:FILE, sim, or empty for none.
  std::string hands, haptic_device;
  // Whether begin_frame waits for the batch in flight (the window, headless pictures, tests) or
  // returns at once while it runs (the headset).
  bool wait_for_batch = true;
};

// settings.frame_rate_hz, or what 0 stands for.
double frame_rate_hz(const Scene& scene, const ViewSettings& settings);

class ViewSession {
 public:
  // `clock` paces the simulation and the hands' tracking: the window's wall time, or whole
  // frames (scripted and headless runs, tests).
  // `hands`, when given, drives the particle hands instead of settings.hands (the headset's);
  // `guests` bring their hands too, after those (the network server's remote users).
  ViewSession(const Scene& scene, ViewSettings settings, const Clock& clock,
              std::unique_ptr<TrackingSource> hands = nullptr, std::vector<HandsUser> guests = {});

  // Returns false, changing nothing, when the batch in flight still runs (only without
  // wait_for_batch); handle() and end_frame() then wait for a later frame. A NumericalError of
  // the batch (e.g. constants past the stability limit) is kept in `failure`: the session
  // pauses, shows the last good state and runs nothing until reset.
  bool begin_frame();
  void handle(const InputEvent& event, int width, int height);
  // `most`: at most this many cycles in the next batch (the headset's frame budget).
  void end_frame(std::uint64_t most = UINT64_MAX);

  // The scene that runs: with hands, its hand particles added after the objects.
  const Scene& scene() const { return live_.scene(); }
  // With hands: the last frame's tracking, grabs and feedback per site; hand mode (the mouse
  // moves the stand-in hand, its left button pinches) and where the mouse hand is.
  const std::optional<HandsFrame>& hands_frame() const { return live_.hands_frame(); }
  bool has_mouse_hand() const { return mouse_hand_ != nullptr; }
  bool hand_mode = false;
  std::vector<std::string> hand_events;                    // tracking and grab events, newest last
  Simulation& simulation() { return live_.simulation(); }  // only between begin and end
  ViewSettings& settings() { return settings_; }
  const NodeState& state() const { return state_; }
  std::uint64_t cycle() const { return cycle_; }
  std::uint64_t frame() const { return frame_; }
  double cycles_per_second() const { return cycles_per_second_; }
  double simulation_seconds() const { return simulation_seconds_; }  // worker, all batches
  // The batch begin_frame took: its cycles, wall time and end (steady clock).
  std::uint64_t last_batch_cycles() const { return last_batch_cycles_; }
  double last_batch_seconds() const { return live_.last_batch_seconds(); }
  std::chrono::steady_clock::time_point last_batch_end() const { return live_.last_batch_end(); }
  TrackingSource* hands() { return hands_.get(); }
  // The snapshot as the renderer draws it; the grabbed particle highlighted (a larger sphere in
  // grab_colour around it) with its trap spring, a line to a small sphere at the trap's target.
  DrawList draw_list() const;
  // The grabbed particle and where its trap pulls it to.
  std::optional<std::pair<std::uint32_t, Vec3d>> grabbed() const;

  Camera camera;
  bool structure = false;  // anchors and springs shown
  ColourBy colour = ColourBy::object;
  bool paused = false;
  std::string failure;
  void step() { step_ = true; }  // one batch while paused
  void reset_view();
  void reset_simulation();

  // The object under the last grab or chosen in the panel: index into scene().objects.
  std::optional<std::size_t> selected;
  // Current parameters of each object (tensegrity objects; changed through the panel).
  std::vector<TensegrityParams> params;

  bool recording() const { return recording_ != nullptr; }
  std::string start_recording();  // returns the file it writes
  void stop_recording();          // the file appears now (atomic)
  std::string output_path(const std::string& what, const std::string& extension);

 private:
  struct Grab {
    std::uint32_t node;
    std::size_t trap;
    Vec3d target;
  };
  std::optional<std::uint32_t> pick(double x, double y, int width, int height) const;
  void pull(double x, double y, int width, int height);

  void move_mouse_hand(double x, double y, int width, int height, bool pressed);

  ViewSettings settings_;
  std::unique_ptr<TrackingSource> hands_;
  PointerSource* mouse_hand_;  // hands_, when it is the mouse
  std::unique_ptr<HapticDevice> device_;
  LiveRun live_;
  Pacer pacer_;
  NodeState state_;
  std::uint64_t cycle_ = 0, frame_ = 0, cycles_in_flight_ = 0, last_batch_cycles_ = 0;
  double cycles_per_second_ = 0, simulation_seconds_ = 0;
  bool step_ = false;
  std::optional<Grab> grab_;
  std::optional<MouseButton> dragging_;  // orbit (left) or pan (right) in progress
  double mouse_x_ = 0, mouse_y_ = 0;
  bool hand_pressed_ = false;  // the mouse hand pinches
  std::unique_ptr<Trajectory> recording_;
  int outputs_ = 0;
};

}  // namespace tsg

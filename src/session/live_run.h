// A scene simulated on a worker thread while the caller draws. Each frame the caller waits for
// the batch in flight (finish), reads the state and changes the simulation while it is idle
// (traps, parameters), then starts the next batch (as many cycles as the caller's Pacer gives)
// and draws what it read: drawing and simulating overlap.
#pragma once

#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/backend.h"
#include "session/hands_run.h"
#include "session/scene_run.h"

namespace tsg {

class LiveRun {
 public:
  // It and each reset take a fresh backend from `backend`. With users' hands the scene runs
  // with their particle hands (HandsRun, tracking time from `clock`): each batch is one hands
  // frame, each user's feedback sent to their device.
  LiveRun(const Scene& scene, BackendFactory backend, const Clock& clock,
          std::vector<HandsUser> hands = {});
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  // Starts `cycles` cycles on the worker thread and returns at once; 0 runs none.
  void start(std::uint64_t cycles);
  // Waits for the batch in flight; rethrows what it threw (e.g. NumericalError). Afterwards the
  // simulation is idle until the next start.
  void finish();
  // Whether the batch in flight is done (finish() then returns at once): a caller that must
  // not wait (the headset's frame) draws the last snapshot until it is.
  bool ready();
  // Only between finish() and start().
  Simulation& simulation() { return scene_run().simulation(); }
  // The scene that runs: with hands, the scene and the hands' particles.
  const Scene& scene() const { return hands_ ? hands_->scene() : scene_; }
  // With hands: the last finished frame's tracking, grabs and feedback; and their events.
  const std::optional<HandsFrame>& hands_frame() const { return hands_frame_; }
  HandsRun* hands() { return hands_.get(); }
  // Rebuilds the simulation from the scene (cycle 0, traps and changes gone).
  void reset();

  double last_batch_seconds() const { return batch_seconds_; }  // wall time of the last batch
  // When the last batch ended (steady clock; read after finish()).
  std::chrono::steady_clock::time_point last_batch_end() const { return batch_end_; }

 private:
  void work();
  SceneRun& scene_run() { return hands_ ? hands_->scene_run() : *run_; }

  const Scene& scene_;
  BackendFactory backend_;
  const Clock& clock_;
  std::vector<HandsUser> users_;
  std::unique_ptr<SceneRun> run_;    // without hands
  std::unique_ptr<HandsRun> hands_;  // with
  std::optional<HandsFrame> hands_frame_;
  bool hands_in_flight_ = false;
  RunReport last_report_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint64_t pending_ = 0;
  bool busy_ = false, quit_ = false;
  std::exception_ptr error_;
  double batch_seconds_ = 0;
  std::chrono::steady_clock::time_point batch_end_{};
  std::thread worker_;
};

}  // namespace tsg

// A scene simulated on a worker thread while the caller draws. Each frame the caller waits for
// the batch in flight (finish), reads the state and changes the simulation while it is idle
// (traps, parameters), then starts the next batch of a fixed number of cycles and draws what it
// read: drawing and simulating overlap, and a frame always advances the simulation by the same
// number of cycles.
#pragma once

#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "scene/scene_run.h"

namespace tsg {

class LiveRun {
 public:
  LiveRun(const Scene& scene, std::string backend);  // backend empty: the scene's
  ~LiveRun();
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  // Starts `cycles` cycles on the worker thread and returns at once; 0 runs none.
  void start(std::uint64_t cycles);
  // Waits for the batch in flight; rethrows what it threw (e.g. NumericalError). Afterwards the
  // simulation is idle until the next start.
  void finish();
  // Only between finish() and start().
  Simulation& simulation() { return run_->simulation(); }
  // Rebuilds the simulation from the scene (cycle 0, traps and changes gone).
  void reset();

  double last_batch_seconds() const { return batch_seconds_; }  // wall time of the last batch

 private:
  void work();

  const Scene& scene_;
  std::string backend_;
  std::unique_ptr<SceneRun> run_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::uint64_t pending_ = 0;
  bool busy_ = false, quit_ = false;
  std::exception_ptr error_;
  double batch_seconds_ = 0;
  std::thread worker_;
};

}  // namespace tsg

#include "session/live_run.h"

#include <chrono>
#include <utility>

namespace tsg {

LiveRun::LiveRun(const Scene& scene, BackendFactory backend, const Clock& clock,
                 std::vector<HandsUser> hands)
    : scene_(scene), backend_(std::move(backend)), clock_(clock), users_(std::move(hands)) {
  reset();
  worker_ = std::thread([this] { work(); });
}

LiveRun::~LiveRun() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

void LiveRun::reset() {
  hands_frame_.reset();
  hands_in_flight_ = false;
  if (!users_.empty()) {
    hands_.reset();  // the scene run refers to its scene
    hands_ = std::make_unique<HandsRun>(scene_, users_, backend_(), clock_);
  } else {
    run_ = std::make_unique<SceneRun>(scene_, backend_());
  }
}

void LiveRun::start(std::uint64_t cycles) {
  hands_in_flight_ = hands_ && cycles > 0;
  if (hands_in_flight_) hands_->begin_frame(cycles);
  {
    std::lock_guard lock(mutex_);
    pending_ = cycles;
    busy_ = true;
  }
  wake_.notify_one();
}

void LiveRun::finish() {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return !busy_; });
  const bool hands_ended = std::exchange(hands_in_flight_, false);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  if (hands_ended) hands_frame_ = hands_->end_frame(last_report_);
}

bool LiveRun::ready() {
  std::lock_guard lock(mutex_);
  return !busy_;
}

void LiveRun::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return busy_ || quit_; });
    if (quit_) return;
    const std::uint64_t cycles = pending_;
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    std::exception_ptr error;
    try {
      last_report_ = cycles ? scene_run().advance(cycles) : RunReport{};
    } catch (...) {
      error = std::current_exception();
    }
    const auto t1 = std::chrono::steady_clock::now();
    lock.lock();
    batch_seconds_ = std::chrono::duration<double>(t1 - t0).count();
    batch_end_ = t1;
    error_ = error;
    busy_ = false;
    done_.notify_all();
  }
}

}  // namespace tsg

#include "session/hands_run.h"

#include <chrono>
#include <cstdio>

#include "core/error.h"

namespace tsg {
namespace {

std::string at_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, " at %.2f s", t);
  return buf;
}

// Each node's B-factor: a molecule's particles carry their own, other objects one value.
std::vector<double> node_b_factors(const Scene& scene) {
  std::vector<double> b(scene.system.nodes.size(), 0.0);
  for (const SceneObject& o : scene.objects) {
    const bool own = o.nodes.b_factor.size() == o.nodes.particles.size();
    for (std::size_t i = 0; i < o.nodes.particles.size(); ++i)
      b[o.nodes.particles[i]] = own ? o.nodes.b_factor[i] : o.b_factor;
  }
  return b;
}

}  // namespace

HandsRun::HandsRun(Scene scene, TrackingSource& source, std::unique_ptr<Backend> backend,
                   HapticDevice* device, const Clock& clock)
    : scene_(std::move(scene)),
      source_(source),
      device_(device),
      clock_(clock),
      start_s_(clock.now_s()),
      pacer_(clock, 1 / scene_.hands.frame_rate_hz, scene_.hands.cycles_per_frame) {
  const HandsSetup& setup = scene_.hands;
  for (Hand h : {Hand::left, Hand::right}) {
    if (!source_.present(h)) continue;
    const TrackedHand start = source_.sample(h, 0);
    tracked_[std::size_t(h)] = start.tracked;  // a hand not yet seen is not "lost" at once
    const auto id = std::uint32_t(scene_.objects.size() + hand_objects_.size());
    hands_[std::size_t(h)] = add_particle_hand(scene_.system, h, start.skeleton, setup.hand, id);
    hand_objects_.push_back(id);
  }
  if (hand_objects_.empty())
    throw ParameterError("the tracking source has no tracked hand (is the recording empty?)");
  if (!scene_.loads.empty()) scene_.loads.resize(scene_.system.nodes.size());
  b_factor_ = node_b_factors(scene_);
  run_ = std::make_unique<SceneRun>(scene_, std::move(backend));
  for (Hand h : {Hand::left, Hand::right})
    if (hands_[std::size_t(h)])
      haptics_[std::size_t(h)].emplace(run_->simulation(), *hands_[std::size_t(h)],
                                       h == Hand::left ? setup.parts_left : setup.parts_right,
                                       setup.haptic);
}

bool HandsRun::done() const { return time_s_ >= source_.duration_s(); }

HandsFrame HandsRun::frame() {
  const Tick tick = pacer_.tick();
  begin(tick.time_s, tick.cycles);
  pending_.dropped_s = tick.dropped_s;
  const auto started = std::chrono::steady_clock::now();
  const RunReport run = run_->advance(tick.cycles);
  pending_.simulate_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return end_frame(run);
}

void HandsRun::begin_frame(std::uint64_t cycles) { begin(clock_.now_s(), cycles); }

void HandsRun::begin(double clock_s, std::uint64_t cycles) {
  const HandsSetup& setup = scene_.hands;
  Simulation& sim = run_->simulation();
  pending_ = HandsFrame{};
  pending_.frame = ++frame_;
  time_s_ = clock_s - start_s_;
  pending_.time_s = time_s_;
  sampled_ = std::chrono::steady_clock::now();
  for (Hand h : {Hand::left, Hand::right}) {
    const std::size_t k = std::size_t(h);
    if (!hands_[k]) continue;
    const TrackedHand next = source_.sample(h, time_s_);
    if (next.tracked != tracked_[k])
      events_.push_back(std::string(to_string(h)) + " hand: tracking " +
                        (next.tracked ? "found again" : "lost, the hand is frozen") +
                        at_time(time_s_));
    tracked_[k] = next.tracked;
    const Gesture before = grabbers_[k].gesture();
    grabbers_[k].update(sim, next.skeleton, setup.hand, setup.grab, hand_objects_);
    const Gesture now = grabbers_[k].gesture();
    if (now != before)
      events_.push_back(
          std::string(to_string(h)) + " hand: " + to_string(now) +
          (now == Gesture::open
               ? ", released"
               : " holds " + std::to_string(grabbers_[k].held().size()) + " particles") +
          at_time(time_s_));
    if (cycles) follow(sim, *hands_[k], next.skeleton, setup.hand, cycles);
    pending_.hands[k] = HandFrame{next.tracked, now, grabbers_[k].held().size(), {}};
  }
}

HandsFrame HandsRun::end_frame(const RunReport& run) {
  Simulation& sim = run_->simulation();
  HandsFrame out = pending_;
  out.run = run;
  const std::vector<Vec3d> reactions = sim.fixed_reactions();
  std::optional<NodeState> state;
  const auto get_state = [&]() -> const NodeState& {
    if (!state) state = sim.state();
    return *state;
  };
  for (Hand h : {Hand::left, Hand::right}) {
    const std::size_t k = std::size_t(h);
    if (!hands_[k]) continue;
    out.hands[k]->sites = haptics_[k]->frame(sim, *hands_[k], reactions, get_state, b_factor_,
                                             std::max<std::uint64_t>(run.cycles, 1), time_s_);
    if (!device_) continue;
    for (const HapticSiteFrame& site : out.hands[k]->sites) {
      if (device_->send(site.command, time_s_))
        ++out.commands_sent;
      else
        ++out.commands_dropped;
    }
  }
  out.latency_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sampled_).count();
  if (device_ && device_->lost() && !device_lost_reported_) {
    events_.push_back(device_->lost_reason() + "; the simulation goes on" + at_time(time_s_));
    device_lost_reported_ = true;
  }
  return out;
}

}  // namespace tsg

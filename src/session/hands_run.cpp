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

std::string HandsRun::hand_name(std::size_t k) const {
  const std::string& user = users_[k / 2].name;
  return (user.empty() ? "" : user + ": ") + to_string(Hand(k % 2)) + " hand";
}

HandsRun::HandsRun(Scene scene, std::vector<HandsUser> users, std::unique_ptr<Backend> backend,
                   const Clock& clock)
    : scene_(std::move(scene)),
      users_(std::move(users)),
      hands_(2 * users_.size()),
      haptics_(2 * users_.size()),
      grabbers_(2 * users_.size()),
      tracked_(2 * users_.size(), true),
      clock_(clock),
      start_s_(clock.now_s()),
      pacer_(clock, 1 / scene_.hands.frame_rate_hz, scene_.hands.cycles_per_frame),
      device_lost_reported_(users_.size(), false) {
  const HandsSetup& setup = scene_.hands;
  for (std::size_t u = 0; u < users_.size(); ++u)
    for (Hand h : {Hand::left, Hand::right}) {
      TrackingSource& source = *users_[u].source;
      if (!source.present(h)) continue;
      const TrackedHand start = source.sample(h, 0);
      const std::size_t k = 2 * u + std::size_t(h);
      tracked_[k] = start.tracked;  // a hand not yet seen is not "lost" at once
      const auto id = std::uint32_t(scene_.objects.size() + hand_objects_.size());
      hands_[k] = add_particle_hand(scene_.system, h, start.skeleton, setup.hand, id);
      hand_objects_.push_back(id);
    }
  if (hand_objects_.empty())
    throw ParameterError("the tracking source has no tracked hand (is the recording empty?)");
  if (!scene_.loads.empty()) scene_.loads.resize(scene_.system.nodes.size());
  b_factor_ = node_b_factors(scene_);
  run_ = std::make_unique<SceneRun>(scene_, std::move(backend));
  for (std::size_t k = 0; k < hands_.size(); ++k)
    if (hands_[k])
      haptics_[k].emplace(run_->simulation(), *hands_[k],
                          k % 2 == std::size_t(Hand::left) ? setup.parts_left : setup.parts_right,
                          setup.haptic);
}

bool HandsRun::done() const {
  for (const HandsUser& u : users_)
    if (time_s_ < u.source->duration_s()) return false;
  return true;
}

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
  pending_.hands.resize(hands_.size());
  pending_.frame = ++frame_;
  time_s_ = clock_s - start_s_;
  pending_.time_s = time_s_;
  sampled_ = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < hands_.size(); ++k) {
    if (!hands_[k]) continue;
    const Hand h = Hand(k % 2);
    const TrackedHand next = users_[k / 2].source->sample(h, time_s_);
    const std::string who = hand_name(k);
    if (next.tracked != tracked_[k])
      events_.push_back(who + ": tracking " +
                        (next.tracked ? "found again" : "lost, the hand is frozen") +
                        at_time(time_s_));
    tracked_[k] = next.tracked;
    const Gesture before = grabbers_[k].gesture();
    grabbers_[k].update(sim, next.skeleton, setup.hand, setup.grab, hand_objects_);
    const Gesture now = grabbers_[k].gesture();
    if (now != before)
      events_.push_back(
          who + ": " + to_string(now) +
          (now == Gesture::open
               ? ", released"
               : " holds " + std::to_string(grabbers_[k].held().size()) + " particles") +
          at_time(time_s_));
    if (next.placed)
      place(sim, *hands_[k], next.skeleton, setup.hand);
    else if (cycles)
      follow(sim, *hands_[k], next.skeleton, setup.hand, cycles);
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
  for (std::size_t k = 0; k < hands_.size(); ++k) {
    if (!hands_[k]) continue;
    out.hands[k]->sites = haptics_[k]->frame(sim, *hands_[k], reactions, get_state, b_factor_,
                                             std::max<std::uint64_t>(run.cycles, 1), time_s_);
    HapticDevice* device = users_[k / 2].device;
    if (!device) continue;
    for (const HapticSiteFrame& site : out.hands[k]->sites) {
      if (device->send(site.command, time_s_))
        ++out.commands_sent;
      else
        ++out.commands_dropped;
    }
  }
  out.latency_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sampled_).count();
  for (std::size_t u = 0; u < users_.size(); ++u) {
    HapticDevice* device = users_[u].device;
    if (!device || !device->lost() || device_lost_reported_[u]) continue;
    events_.push_back(device->lost_reason() + "; the simulation goes on" + at_time(time_s_));
    device_lost_reported_[u] = true;
  }
  return out;
}

}  // namespace tsg

#include "session/hands_replay.h"

#include <algorithm>

namespace tsg {

HandsReplay replay_hands(
    const Scene& scene, TrackingSource& source, std::unique_ptr<Backend> backend,
    HapticDevice* device, std::uint64_t max_frames,
    const std::function<void(const HandsFrame&, const std::vector<std::string>&)>& on_frame) {
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun run(scene, source, std::move(backend), device, clock);
  HandsReplay r;
  for (Hand h : {Hand::left, Hand::right})
    if (run.hand(h)) r.hands[std::size_t(h)] = ReplayedHand{run.hand(h)->nodes.size(), {}};
  double latency_sum = 0, simulate_sum = 0;
  while (!run.done() && (max_frames == 0 || r.frames < max_frames)) {
    clock.next();
    const HandsFrame f = run.frame();
    ++r.frames;
    r.cycles += f.run.cycles;
    r.commands_sent += f.commands_sent;
    r.commands_dropped += f.commands_dropped;
    latency_sum += f.latency_s;
    r.latency_max_s = std::max(r.latency_max_s, f.latency_s);
    simulate_sum += f.simulate_s;
    for (std::size_t h = 0; h < 2; ++h)
      if (f.hands[h])
        for (std::size_t s = 0; s < haptic_site_count; ++s) {
          const HapticCommand& c = f.hands[h]->sites[s].command;
          SiteFeedbackPeak& p = r.hands[h]->peak[s];
          p = {std::max(p.frequency, int(c.frequency)), std::max(p.amplitude, int(c.amplitude)),
               std::max(p.pressure, int(c.pressure))};
        }
    if (on_frame) on_frame(f, run.events());
    r.events.insert(r.events.end(), run.events().begin(), run.events().end());
    run.events().clear();
  }
  r.tracking_s = run.time_s();
  if (r.frames) {
    r.latency_mean_s = latency_sum / double(r.frames);
    r.simulate_mean_s = simulate_sum / double(r.frames);
  }
  if (device) device->finish();
  return r;
}

nlohmann::json summary_json(const HandsReplay& r, const Scene& scene, const std::string& scene_file,
                            const std::string& recording, const std::string& backend,
                            const HapticDevice* device) {
  nlohmann::json hands = nlohmann::json::object();
  for (Hand h : {Hand::left, Hand::right}) {
    if (!r.hands[std::size_t(h)]) continue;
    nlohmann::json sites = nlohmann::json::object();
    for (std::size_t s = 0; s < haptic_site_count; ++s) {
      const SiteFeedbackPeak& p = r.hands[std::size_t(h)]->peak[s];
      sites[to_string(HapticSite(s))] = {
          {"frequency", p.frequency}, {"amplitude", p.amplitude}, {"pressure", p.pressure}};
    }
    hands[to_string(h)] = {{"particles", r.hands[std::size_t(h)]->particles},
                           {"peak_feedback", sites}};
  }
  return {{"scene", scene_file},
          {"recording", recording},
          {"backend", backend},
          {"frames", r.frames},
          {"tracking_s", r.tracking_s},
          {"cycles", r.cycles},
          {"frame_rate_hz", scene.hands.frame_rate_hz},
          {"hands", hands},
          {"device", device ? device->name() : "none"},
          {"device_summary", device ? device->summary() : ""},
          {"commands_sent", r.commands_sent},
          {"commands_dropped", r.commands_dropped},
          {"latency_mean_s", r.latency_mean_s},
          {"latency_max_s", r.latency_max_s},
          {"simulate_mean_s", r.simulate_mean_s},
          {"events", r.events}};
}

}  // namespace tsg

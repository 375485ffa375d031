// `tsg serve`: a scene shared by several users over NanoVer's protocol (docs/network.md):
// WebSocket + MessagePack on one port, frames published at a fixed rate, the shared state
// (avatars, interactions) relayed, interactions turned into traps, commands (NanoVer's
// commands/list and playback/*, and ours: tsg/set, tsg/parameters) run between two batches of
// the simulation; the avatars' hands as particle hands, each user's haptic feedback in the shared
// state (haptics.<id>); the browser client served over HTTP from the same port; announced to
// NanoVer's clients on the networks it listens on (net/discovery.h). One thread polls every
// socket; the simulation runs on the viewer's session (its worker) at the scene's pace.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "net/discovery.h"
#include "scene/scene.h"

namespace tsg {

struct ServeOptions {
  std::string backend;  // empty: the scene's
  std::string bind = "127.0.0.1";
  int port = 38801;                         // 0: any free port (the one taken is reported)
  std::string token;                        // required on the WebSocket when not empty (?token=...)
  double rate_hz = 30;                      // frames and state published per second
  std::size_t max_message_bytes = 1 << 20;  // a client's message; more closes that client
  double max_messages_per_s = 200;          // a client's sustained rate (burst: one second's)
  std::size_t max_queued_bytes = 8 << 20;   // replies and state a slow client has not taken
  std::string web_dir;                      // the browser client's files (empty: none served)
  bool paused = false;                      // start paused
  std::uint64_t cycles_per_frame = 0;       // 0: the scene's [hands] pace
  int discovery_port = essd_port;           // NanoVer's discovery (net/discovery.h); 0: none
  std::string name;                         // announced there (empty: "tsg: " + the scene's file)
  std::size_t hands = 2;  // users whose avatar hands become particle hands (net/avatar_hands.h)
};

struct ServeReport {
  int port = 0;
  std::uint64_t clients = 0, refused = 0, frames_published = 0, cycles = 0;
  double seconds = 0;
};

// Whether an address is reachable from this machine only (no token needed there).
bool is_loopback(const std::string& address);

// Runs until `stop` is set (Ctrl-C). `say` gets one line per client event (joined, left,
// refused with the reason). Throws std::runtime_error when the port cannot be bound.
ServeReport serve(const Scene& scene, const ServeOptions& options,
                  const std::function<void(const std::string&)>& say, const std::atomic<bool>& stop,
                  const std::function<void(int port)>& listening = {});

}  // namespace tsg

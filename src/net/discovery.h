// NanoVer's Extremely Simple Service Discovery (ESSD), the server's side: twice a second a JSON
// message, at most 1024 bytes, broadcast over IPv4 UDP to port 54545 of every network the
// server listens on, {"name", "address", "id", "essd_version": "1.0.0", "services": {"ws":
// PORT}}, by which NanoVer's clients (nanover.essd's DiscoveryClient) list the servers near
// them. Only the address and port are told: a server beyond loopback still asks for its token.
#pragma once

#include <string>
#include <vector>

namespace tsg {

inline constexpr int essd_port = 54545;

// Where a server bound to an address announces itself: the address it gives for each network
// and that network's broadcast address.
struct EssdTarget {
  std::string address, broadcast;
};

// For a bind address: loopback → 127.0.0.1 on 127.255.255.255; 0.0.0.0 → every IPv4 network
// that is up and broadcasts, and loopback; any other → the network holding that address (none
// where no interface has it).
std::vector<EssdTarget> essd_targets(const std::string& bind);

// The message announcing a WebSocket server on `ws_port` at `address`.
std::string essd_message(const std::string& name, const std::string& id, const std::string& address,
                         int ws_port);

class EssdAnnouncer {
 public:
  // Announces a server named `name`, bound to `bind`, on `ws_port`, to UDP `port`. Throws
  // std::runtime_error when no UDP socket can be made.
  EssdAnnouncer(std::string name, const std::string& bind, int ws_port, int port = essd_port);
  ~EssdAnnouncer();
  EssdAnnouncer(const EssdAnnouncer&) = delete;
  EssdAnnouncer& operator=(const EssdAnnouncer&) = delete;

  // Sends the announcements. A network that refuses one is skipped (returned once, as a line
  // to tell the user); the server never stops for it.
  std::vector<std::string> announce();
  const std::vector<EssdTarget>& targets() const { return targets_; }
  static constexpr double every_s = 0.5;  // nanover.essd's DiscoveryServer's delay

 private:
  std::string name_, id_;
  int ws_port_, port_, socket_ = -1;
  std::vector<EssdTarget> targets_;
  std::vector<bool> failed_;  // per target: its failure was told
};

}  // namespace tsg

#include "net/discovery.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace tsg {
namespace {

std::string text_of(const sockaddr* a) {
  char buf[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a)->sin_addr, buf, sizeof buf);
  return buf;
}

// A random identity in the form of a version 4 UUID, as nanover.essd's ServiceHub gives itself.
std::string random_id() {
  unsigned char b[16] = {};
  std::ifstream("/dev/urandom", std::ios::binary).read(reinterpret_cast<char*>(b), sizeof b);
  b[6] = (b[6] & 0x0f) | 0x40;
  b[8] = (b[8] & 0x3f) | 0x80;
  std::string id;
  for (int i = 0; i < 16; ++i) {
    if (i == 4 || i == 6 || i == 8 || i == 10) id += '-';
    id += "0123456789abcdef"[b[i] >> 4];
    id += "0123456789abcdef"[b[i] & 15];
  }
  return id;
}

}  // namespace

std::vector<EssdTarget> essd_targets(const std::string& bind) {
  const EssdTarget loopback{"127.0.0.1", "127.255.255.255"};
  if (bind == "127.0.0.1" || bind == "localhost") return {loopback};
  std::vector<EssdTarget> out;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return bind == "0.0.0.0" ? std::vector{loopback} : out;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET || !(i->ifa_flags & IFF_UP) ||
        !(i->ifa_flags & IFF_BROADCAST) || !i->ifa_broadaddr)
      continue;
    const std::string address = text_of(i->ifa_addr);
    if (bind == "0.0.0.0" || bind == address) out.push_back({address, text_of(i->ifa_broadaddr)});
  }
  ::freeifaddrs(list);
  if (bind == "0.0.0.0") out.push_back(loopback);
  return out;
}

std::string essd_message(const std::string& name, const std::string& id, const std::string& address,
                         int ws_port) {
  nlohmann::json m = {{"name", name},
                      {"address", address},
                      {"id", id},
                      {"essd_version", "1.0.0"},
                      {"services", {{"ws", ws_port}}}};
  std::string text = m.dump();
  if (text.size() > 1024) {  // nanover.essd's MAXIMUM_MESSAGE_SIZE: a long name is shortened
    m["name"] = name.substr(0, name.size() - std::min(name.size(), text.size() - 1024));
    text = m.dump();
  }
  return text;
}

EssdAnnouncer::EssdAnnouncer(std::string name, const std::string& bind, int ws_port, int port)
    : name_(std::move(name)),
      id_(random_id()),
      ws_port_(ws_port),
      port_(port),
      targets_(essd_targets(bind)),
      failed_(targets_.size(), false) {
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (socket_ < 0)
    throw std::runtime_error(std::string("discovery: no UDP socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(socket_, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
}

EssdAnnouncer::~EssdAnnouncer() {
  if (socket_ >= 0) ::close(socket_);
}

std::vector<std::string> EssdAnnouncer::announce() {
  std::vector<std::string> told;
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const std::string message = essd_message(name_, id_, targets_[k].address, ws_port_);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(std::uint16_t(port_));
    ::inet_pton(AF_INET, targets_[k].broadcast.c_str(), &to.sin_addr);
    const ssize_t sent = ::sendto(socket_, message.data(), message.size(), MSG_DONTWAIT,
                                  reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (sent < 0 && !failed_[k]) {
      failed_[k] = true;
      told.push_back("discovery: cannot announce on " + targets_[k].broadcast + ":" +
                     std::to_string(port_) + ": " + std::strerror(errno) + " (skipped)");
    }
  }
  return told;
}

}  // namespace tsg

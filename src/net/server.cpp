#include "net/server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "core/error.h"
#include "io/parameter_json.h"
#include "lab/lab_jobs.h"
#include "measure/calibrate.h"
#include "net/avatar_hands.h"
#include "net/nanover.h"
#include "net/websocket.h"
#include "session/clock.h"
#include "session/live_parameters.h"
#include "session/scene_run.h"
#include "view/view_session.h"

namespace tsg {
namespace {

using Steady = std::chrono::steady_clock;
using msgpack::Value;

double seconds_since(Steady::time_point t0) {
  return std::chrono::duration<double>(Steady::now() - t0).count();
}

struct Client {
  int fd = -1;
  std::uint64_t id = 0;
  std::string peer;
  bool websocket = false, closing = false;
  std::string http_in;
  std::unique_ptr<ws::FrameReader> reader;
  std::deque<std::vector<std::uint8_t>> queue;  // framed messages in order (state, replies)
  std::size_t queued_bytes = 0;
  std::vector<std::uint8_t> frame;  // the latest frame not yet sent: replaced, never queued
  std::vector<std::uint8_t> writing;
  std::size_t written = 0;
  bool needs_full_frame = true, frame_is_full = false;  // the slot holds a full frame
  std::string user;                                     // from its first avatar.<id>
  std::set<std::string> keys;                           // shared-state keys it set
  double tokens = 0;                                    // of the message rate limit
  Steady::time_point refilled = Steady::now();
};

// A JSON value (a parameter's) as MessagePack, and back.
Value from_json(const nlohmann::json& j) {
  if (j.is_null()) return nullptr;
  if (j.is_boolean()) return j.get<bool>();
  if (j.is_number_integer()) return j.get<std::int64_t>();
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) return j.get<std::string>();
  if (j.is_array()) {
    msgpack::Array a;
    for (const auto& e : j) a.push_back(from_json(e));
    return a;
  }
  msgpack::Map m;
  for (const auto& [k, e] : j.items()) m.emplace_back(k, from_json(e));
  return m;
}

// Sets the field `key` of `s` from a MessagePack value, through its parameter table.
template <class S>
void set_field(S& s, const std::string& key, const Value& value) {
  const Field<S>* f = parameters<S>().find(key);
  if (!f) throw std::invalid_argument("no parameter '" + key + "' in " + parameters<S>().name);
  TSG_MEMBER_ACCESS_BEGIN
  with_member(*f, s, [&](auto& member) {
    using T = std::decay_t<decltype(member)>;
    if constexpr (std::is_same_v<T, double>) {
      member = value.as_double();
    } else if constexpr (std::is_same_v<T, bool>) {
      member = value.as_bool();
    } else if constexpr (std::is_integral_v<T>) {
      const std::int64_t i = value.as_int();
      if (i < 0 && std::is_unsigned_v<T>) throw std::invalid_argument(key + " must be >= 0");
      member = T(i);
    } else if constexpr (std::is_same_v<T, std::string>) {
      member = value.as_string();
    } else if constexpr (std::is_same_v<T, Vec3d>) {
      const msgpack::Array& a = value.as_array();
      if (a.size() != 3) throw std::invalid_argument(key + " takes 3 numbers");
      member = {a[0].as_double(), a[1].as_double(), a[2].as_double()};
    } else {
      throw std::invalid_argument(key + " cannot be set while the simulation runs");
    }
  });
  TSG_MEMBER_ACCESS_END
  check_ranges(s);
}

const char* content_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript";
  if (e == ".css") return "text/css";
  if (e == ".json") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".wasm") return "application/wasm";
  return "application/octet-stream";
}

// Equal without an early exit (a token compared in constant time).
bool same(const std::string& a, const std::string& b) {
  unsigned diff = unsigned(a.size() != b.size());
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i)
    diff |= unsigned(i < a.size() ? a[i] : 0) ^ unsigned(i < b.size() ? b[i] : 0);
  return diff == 0;
}

std::string query_value(const std::string& target, const std::string& name) {
  const auto q = target.find('?');
  if (q == std::string::npos) return "";
  std::istringstream in(target.substr(q + 1));
  for (std::string part; std::getline(in, part, '&');)
    if (part.rfind(name + "=", 0) == 0) return part.substr(name.size() + 1);
  return "";
}

class Server {
 public:
  Server(const Scene& scene, const ServeOptions& o,
         const std::function<void(const std::string&)>& say)
      : scene_(scene),
        o_(o),
        say_(say),
        units_(scene.units),
        scene_pose_(fitted_scene_pose(particle_positions_nm(scene.system, units_))),
        slots_(hand_slots(scene, o.hands,
                          RoomToHands{scene_pose_, units_.nm_per_length, scene.hands.hand})),
        session_(scene, settings(scene, o), clock_, nullptr, hands_users(slots_)),
        topology_(frame_topology(session_.scene().system)) {
    session_.paused = o.paused;
    shared_["scene"] = scene_pose_value(scene_pose_);
  }
  ~Server() {
    for (auto& [fd, c] : clients_) ::close(fd);
    if (listener_ >= 0) ::close(listener_);
  }

  int listen_on() {
    listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listener_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    const int one = 1;
    ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(std::uint16_t(o_.port));
    const std::string host = o_.bind == "localhost" ? "127.0.0.1" : o_.bind;
    if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
      throw std::runtime_error("--bind " + o_.bind + ": not an IPv4 address");
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listener_, 64) != 0)
      throw std::runtime_error("cannot listen on " + o_.bind + ":" + std::to_string(o_.port) +
                               ": " + std::strerror(errno) +
                               (errno == EADDRINUSE ? " (another server? choose --port)" : ""));
    socklen_t len = sizeof a;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
    report_.port = ntohs(a.sin_port);
    return report_.port;
  }

  ServeReport run(const std::atomic<bool>& stop) {
    const Steady::time_point start = Steady::now();
    const double tick_s = 1 / session_.scene().hands.frame_rate_hz;
    const double publish_s = 1 / o_.rate_hz;
    double next_tick = 0, next_publish = 0, next_announce = 0;
    std::unique_ptr<EssdAnnouncer> announcer;
    if (o_.discovery_port > 0) {
      const std::string name = o_.name.empty() ? "tsg: " + scene_.file.filename().string()
                                               : o_.name;
      announcer = std::make_unique<EssdAnnouncer>(name, o_.bind, report_.port, o_.discovery_port);
      for (const EssdTarget& t : announcer->targets())
        say_("discovery: announced as " + t.address + ":" + std::to_string(report_.port) +
             " to UDP " + t.broadcast + ":" + std::to_string(o_.discovery_port));
    } else {
      next_announce = HUGE_VAL;
    }
    while (!stop) {
      const double now = seconds_since(start);
      const double wait = std::max(0.0, std::min({next_tick, next_publish, next_announce}) - now);
      poll_sockets(int(std::ceil(wait * 1000)));
      const double t = seconds_since(start);
      if (t >= next_announce) {
        for (const std::string& line : announcer->announce()) say_(line);
        next_announce = t + EssdAnnouncer::every_s;
      }
      if (t >= next_tick) {
        tick();
        next_tick = std::max(next_tick + tick_s, t);
      }
      if (t >= next_publish) {
        publish();
        next_publish = std::max(next_publish + publish_s, t);
      }
    }
    session_.settings().wait_for_batch = true;
    session_.begin_frame();
    report_.cycles = session_.cycle();
    report_.seconds = seconds_since(start);
    return report_;
  }

 private:
  static ViewSettings settings(const Scene& scene, const ServeOptions& o) {
    ViewSettings s;
    s.backend = o.backend;
    s.cycles_per_frame = o.cycles_per_frame ? o.cycles_per_frame : scene.hands.cycles_per_frame;
    s.frame_rate_hz = scene.hands.frame_rate_hz;
    s.keep_frame_rate = true;  // not faster than the machine: a slow one drops time, not frames
    s.wait_for_batch = false;
    return s;
  }

  // --- remote hands --------------------------------------------------------------------------
  static std::vector<Vec3d> particle_positions_nm(const System& system, const NanoverUnits& u) {
    std::vector<Vec3d> nm;
    for (std::size_t i = 0; i < system.nodes.size(); ++i)
      if (system.nodes.kind[i] == NodeKind::particle)
        nm.push_back(system.nodes.position[i] * u.nm_per_length);
    return nm;
  }

  // `users` users' hands, parked in a row 0.4 m below the scene as it first stands in the room,
  // 0.45 m apart, palms down, fingers along +x.
  static std::vector<std::unique_ptr<AvatarHands>> hand_slots(const Scene& scene, std::size_t users,
                                                              const RoomToHands& map) {
    double bottom = HUGE_VAL, left = HUGE_VAL, right = -HUGE_VAL, front = HUGE_VAL,
           back = -HUGE_VAL;
    for (std::size_t i = 0; i < scene.system.nodes.size(); ++i) {
      const Vec3d r = nm_to_room(map.pose, scene.system.nodes.position[i] * map.nm_per_length);
      bottom = std::min(bottom, r.y), left = std::min(left, r.x), right = std::max(right, r.x);
      front = std::min(front, r.z), back = std::max(back, r.z);
    }
    const Quat fingers_along_x = yaw_rotation(-std::acos(0.0));
    std::vector<std::unique_ptr<AvatarHands>> slots;
    for (std::size_t j = 0; j < users; ++j) {
      const double x = (left + right) / 2 + (double(j) - double(users - 1) / 2) * 0.45;
      const Vec3d park{x, bottom - 0.4, (front + back) / 2};
      slots.push_back(std::make_unique<AvatarHands>(std::array<HandSkeleton, 2>{
          hand_in_room(Hand::left, {park + Vec3d{-0.22, 0, 0}, fingers_along_x}, map),
          hand_in_room(Hand::right, {park, fingers_along_x}, map)}));
    }
    return slots;
  }

  static std::vector<HandsUser> hands_users(
      const std::vector<std::unique_ptr<AvatarHands>>& slots) {
    std::vector<HandsUser> users;
    for (std::size_t j = 0; j < slots.size(); ++j)
      users.push_back({slots[j].get(), nullptr, "hands " + std::to_string(j + 1)});
    return users;
  }

  // A user's first avatar takes a free pair of hands.
  void give_hands(const Client& c) {
    for (const auto& slot : slots_)
      if (slot->user == c.user) return;  // another client of the same user holds them
    for (std::size_t j = 0; j < slots_.size(); ++j) {
      if (!slots_[j]->user.empty()) continue;
      slots_[j]->user = c.user;
      say_("client " + std::to_string(c.id) + " (" + c.user + "): hands " + std::to_string(j + 1) +
           " follow its avatar");
      return;
    }
    if (!slots_.empty())
      say_("client " + std::to_string(c.id) + " (" + c.user + "): no hands free (--hands " +
           std::to_string(slots_.size()) + "), its avatar moves none");
  }

  // Each held pair of hands at its avatar's hands now (before the batch that moves them there).
  void move_hands() {
    const RoomToHands map{scene_pose_, units_.nm_per_length, session_.scene().hands.hand};
    for (const auto& slot : slots_) {
      if (slot->user.empty()) continue;
      const auto avatar = shared_.find("avatar." + slot->user);
      const auto hands = avatar == shared_.end() ? std::array<std::optional<Pose>, 2>{}
                                                 : avatar_hands(avatar->second);
      for (Hand h : {Hand::left, Hand::right}) slot->set(h, hands[std::size_t(h)], map);
    }
  }

  // Each held pair's feedback of the last batch as haptics.<user>, when it changed: per hand
  // and site (thumb, index, middle, ring, little, wrist) the contact force in newtons and the
  // glove's levels (pressure, vibration frequency and amplitude, 0-255; docs/haptics.md).
  void publish_haptics() {
    const auto& frame = session_.hands_frame();
    if (!frame) return;
    for (std::size_t j = 0; j < slots_.size(); ++j) {
      if (slots_[j]->user.empty()) continue;
      msgpack::Array sites;
      for (std::size_t s = 0; s < haptic_site_count; ++s) sites.push_back(to_string(HapticSite(s)));
      msgpack::Map value{{"sites", sites}};
      for (Hand h : {Hand::left, Hand::right}) {
        const auto& hand = frame->hands[2 * j + std::size_t(h)];
        if (!hand) continue;
        msgpack::Array force, pressure, frequency, amplitude;
        for (const HapticSiteFrame& site : hand->sites) {
          force.push_back(session_.scene().units.force_n(site.contact.force));
          pressure.push_back(std::int64_t(site.command.pressure));
          frequency.push_back(std::int64_t(site.command.frequency));
          amplitude.push_back(std::int64_t(site.command.amplitude));
        }
        value.emplace_back(std::string("hand.") + to_string(h),
                           msgpack::Map{{"force_n", force},
                                        {"pressure", pressure},
                                        {"frequency", frequency},
                                        {"amplitude", amplitude}});
      }
      const std::string key = "haptics." + slots_[j]->user;
      const auto it = shared_.find(key);
      if (it != shared_.end() && it->second == Value(value)) continue;
      shared_[key] = value;
      pending_updates_[key] = value;
      pending_removals_.erase(key);
    }
  }

  // --- sockets -------------------------------------------------------------------------------
  void poll_sockets(int timeout_ms) {
    std::vector<pollfd> fds{{listener_, POLLIN, 0}};
    for (auto& [fd, c] : clients_) {
      short events = POLLIN;
      if (!c.writing.empty() || !c.queue.empty() || !c.frame.empty()) events |= POLLOUT;
      fds.push_back({fd, events, 0});
    }
    if (::poll(fds.data(), fds.size(), timeout_ms) < 0) return;  // EINTR: the loop looks again
    if (fds[0].revents & POLLIN) accept_clients();
    for (std::size_t k = 1; k < fds.size(); ++k) {
      const auto it = clients_.find(fds[k].fd);
      if (it == clients_.end()) continue;
      Client& c = it->second;
      try {
        if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) read_from(c);
        if (!c.closing || !c.writing.empty() || !c.queue.empty()) write_to(c);
        if (c.closing && c.writing.empty() && c.queue.empty()) drop(c, "");
      } catch (const std::exception& e) {
        drop(c, e.what());
      }
    }
    for (int fd : dropped_) clients_.erase(fd);
    dropped_.clear();
  }

  void accept_clients() {
    for (;;) {
      sockaddr_in a{};
      socklen_t len = sizeof a;
      const int fd = ::accept4(listener_, reinterpret_cast<sockaddr*>(&a), &len,
                               SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      char ip[INET_ADDRSTRLEN] = {};
      ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
      Client& c = clients_[fd];
      c.fd = fd;
      c.id = ++next_id_;
      c.peer = std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
      c.tokens = o_.max_messages_per_s;
    }
  }

  void drop(Client& c, const std::string& why) {
    if (c.fd < 0) return;
    if (c.websocket) {
      say_("client " + std::to_string(c.id) + " (" + c.peer + ") " +
           (why.empty() ? "left" : "closed: " + why));
      if (!why.empty()) {  // best effort: a close frame saying why (1008: policy violation)
        std::string payload = "\x03\xf0" + why.substr(0, 120);
        const auto f = ws::frame(ws::Opcode::close,
                                 reinterpret_cast<const std::uint8_t*>(payload.data()),
                                 payload.size());
        [[maybe_unused]] const ssize_t n = ::send(c.fd, f.data(), f.size(),
                                                  MSG_NOSIGNAL | MSG_DONTWAIT);
      }
      leave(c);
    } else if (!why.empty()) {
      ++report_.refused;
      say_("connection from " + c.peer + " refused: " + why);
    }
    ::close(c.fd);
    dropped_.push_back(c.fd);
    c.fd = -1;
  }

  void read_from(Client& c) {
    std::uint8_t buf[65536];
    for (;;) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
      if (n == 0) {
        c.closing = true;
        c.queue.clear(), c.frame.clear();
        return;
      }
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) return;
        throw std::runtime_error(std::strerror(errno));
      }
      if (c.closing) continue;
      if (!c.websocket) {
        c.http_in.append(reinterpret_cast<const char*>(buf), std::size_t(n));
        const auto request = ws::read_http_request(c.http_in);
        if (request) open(c, *request);
        continue;
      }
      for (ws::Message& m : c.reader->feed(buf, std::size_t(n))) {
        if (m.opcode == ws::Opcode::ping) {
          send(c, ws::frame(ws::Opcode::pong, m.payload.data(), m.payload.size()));
        } else if (m.opcode == ws::Opcode::close) {
          send(c, ws::frame(ws::Opcode::close, nullptr, 0));
          c.closing = true;
          return;
        } else if (m.opcode == ws::Opcode::binary || m.opcode == ws::Opcode::text) {
          limit_rate(c);
          handle(c, msgpack::decode(m.payload.data(), m.payload.size()));
        }
      }
    }
  }

  void limit_rate(Client& c) {
    const auto now = Steady::now();
    c.tokens = std::min(o_.max_messages_per_s,
                        c.tokens + std::chrono::duration<double>(now - c.refilled).count() *
                                       o_.max_messages_per_s);
    c.refilled = now;
    if ((c.tokens -= 1) < 0)
      throw std::runtime_error("more than " + std::to_string(int(o_.max_messages_per_s)) +
                               " messages a second");
  }

  void respond_http(Client& c, int status, const std::string& reason, const std::string& type,
                    const std::string& body) {
    const std::string r = ws::http_response(status, reason, type, body);
    c.queue.emplace_back(r.begin(), r.end());
    c.closing = true;
  }

  void open(Client& c, const ws::HttpRequest& r) {
    if (!r.wants_websocket()) return serve_file(c, r);
    if (!o_.token.empty()) {
      std::string given = query_value(r.target, "token");
      const std::string auth = r.header("authorization");
      if (given.empty() && auth.rfind("Bearer ", 0) == 0) given = auth.substr(7);
      if (!same(given, o_.token)) {
        ++report_.refused;
        say_("connection from " + c.peer +
             " refused: " + (given.empty() ? "no token" : "a wrong token"));
        respond_http(c, 401, "Unauthorized", "text/plain", "a token is required (?token=...)\n");
        return;
      }
    }
    const std::string hello = ws::handshake_response(r);
    c.queue.emplace_back(hello.begin(), hello.end());
    c.websocket = true;
    c.reader = std::make_unique<ws::FrameReader>(o_.max_message_bytes);
    ++report_.clients;
    say_("client " + std::to_string(c.id) + " (" + c.peer + ") joined");
    // The whole shared state, then the full frame at the next publication.
    msgpack::Map all;
    for (const auto& [k, v] : shared_) all.emplace_back(k, v);
    queue(c, Value(msgpack::Map{
                 {"state", msgpack::Map{{"updates", all}, {"removals", msgpack::Array{}}}}}));
  }

  void serve_file(Client& c, const ws::HttpRequest& r) {
    if (r.method != "GET" || o_.web_dir.empty())
      return respond_http(c, 404, "Not Found", "text/plain",
                          o_.web_dir.empty() ? "no browser client in this build (docs/network.md)\n"
                                             : "not found\n");
    std::string path = r.target.substr(0, r.target.find('?'));
    if (path.empty() || path.back() == '/') path += "index.html";
    const std::filesystem::path file = std::filesystem::path(o_.web_dir) / path.substr(1);
    // Nothing outside the client's folder: no '..', no hidden files.
    const std::string rel = std::filesystem::path(path).lexically_normal().string();
    if (rel.find("..") != std::string::npos || rel.find("/.") != std::string::npos ||
        !std::filesystem::is_regular_file(file))
      return respond_http(c, 404, "Not Found", "text/plain", "not found\n");
    std::ifstream in(file, std::ios::binary);
    const std::string body((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    respond_http(c, 200, "OK", content_type(file), body);
  }

  void send(Client& c, std::vector<std::uint8_t> bytes) {
    c.queued_bytes += bytes.size();
    c.queue.push_back(std::move(bytes));
    if (c.queued_bytes > o_.max_queued_bytes)
      throw std::runtime_error("too slow: more than " + std::to_string(o_.max_queued_bytes >> 20) +
                               " MiB of replies and state not taken");
  }
  void queue(Client& c, const Value& message) {
    const msgpack::Bytes payload = msgpack::encode(message);
    send(c, ws::frame(ws::Opcode::binary, payload.data(), payload.size()));
  }

  void write_to(Client& c) {
    for (;;) {
      if (c.written == c.writing.size()) {
        c.writing.clear(), c.written = 0;
        if (!c.queue.empty()) {
          c.writing = std::move(c.queue.front());
          c.queue.pop_front();
          c.queued_bytes -= std::min(c.queued_bytes, c.writing.size());
        } else if (!c.frame.empty()) {
          c.writing = std::move(c.frame);
          c.frame.clear();
          c.frame_is_full = false;
        } else {
          return;
        }
      }
      const ssize_t n = ::send(c.fd, c.writing.data() + c.written, c.writing.size() - c.written,
                               MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) return;
        throw std::runtime_error(std::strerror(errno));
      }
      c.written += std::size_t(n);
    }
  }

  // --- messages ------------------------------------------------------------------------------
  void handle(Client& c, const Value& message) {
    if (!message.is_map())
      throw std::runtime_error(std::string("a message that is ") + message.type_name() +
                               ", not a map");
    if (const Value* state = message.find("state")) update_state(c, *state);
    if (const Value* command = message.find("command")) {
      // A request, or a list of them (NanoVer's older form).
      if (command->is_array())
        for (const Value& r : command->as_array()) request(c, r);
      else
        request(c, *command);
    }
  }

  void update_state(Client& c, const Value& state) {
    if (const Value* updates = state.find("updates"))
      for (const auto& [key, value] : updates->as_map()) {
        if (key.rfind("interaction.", 0) == 0) {
          interactions_[key] = parse_interaction(value, topology_.nodes.size());
          interactions_[key].owner = c.user.empty() ? interactions_[key].owner : c.user;
        }
        if (key == "scene") scene_pose_ = read_scene_pose(value);
        if (c.user.empty() && key.rfind("avatar.", 0) == 0) {
          c.user = key.substr(7);
          give_hands(c);
        }
        shared_[key] = value;
        pending_updates_[key] = value;
        pending_removals_.erase(key);
        c.keys.insert(key);
      }
    if (const Value* removals = state.find("removals"))
      for (const Value& key : removals->as_array()) remove_key(key.as_string());
  }

  void remove_key(const std::string& key) {
    if (!shared_.erase(key)) return;
    interactions_.erase(key);
    pending_updates_.erase(key);
    pending_removals_.insert(key);
  }

  // A user who leaves takes their avatar, interactions and every key of theirs along.
  void leave(Client& c) {
    std::vector<std::string> gone(c.keys.begin(), c.keys.end());
    if (!c.user.empty())
      for (const auto& [k, v] : shared_)
        if (k.find("." + c.user) != std::string::npos) gone.push_back(k);
    for (const auto& [k, i] : interactions_)
      if (!c.user.empty() && i.owner == c.user) gone.push_back(k);
    for (const std::string& k : gone) remove_key(k);
    for (const auto& slot : slots_)
      if (!c.user.empty() && slot->user == c.user) slot->user.clear(), slot->park();
  }

  void request(Client& c, const Value& command) {
    const Value* r = command.find("request");
    if (!r || !r->is_map()) throw std::runtime_error("a command without a request map");
    if (!r->find("name") || !r->find("name")->is_string())
      throw std::runtime_error("a command request without a name");
    commands_.push_back({c.fd, c.id, *r});
  }

  // --- the simulation ------------------------------------------------------------------------
  void tick() {
    if (!session_.begin_frame()) return;  // the batch still runs
    const NodeState& state = session_.state();
    publish_haptics();
    refresh_traps(state);
    for (const Pending& p : commands_) run_command(p);
    commands_.clear();
    move_hands();
    session_.end_frame();
  }

  void refresh_traps(const NodeState& state) {
    Simulation& sim = session_.simulation();
    // Interactions gone or changed in their particles give their traps back.
    for (auto it = traps_.begin(); it != traps_.end();) {
      const auto i = interactions_.find(it->first);
      if (i == interactions_.end() || i->second.particles.size() != it->second.size()) {
        for (std::size_t h : it->second) sim.remove_trap(h);
        it = traps_.erase(it);
      } else {
        ++it;
      }
    }
    for (const auto& [key, interaction] : interactions_) {
      const std::vector<TrapPull> pulls = interaction_traps(interaction, topology_, state, units_,
                                                            session_.settings().trap_stiffness);
      std::vector<std::size_t>& handles = traps_[key];
      if (handles.empty())
        for (const TrapPull& p : pulls)
          handles.push_back(sim.add_trap(p.node, p.target, p.stiffness));
      else
        for (std::size_t k = 0; k < pulls.size(); ++k)
          sim.set_trap(handles[k], pulls[k].target, pulls[k].stiffness);
    }
  }

  struct Pending {
    int fd;
    std::uint64_t client;
    Value request;
  };

  void run_command(const Pending& p) {
    msgpack::Map reply{{"request", p.request}};
    try {
      reply.emplace_back("response",
                         execute(p.request.find("name")->as_string(), p.request.find("arguments")));
    } catch (const std::exception& e) {
      reply.emplace_back("exception", std::string(e.what()));
    }
    const auto it = clients_.find(p.fd);
    if (it == clients_.end() || it->second.id != p.client || it->second.fd < 0) return;
    try {
      queue(it->second, Value(msgpack::Map{{"command", reply}}));
    } catch (const std::exception& e) {
      drop(it->second, e.what());
    }
  }

  static const Value& argument(const Value* arguments, const char* name) {
    const Value* v = arguments ? arguments->find(name) : nullptr;
    if (!v) throw std::invalid_argument(std::string("argument '") + name + "' is missing");
    return *v;
  }

  Value parameters_now() {
    msgpack::Array objects;
    for (std::size_t k = 0; k < session_.scene().objects.size(); ++k) {
      const SceneObject& o = session_.scene().objects[k];
      msgpack::Array shapes;
      for (const std::string& shape : o.shape_names()) shapes.push_back(shape);
      msgpack::Map entry{
          {"index", std::int64_t(k)}, {"name", o.name}, {"type", o.type}, {"shapes", shapes}};
      if (o.type == "tensegrity" && k < session_.params.size()) {
        msgpack::Map live;
        for (const ObjectParameter& p : live_parameters())
          live.emplace_back(p.name, session_.params[k].*p.field);
        const ObjectPrediction pr = predict(session_.params[k], session_.scene().units);
        live.emplace_back("ei_sim", pr.ei_sim);
        live.emplace_back("ei_n_m2", pr.ei_si);
        live.emplace_back("stable", is_stable(pr, session_.simulation().environment()));
        entry.emplace_back("parameters", live);
      }
      objects.push_back(entry);
    }
    return msgpack::Map{
        {"environment", from_json(parameters_json(session_.simulation().environment()))},
        {"objects", objects},
        {"cycle", std::int64_t(session_.cycle())},
        {"paused", session_.paused}};
  }

  // The first tensegrity object of that name (copies of a placement share it).
  std::size_t tensegrity_index(const std::string& object) const {
    const std::vector<SceneObject>& objects = session_.scene().objects;
    for (std::size_t k = 0; k < objects.size(); ++k)
      if (objects[k].name == object && objects[k].type == "tensegrity" &&
          k < session_.params.size())
        return k;
    throw std::invalid_argument("no tensegrity object is named '" + object +
                                "' (tsg/parameters lists the objects)");
  }

  // The cantilever bend of an object's parameters now, by the static solve (tsg bend --method
  // static): EI and the profile against Eq. 28, at once (the dynamic protocol would hold the
  // server for seconds).
  Value bend_now(const std::string& object) {
    BendJob job;
    job.params = session_.params[tensegrity_index(object)];
    job.units = session_.scene().units;
    job.method = "static";
    return from_json(bend_job(job, []() -> std::unique_ptr<Backend> {
      throw std::logic_error("a static bend runs no backend");
    }));
  }

  // k_ap of every copy of the object set so that its static EI is `ei_n_m2` (tsg calibrate at
  // the object's formation and anchor distance, which a running object keeps; in the thesis's
  // dynamics within its stability limit at the environment's drag).
  Value calibrate_now(const std::string& object, double ei_n_m2) {
    const std::size_t k = tensegrity_index(object);
    const Environment& env = session_.simulation().environment();
    const double target = ei_n_m2 / session_.scene().units.flexural_rigidity_si(1.0);
    CalibrateResult r;
    if (env.overdamped()) {
      r = calibrate_overdamped(session_.params[k], target);
    } else {
      CalibrateRequest q;
      q.ei_sim = target;
      q.start = session_.params[k];
      q.fix_anchor_distance = q.fix_length = true;
      q.drag = env.drag;
      r = calibrate(q);
    }
    for (std::size_t which : set_object_parameter(session_.simulation(), session_.scene(), object,
                                                  "k_ap", r.params.k_ap))
      session_.params[which].k_ap = r.params.k_ap;
    return msgpack::Map{
        {"calibrated",
         msgpack::Map{{"k_ap", r.params.k_ap},
                      {"ei_n_m2", session_.scene().units.flexural_rigidity_si(r.ei_sim)},
                      {"relative_error", r.relative_error}}},
        {"parameters", parameters_now()}};
  }

  Value execute(const std::string& name, const Value* args) {
    if (name == "commands/list") {
      msgpack::Map list;
      msgpack::Array commands;
      for (const char* c : command_names) {
        list.emplace_back(c, msgpack::Map{});
        commands.push_back(msgpack::Map{{"name", c}, {"arguments", msgpack::Map{}}});
      }
      return msgpack::Map{{"list", list}, {"commands", commands}};
    }
    if (name == "playback/play") return session_.paused = false, nullptr;
    if (name == "playback/pause") return session_.paused = true, nullptr;
    if (name == "playback/step") return session_.paused = true, session_.step(), nullptr;
    if (name == "playback/reset" || name == "playback/load") {
      session_.reset_simulation();
      traps_.clear();  // the fresh simulation has none
      for (auto& [fd, c] : clients_) c.needs_full_frame = true;
      return nullptr;
    }
    if (name == "playback/list")
      return msgpack::Map{{"simulations", msgpack::Array{scene_.file.stem().string()}}};
    if (name == "tsg/parameters") return parameters_now();
    if (name == "tsg/shape") {
      set_shape(session_.simulation(), session_.scene(), argument(args, "object").as_string(),
                argument(args, "shape").as_string());
      return nullptr;
    }
    if (name == "tsg/bend") return bend_now(argument(args, "object").as_string());
    if (name == "tsg/calibrate")
      return calibrate_now(argument(args, "object").as_string(),
                           argument(args, "ei_n_m2").as_double());
    if (name == "tsg/set") {
      const std::string table = argument(args, "table").as_string();
      const std::string key = argument(args, "key").as_string();
      const Value& value = argument(args, "value");
      if (table == "environment") {
        Environment env = session_.simulation().environment();
        set_field(env, key, value);
        session_.simulation().set_environment(env);
      } else if (table == "object") {
        const std::vector<std::size_t> which = set_object_parameter(
            session_.simulation(), session_.scene(), argument(args, "object").as_string(), key,
            value.as_double());
        for (const ObjectParameter& p : live_parameters())
          if (key == p.name)
            for (std::size_t k : which) session_.params[k].*p.field = value.as_double();
      } else {
        throw std::invalid_argument("table '" + table + "': environment or object");
      }
      return parameters_now();
    }
    throw std::invalid_argument("no command '" + name + "' (commands/list lists them)");
  }

  static constexpr const char* command_names[] = {
      "commands/list",  "playback/play", "playback/pause", "playback/step",
      "playback/reset", "playback/load", "playback/list",  "tsg/parameters",
      "tsg/set",        "tsg/shape",     "tsg/bend",       "tsg/calibrate"};

  void publish() {
    // State first: what changed since the last publication, to every client.
    if (!pending_updates_.empty() || !pending_removals_.empty()) {
      msgpack::Map updates;
      for (auto& [k, v] : pending_updates_) updates.emplace_back(k, v);
      msgpack::Array removals;
      for (const std::string& k : pending_removals_) removals.push_back(k);
      const msgpack::Bytes payload = msgpack::encode(Value(
          msgpack::Map{{"state", msgpack::Map{{"updates", updates}, {"removals", removals}}}}));
      const auto framed = ws::frame(ws::Opcode::binary, payload.data(), payload.size());
      for (auto& [fd, c] : clients_)
        if (c.websocket && !c.closing) try_send(c, framed);
      pending_updates_.clear();
      pending_removals_.clear();
    }
    // Then the frame: each client's slot holds the latest, whatever it has not taken.
    const NodeState& state = session_.state();
    const std::uint64_t cycle = session_.cycle();
    std::vector<std::uint8_t> full, positions;
    for (auto& [fd, c] : clients_) {
      if (!c.websocket || c.closing) continue;
      if (c.needs_full_frame) {
        if (full.empty()) {
          const msgpack::Bytes p = msgpack::encode(Value(msgpack::Map{
              {"frame", full_frame(session_.scene(), topology_, state, units_, cycle)}}));
          full = ws::frame(ws::Opcode::binary, p.data(), p.size());
        }
        // A pending positions frame would come after the full one and is dropped with it.
        c.frame = full;
        c.frame_is_full = true;
        c.needs_full_frame = false;
      } else {
        if (positions.empty()) {
          const msgpack::Bytes p = msgpack::encode(Value(msgpack::Map{
              {"frame", positions_frame(topology_, state, units_, cycle, frame_index_ + 1)}}));
          positions = ws::frame(ws::Opcode::binary, p.data(), p.size());
        }
        if (!c.frame_is_full) c.frame = positions;  // a full frame not yet taken stays
      }
    }
    ++frame_index_;
    ++report_.frames_published;
  }

  void try_send(Client& c, const std::vector<std::uint8_t>& framed) {
    try {
      send(c, framed);
    } catch (const std::exception& e) {
      drop(c, e.what());
    }
  }

  const Scene& scene_;
  ServeOptions o_;
  std::function<void(const std::string&)> say_;
  SteadyClock clock_;
  NanoverUnits units_;
  ScenePose scene_pose_;  // the shared `scene`: where the simulation stands in the room
  std::vector<std::unique_ptr<AvatarHands>> slots_;  // the users' hands (ViewSession's guests)
  ViewSession session_;
  FrameTopology topology_;
  int listener_ = -1;
  std::map<int, Client> clients_;
  std::vector<int> dropped_;
  std::uint64_t next_id_ = 0, frame_index_ = 0;
  std::map<std::string, Value> shared_, pending_updates_;
  std::set<std::string> pending_removals_;
  std::map<std::string, Interaction> interactions_;
  std::map<std::string, std::vector<std::size_t>> traps_;  // per interaction key
  std::vector<Pending> commands_;
  ServeReport report_;
};

}  // namespace

bool is_loopback(const std::string& address) {
  return address == "127.0.0.1" || address == "localhost" || address == "::1";
}

ServeReport serve(const Scene& scene, const ServeOptions& options,
                  const std::function<void(const std::string&)>& say, const std::atomic<bool>& stop,
                  const std::function<void(int)>& listening) {
  if (!is_loopback(options.bind) && options.token.empty())
    throw ParameterError("--bind " + options.bind +
                         " is reachable from other machines: a token is required (the job makes "
                         "one, or give --token-file)");
  if (!(std::isfinite(options.rate_hz) && options.rate_hz > 0 && options.rate_hz <= 1000))
    throw ParameterError("--rate must be in (0, 1000] Hz");
  Server server(scene, options, say);
  const int port = server.listen_on();
  if (listening) listening(port);
  return server.run(stop);
}

}  // namespace tsg

// The server's side of WebSocket (RFC 6455) over a byte stream: the opening handshake (an HTTP
// GET with Upgrade: websocket answered with Sec-WebSocket-Accept, the key's SHA-1 in base64),
// and frames: clients' frames are masked, messages may come in fragments, pings are answered,
// a close ends it. Every limit is checked before anything is buffered (a message's size, a
// request's header size), and a breach is a ProtocolError naming it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsg::ws {

struct ProtocolError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string sha1(const std::string& data);  // the 20-byte digest (FIPS 180-4)
std::string base64(const std::string& data);
// Sec-WebSocket-Accept for a Sec-WebSocket-Key.
std::string accept_key(const std::string& key);

struct HttpRequest {
  std::string method, target;                         // target: the path and query
  std::map<std::string, std::string> headers;         // names in lower case
  std::string header(const std::string& name) const;  // "" when absent
  bool wants_websocket() const;
};
// A whole request head from the buffer (consumed), or nothing while its end is not there yet;
// a head past `max_bytes` or malformed is a ProtocolError.
std::optional<HttpRequest> read_http_request(std::string& buffer, std::size_t max_bytes = 8192);
std::string handshake_response(const HttpRequest& request);  // 101 Switching Protocols
std::string http_response(int status, const std::string& reason, const std::string& content_type,
                          const std::string& body);

enum class Opcode : std::uint8_t {
  continuation = 0,
  text = 1,
  binary = 2,
  close = 8,
  ping = 9,
  pong = 10
};

// An unmasked server frame.
std::vector<std::uint8_t> frame(Opcode opcode, const std::uint8_t* payload, std::size_t size);

struct Message {
  Opcode opcode = Opcode::binary;  // text, binary, close, ping or pong
  std::vector<std::uint8_t> payload;
};

// Clients' frames in, whole messages out.
class FrameReader {
 public:
  explicit FrameReader(std::size_t max_message_bytes) : max_(max_message_bytes) {}
  // Appends bytes and returns the messages they complete (control frames as they come).
  std::vector<Message> feed(const std::uint8_t* data, std::size_t size);

 private:
  std::size_t max_;
  std::vector<std::uint8_t> buffer_;  // bytes of frames not yet whole
  std::optional<Message> fragments_;  // a message begun in fragments
};

}  // namespace tsg::ws

#include "net/websocket.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>

namespace tsg::ws {
namespace {

std::uint32_t rotl(std::uint32_t x, int n) { return (x << n) | (x >> (32 - n)); }

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// Whether a comma-separated header value holds `token` (case-insensitively).
bool has_token(const std::string& value, const std::string& token) {
  std::size_t start = 0;
  while (start <= value.size()) {
    const std::size_t end = std::min(value.find(',', start), value.size());
    if (lower(trim(value.substr(start, end - start))) == token) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

std::string sha1(const std::string& data) {
  std::uint32_t h[5] = {0x67452301, 0xEFCDAB89, 0x98BADCFE, 0x10325476, 0xC3D2E1F0};
  std::string m = data;
  const std::uint64_t bits = std::uint64_t(data.size()) * 8;
  m += char(0x80);
  while (m.size() % 64 != 56) m += char(0);
  for (int i = 7; i >= 0; --i) m += char((bits >> (8 * i)) & 0xff);
  for (std::size_t chunk = 0; chunk < m.size(); chunk += 64) {
    std::uint32_t w[80];
    for (int i = 0; i < 16; ++i)
      w[i] = std::uint32_t(std::uint8_t(m[chunk + 4 * i])) << 24 |
             std::uint32_t(std::uint8_t(m[chunk + 4 * i + 1])) << 16 |
             std::uint32_t(std::uint8_t(m[chunk + 4 * i + 2])) << 8 |
             std::uint32_t(std::uint8_t(m[chunk + 4 * i + 3]));
    for (int i = 16; i < 80; ++i) w[i] = rotl(w[i - 3] ^ w[i - 8] ^ w[i - 14] ^ w[i - 16], 1);
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4];
    for (int i = 0; i < 80; ++i) {
      std::uint32_t f, k;
      if (i < 20)
        f = (b & c) | (~b & d), k = 0x5A827999;
      else if (i < 40)
        f = b ^ c ^ d, k = 0x6ED9EBA1;
      else if (i < 60)
        f = (b & c) | (b & d) | (c & d), k = 0x8F1BBCDC;
      else
        f = b ^ c ^ d, k = 0xCA62C1D6;
      const std::uint32_t t = rotl(a, 5) + f + e + k + w[i];
      e = d, d = c, c = rotl(b, 30), b = a, a = t;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e;
  }
  std::string out;
  for (std::uint32_t x : h)
    for (int i = 3; i >= 0; --i) out += char((x >> (8 * i)) & 0xff);
  return out;
}

std::string base64(const std::string& data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < data.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(data[i])) << 16 |
                            std::uint32_t(std::uint8_t(data[i + 1])) << 8 |
                            std::uint8_t(data[i + 2]);
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i < data.size()) {
    std::uint32_t v = std::uint32_t(std::uint8_t(data[i])) << 16;
    if (i + 1 < data.size()) v |= std::uint32_t(std::uint8_t(data[i + 1])) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string accept_key(const std::string& key) {
  return base64(sha1(key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11"));
}

std::string HttpRequest::header(const std::string& name) const {
  const auto it = headers.find(name);
  return it == headers.end() ? "" : it->second;
}

bool HttpRequest::wants_websocket() const {
  return method == "GET" && has_token(header("upgrade"), "websocket") &&
         has_token(header("connection"), "upgrade");
}

std::optional<HttpRequest> read_http_request(std::string& buffer, std::size_t max_bytes) {
  const std::size_t end = buffer.find("\r\n\r\n");
  if (end == std::string::npos) {
    if (buffer.size() > max_bytes)
      throw ProtocolError("an HTTP request head longer than " + std::to_string(max_bytes) +
                          " bytes");
    return std::nullopt;
  }
  if (end > max_bytes)
    throw ProtocolError("an HTTP request head longer than " + std::to_string(max_bytes) + " bytes");
  const std::string head = buffer.substr(0, end);
  buffer.erase(0, end + 4);
  HttpRequest r;
  std::size_t line_end = head.find("\r\n");
  const std::string first = head.substr(0, line_end);
  const auto s1 = first.find(' '), s2 = first.rfind(' ');
  if (s1 == std::string::npos || s2 == s1 || first.compare(s2 + 1, 5, "HTTP/") != 0)
    throw ProtocolError("not an HTTP request line: '" + first.substr(0, 80) + "'");
  r.method = first.substr(0, s1);
  r.target = first.substr(s1 + 1, s2 - s1 - 1);
  while (line_end != std::string::npos && line_end + 2 < head.size()) {
    const std::size_t start = line_end + 2;
    line_end = head.find("\r\n", start);
    const std::string line = head.substr(start, line_end == std::string::npos ? std::string::npos
                                                                              : line_end - start);
    const auto colon = line.find(':');
    if (colon == std::string::npos || colon == 0)
      throw ProtocolError("a malformed HTTP header line: '" + line.substr(0, 80) + "'");
    r.headers[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 1));
  }
  return r;
}

std::string handshake_response(const HttpRequest& request) {
  const std::string key = request.header("sec-websocket-key");
  if (key.empty() || request.header("sec-websocket-version") != "13")
    throw ProtocolError("a WebSocket upgrade without Sec-WebSocket-Key or version 13");
  return "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
         "Sec-WebSocket-Accept: " +
         accept_key(key) + "\r\n\r\n";
}

std::string http_response(int status, const std::string& reason, const std::string& content_type,
                          const std::string& body) {
  return "HTTP/1.1 " + std::to_string(status) + " " + reason + "\r\nContent-Type: " + content_type +
         "\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n" + body;
}

std::vector<std::uint8_t> frame(Opcode opcode, const std::uint8_t* payload, std::size_t size) {
  std::vector<std::uint8_t> out;
  out.reserve(size + 10);
  out.push_back(std::uint8_t(0x80 | std::uint8_t(opcode)));  // FIN, no extensions
  if (size < 126) {
    out.push_back(std::uint8_t(size));
  } else if (size <= 0xffff) {
    out.push_back(126);
    out.push_back(std::uint8_t(size >> 8));
    out.push_back(std::uint8_t(size));
  } else {
    out.push_back(127);
    for (int i = 7; i >= 0; --i) out.push_back(std::uint8_t(std::uint64_t(size) >> (8 * i)));
  }
  out.insert(out.end(), payload, payload + size);
  return out;
}

std::vector<Message> FrameReader::feed(const std::uint8_t* data, std::size_t size) {
  buffer_.insert(buffer_.end(), data, data + size);
  std::vector<Message> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t left = buffer_.size() - at;
    if (left < 2) break;
    const std::uint8_t* p = buffer_.data() + at;
    const bool fin = p[0] & 0x80;
    if (p[0] & 0x70) throw ProtocolError("a frame with reserved bits set (no extension agreed)");
    const auto opcode = Opcode(p[0] & 0x0f);
    if (!(p[1] & 0x80)) throw ProtocolError("an unmasked frame from a client");
    std::uint64_t length = p[1] & 0x7f;
    std::size_t head = 2;
    if (length == 126) {
      if (left < 4) break;
      length = std::uint64_t(p[2]) << 8 | p[3];
      head = 4;
    } else if (length == 127) {
      if (left < 10) break;
      length = 0;
      for (int i = 0; i < 8; ++i) length = length << 8 | p[2 + i];
      head = 10;
    }
    const bool control = std::uint8_t(opcode) & 0x8;
    if (control && (length > 125 || !fin))
      throw ProtocolError("a control frame longer than 125 bytes or fragmented");
    const std::size_t so_far = fragments_ && !control ? fragments_->payload.size() : 0;
    if (length > max_ || so_far + length > max_)
      throw ProtocolError("a message of more than " + std::to_string(max_) + " bytes");
    if (left < head + 4 + length) break;
    const std::uint8_t* mask = p + head;
    const std::uint8_t* body = mask + 4;
    std::vector<std::uint8_t> payload(body, body + length);
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] ^= mask[i & 3];
    at += head + 4 + std::size_t(length);
    if (control) {
      out.push_back({opcode, std::move(payload)});
      continue;
    }
    if (opcode == Opcode::continuation) {
      if (!fragments_) throw ProtocolError("a continuation frame without a message begun");
      fragments_->payload.insert(fragments_->payload.end(), payload.begin(), payload.end());
    } else if (opcode == Opcode::text || opcode == Opcode::binary) {
      if (fragments_) throw ProtocolError("a new message inside a fragmented one");
      fragments_ = Message{opcode, std::move(payload)};
    } else {
      throw ProtocolError("an unknown opcode " + std::to_string(int(opcode)));
    }
    if (fin) {
      out.push_back(std::move(*fragments_));
      fragments_.reset();
    }
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + std::ptrdiff_t(at));
  return out;
}

}  // namespace tsg::ws

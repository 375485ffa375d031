#include "interact/twelite.h"

namespace tsg {
namespace {

constexpr std::uint8_t broadcast_to_children = 0x78, user_command = 0x01;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::uint8_t lrc(const std::vector<std::uint8_t>& bytes) {
  std::uint8_t sum = 0;
  for (std::uint8_t b : bytes) sum = std::uint8_t(sum + b);
  return std::uint8_t(-sum);
}

}  // namespace

std::string encode_twelite_frame(const std::vector<std::uint8_t>& payload) {
  static const char digits[] = "0123456789ABCDEF";
  std::string out = ":";
  auto put = [&](std::uint8_t b) {
    out += digits[b >> 4];
    out += digits[b & 15];
  };
  for (std::uint8_t b : payload) put(b);
  put(lrc(payload));
  out += "\r\n";
  return out;
}

std::optional<std::vector<std::uint8_t>> decode_twelite_frame(std::string_view frame,
                                                              std::string* error) {
  auto fail = [&](const char* why) {
    if (error) *error = why;
    return std::optional<std::vector<std::uint8_t>>();
  };
  while (!frame.empty() && (frame.back() == '\n' || frame.back() == '\r')) frame.remove_suffix(1);
  if (frame.empty() || frame.front() != ':') return fail("a frame starts with ':'");
  frame.remove_prefix(1);
  if (frame.size() % 2) return fail("odd number of hex digits");
  if (frame.size() < 4) return fail("too short: a payload byte and the checksum at least");
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < frame.size(); i += 2) {
    const int hi = hex_value(frame[i]), lo = hex_value(frame[i + 1]);
    if (hi < 0 || lo < 0) return fail("not a hex digit");
    bytes.push_back(std::uint8_t(hi * 16 + lo));
  }
  const std::uint8_t check = bytes.back();
  bytes.pop_back();
  if (lrc(bytes) != check) return fail("checksum mismatch");
  return bytes;
}

std::vector<std::uint8_t> haptic_payload(const HapticCommand& c) {
  return {broadcast_to_children, user_command, c.part, c.frequency, c.amplitude, c.pressure};
}

std::optional<HapticCommand> haptic_command(const std::vector<std::uint8_t>& p) {
  if (p.size() != 6 || p[0] != broadcast_to_children || p[1] != user_command) return {};
  return HapticCommand{p[2], p[3], p[4], p[5]};
}

}  // namespace tsg

// The haptic glove's radio link (thesis section 3.5, SPEC section 5): a Mono Wireless MONOSTICK
// (TWELITE) running the Serial Communication App (App_Uart) in format mode (ASCII), 115200 8N1.
// A frame is ':' + the payload as upper-case hex + LRC8 (two's complement of the payload's byte
// sum) + CRLF. docs/haptics.md gives the byte layout of one glove command.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tsg {

std::string encode_twelite_frame(const std::vector<std::uint8_t>& payload);

// The payload of one frame (with or without CRLF), or nothing with `error` saying why (no ':',
// odd or non-hex digits, too short, checksum mismatch).
std::optional<std::vector<std::uint8_t>> decode_twelite_frame(std::string_view frame,
                                                              std::string* error = nullptr);

// One command to one part of the glove (six parts per hand, each with its own hex ID): the
// vibration frequency, vibration amplitude and pressure, each 0-255 (the thesis's five levels
// are 0, 64, 128, 192, 255).
struct HapticCommand {
  std::uint8_t part = 0;
  std::uint8_t frequency = 0, amplitude = 0, pressure = 0;
  friend bool operator==(const HapticCommand&, const HapticCommand&) = default;
};

// Payload: [0x78 all children][0x01 command][part][frequency][amplitude][pressure].
std::vector<std::uint8_t> haptic_payload(const HapticCommand& c);
std::optional<HapticCommand> haptic_command(const std::vector<std::uint8_t>& payload);

}  // namespace tsg

// The glove's protocol: TWELITE App_Uart ASCII frames against the manual's own examples, round
// trips, refusals; the serial device against a simulated stick on a pseudo-terminal (it decodes
// exactly what was sent, and a vanished stick is survived); the log device.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "interact/haptic_device.h"

namespace tsg::test {
namespace {

TEST(Twelite, FramesMatchTheManualsExamples) {
  // Serial Communication App manual, format mode (ASCII), simple format: "HELLO" to the parent
  // (0x00) and as received from child 0x78.
  EXPECT_EQ(encode_twelite_frame({0x00, 0x01, 0x48, 0x45, 0x4C, 0x4C, 0x4F}),
            ":000148454C4C4F8B\r\n");
  EXPECT_EQ(encode_twelite_frame({0x78, 0x01, 0x48, 0x45, 0x4C, 0x4C, 0x4F}),
            ":780148454C4C4F13\r\n");
  const auto decoded = decode_twelite_frame(":780148454C4C4F13\r\n");
  ASSERT_TRUE(decoded);
  EXPECT_EQ(*decoded, (std::vector<std::uint8_t>{0x78, 0x01, 0x48, 0x45, 0x4C, 0x4C, 0x4F}));
}

TEST(Twelite, RoundTripsAndRefusals) {
  std::mt19937 g(9);
  for (int k = 0; k < 200; ++k) {
    std::vector<std::uint8_t> payload(1 + g() % 40);
    for (auto& b : payload) b = std::uint8_t(g());
    EXPECT_EQ(decode_twelite_frame(encode_twelite_frame(payload)), payload);
  }
  std::string why;
  EXPECT_FALSE(decode_twelite_frame("780148454C4C4F13", &why));
  EXPECT_NE(why.find("':'"), std::string::npos);
  EXPECT_FALSE(decode_twelite_frame(":780148454C4C4F1", &why));
  EXPECT_NE(why.find("odd"), std::string::npos);
  EXPECT_FALSE(decode_twelite_frame(":78014845ZC4C4F13", &why));
  EXPECT_NE(why.find("hex"), std::string::npos);
  EXPECT_FALSE(decode_twelite_frame(":780148454C4C4F14", &why));
  EXPECT_NE(why.find("checksum"), std::string::npos);
  const HapticCommand c{0x2A, 200, 64, 128};
  EXPECT_EQ(haptic_command(haptic_payload(c)), c);
  EXPECT_EQ(encode_twelite_frame(haptic_payload(c)), ":78012AC84080D5\r\n");  // docs/haptics.md
  EXPECT_FALSE(haptic_command({0x00, 0x01, 1, 2, 3, 4}));  // not addressed to the children
}

TEST(HapticDevice, SimulatedStickReceivesExactlyWhatWasSent) {
  SimulatedStick stick;
  const auto device = open_serial_device(stick.port());
  std::vector<HapticCommand> sent;
  for (std::uint8_t part = 0x10; part < 0x16; ++part)  // six parts of one hand
    sent.push_back({part, std::uint8_t(part * 3), std::uint8_t(255 - part), 128});
  for (const HapticCommand& c : sent) EXPECT_TRUE(device->send(c, 0.0));
  EXPECT_EQ(stick.receive(sent.size(), 2000), sent);
  EXPECT_EQ(stick.bad_frames(), 0u);
}

TEST(HapticDevice, AVanishedStickIsSurvived) {
  auto stick = std::make_unique<SimulatedStick>();
  const auto device = open_serial_device(stick->port());
  EXPECT_TRUE(device->send({1, 2, 3, 4}, 0.0));
  stick.reset();  // unplugged
  bool delivered = true;
  for (int k = 0; k < 5 && delivered; ++k) delivered = device->send({1, 2, 3, 4}, 0.0);
  EXPECT_FALSE(delivered);
  EXPECT_TRUE(device->lost());
  EXPECT_NE(device->lost_reason().find("is gone"), std::string::npos) << device->lost_reason();
  EXPECT_FALSE(device->send({1, 2, 3, 4}, 0.0));  // and it stays quiet, without throwing
}

TEST(HapticDevice, MissingPortSaysWhatToDo) {
  try {
    open_serial_device("/dev/ttyUSB-not-here");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/ttyUSB-not-here"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("log:FILE"), std::string::npos);
  }
}

// What would lose the commands silently is refused when the device is opened: a log without a
// name or into a folder, a regular file taken for a serial port.
TEST(HapticDevice, AWrongDeviceIsRefusedAtOnce) {
  EXPECT_THROW(open_haptic_device("log:"), std::runtime_error);
  EXPECT_THROW(open_haptic_device("log:" + std::filesystem::temp_directory_path().string()),
               std::runtime_error);
  EXPECT_THROW(open_haptic_device("log:/nonexistent-folder/glove.csv"), std::runtime_error);
  const auto plain = std::filesystem::temp_directory_path() /
                     ("tsg_not_a_port_" + std::to_string(::getpid()));
  std::ofstream(plain) << "";
  try {
    open_haptic_device(plain.string());
    ADD_FAILURE() << "a regular file was taken for a serial port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial port"), std::string::npos) << e.what();
  }
  std::filesystem::remove(plain);
  // A log device that never logged anything leaves no file.
  const auto unused = std::filesystem::temp_directory_path() /
                      ("tsg_unused_" + std::to_string(::getpid()) + ".csv");
  open_haptic_device("log:" + unused.string()).reset();
  EXPECT_FALSE(std::filesystem::exists(unused));
}

TEST(HapticDevice, LogDeviceWritesEveryCommandAtClose) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("tsg_haptic_" + std::to_string(::getpid()) + ".csv");
  {
    const auto log = open_log_device(file.string());
    EXPECT_TRUE(log->send({0x21, 10, 20, 30}, 0.5));
    EXPECT_TRUE(log->send({0x22, 11, 21, 31}, 0.6));
    EXPECT_FALSE(std::filesystem::exists(file));
  }
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(
      lines[1], "0.5,33,10,20,30," + [] {
        std::string f = encode_twelite_frame(haptic_payload({0x21, 10, 20, 30}));
        return f.substr(0, f.size() - 2);
      }());
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace tsg::test

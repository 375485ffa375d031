// Where haptic commands go: the glove's TWELITE stick on a serial port, or a CSV log. A device
// that disappears mid-run costs no frame: send() returns false, the device says once why, and
// the simulation goes on.
#pragma once

#include <memory>
#include <string>

#include "interact/twelite.h"

namespace tsg {

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  virtual std::string name() const = 0;
  // False when the command could not be delivered (the device is gone); never throws.
  virtual bool send(const HapticCommand& command, double time_s) = 0;
  bool lost() const { return !lost_reason_.empty(); }
  const std::string& lost_reason() const { return lost_reason_; }

 protected:
  std::string lost_reason_;
};

// A serial port (a MONOSTICK is /dev/ttyUSB0 or /dev/ttyACM0) at 115200 8N1, raw, through
// termios. Throws std::runtime_error naming the port and what to do when it cannot be opened.
std::unique_ptr<HapticDevice> open_serial_device(const std::string& path);

// Every command as a CSV row (time_s, part, frequency, amplitude, pressure, frame), written to a
// temporary file and renamed when the device is closed.
std::unique_ptr<HapticDevice> open_log_device(const std::string& path);

}  // namespace tsg

// Where haptic commands go: the glove's TWELITE stick on a serial port, or a CSV log. A device
// that disappears mid-run costs no frame: send() returns false, the device says once why, and
// the simulation goes on.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "interact/twelite.h"

namespace tsg {

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  virtual std::string name() const = 0;
  // False when the command could not be delivered (the device is gone); never throws.
  virtual bool send(const HapticCommand& command, double time_s) = 0;
  // What the device has to say at the end of a run (empty: nothing).
  virtual std::string summary() const { return {}; }
  // The run is over: a device that writes a file commits it here (throws when it cannot).
  virtual void finish() {}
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

// A simulated MONOSTICK: the master side of a pseudo-terminal, read and decoded here; a serial
// device opened on port() writes to it as to a real stick.
class SimulatedStick {
 public:
  SimulatedStick();  // throws std::runtime_error when no pseudo-terminal can be had
  ~SimulatedStick();
  SimulatedStick(const SimulatedStick&) = delete;
  SimulatedStick& operator=(const SimulatedStick&) = delete;
  const std::string& port() const { return port_; }
  // Reads what has arrived, waiting up to timeout_ms for more until `expected` commands have
  // been decoded in all; returns every command decoded so far.
  const std::vector<HapticCommand>& receive(std::size_t expected, int timeout_ms);
  std::size_t bad_frames() const { return bad_frames_; }

 private:
  int master_ = -1;
  std::string port_, pending_;
  std::vector<HapticCommand> received_;
  std::size_t bad_frames_ = 0;
};

// A device by how users name it: a serial port (/dev/ttyUSB0), log:FILE.csv, or sim; empty
// gives none (null).
std::unique_ptr<HapticDevice> open_haptic_device(const std::string& spec);

// `sim`: a serial device talking to a SimulatedStick, for runs without the glove; its summary
// says how many commands the stick decoded.
std::unique_ptr<HapticDevice> open_simulated_device();

}  // namespace tsg

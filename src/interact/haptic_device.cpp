#include "interact/haptic_device.h"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.h"

namespace tsg {
namespace {

class SerialDevice final : public HapticDevice {
 public:
  explicit SerialDevice(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0)
      throw std::runtime_error("haptic device " + path_ + ": cannot open: " + std::strerror(errno) +
                               " (is the MONOSTICK plugged in, and may this user use the port? "
                               "try --device log:FILE to record the commands instead)");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISCHR(st.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("haptic device " + path_ +
                               ": not a serial port (a character device such as /dev/ttyUSB0); "
                               "to record the commands into a file give --device log:FILE");
    }
    termios t{};
    if (::tcgetattr(fd_, &t) == 0) {  // 115200 8N1, raw
      ::cfmakeraw(&t);
      ::cfsetispeed(&t, B115200);
      ::cfsetospeed(&t, B115200);
      t.c_cflag &= ~tcflag_t(CSTOPB | PARENB);
      t.c_cflag |= CS8 | CLOCAL;
      ::tcsetattr(fd_, TCSANOW, &t);
    }
  }
  ~SerialDevice() override {
    if (fd_ >= 0) ::close(fd_);
  }
  std::string name() const override { return "serial " + path_; }
  bool send(const HapticCommand& c, double) override {
    if (fd_ < 0) return false;
    const std::string frame = encode_twelite_frame(haptic_payload(c));
    const ssize_t n = ::write(fd_, frame.data(), frame.size());
    if (n == ssize_t(frame.size())) return true;
    if (n < 0 && errno == EAGAIN) return false;  // full: this frame is dropped, not the run
    lost_reason_ = "haptic device " + path_ +
                   " is gone: " + (n < 0 ? std::string(std::strerror(errno)) : "short write");
    ::close(fd_);
    fd_ = -1;
    return false;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

class LogDevice final : public HapticDevice {
  static const std::string& checked(const std::string& path) {
    if (path.empty()) throw std::runtime_error("--device log:FILE needs a file name after log:");
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
      throw std::runtime_error("--device log:" + path + ": a folder; give a file name");
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, error))
      throw std::runtime_error("--device log:" + path + ": no folder " + parent.string());
    return path;
  }

 public:
  explicit LogDevice(const std::string& path) : out_(checked(path)) {
    out_.write("time_s,part,frequency,amplitude,pressure,frame\n");
  }
  // The log appears when the run finishes (finish: errors reported) or, in a front-end that
  // just ends, when the device goes away having logged something (a run refused before its
  // first command leaves no file).
  ~LogDevice() override {
    if (committed_ || lines_ == 0) return;
    try {
      out_.commit();
    } catch (const std::exception&) {  // the log is lost, not the run
    }
  }
  void finish() override {
    if (committed_) return;
    committed_ = true;
    out_.commit();
  }
  std::string name() const override { return "log " + out_.path(); }
  bool send(const HapticCommand& c, double time_s) override {
    std::string frame = encode_twelite_frame(haptic_payload(c));
    frame.resize(frame.size() - 2);  // without CRLF
    char line[160];
    std::snprintf(line, sizeof line, "%.9g,%u,%u,%u,%u,%s\n", time_s, c.part, c.frequency,
                  c.amplitude, c.pressure, frame.c_str());
    out_.write(line);
    ++lines_;
    return true;
  }

 private:
  AtomicOutput out_;
  std::uint64_t lines_ = 0;
  bool committed_ = false;
};

class SimulatedDevice final : public HapticDevice {
 public:
  SimulatedDevice() : serial_(open_serial_device(stick_.port())) {}
  std::string name() const override { return "simulated stick on " + stick_.port(); }
  bool send(const HapticCommand& c, double time_s) override {
    const bool ok = serial_->send(c, time_s);
    if (ok) ++sent_;
    stick_.receive(0, 0);  // drain, so that the pseudo-terminal never fills
    lost_reason_ = serial_->lost_reason();
    return ok;
  }
  std::string summary() const override {
    auto& stick = const_cast<SimulatedStick&>(stick_);
    const std::size_t got = stick.receive(sent_, 1000).size();
    return "The simulated stick decoded " + std::to_string(got) + " of " + std::to_string(sent_) +
           " commands sent, " + std::to_string(stick.bad_frames()) + " bad frames";
  }

 private:
  SimulatedStick stick_;
  std::unique_ptr<HapticDevice> serial_;
  std::size_t sent_ = 0;
};

}  // namespace

SimulatedStick::SimulatedStick() {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
    throw std::runtime_error(std::string("simulated stick: no pseudo-terminal: ") +
                             std::strerror(errno));
  port_ = ::ptsname(master_);
}

SimulatedStick::~SimulatedStick() {
  if (master_ >= 0) ::close(master_);
}

const std::vector<HapticCommand>& SimulatedStick::receive(std::size_t expected, int timeout_ms) {
  for (;;) {
    pollfd p{master_, POLLIN, 0};
    const bool waiting = received_.size() < expected;
    if (::poll(&p, 1, waiting ? timeout_ms : 0) <= 0) break;
    char buf[4096];
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) break;
    pending_.append(buf, std::size_t(n));
    for (std::size_t end; (end = pending_.find("\r\n")) != std::string::npos;
         pending_.erase(0, end + 2)) {
      const auto payload = decode_twelite_frame(std::string_view(pending_).substr(0, end));
      const auto command = payload ? haptic_command(*payload) : std::nullopt;
      if (command)
        received_.push_back(*command);
      else
        ++bad_frames_;
    }
  }
  return received_;
}

std::unique_ptr<HapticDevice> open_haptic_device(const std::string& spec) {
  if (spec.empty()) return nullptr;
  if (spec == "sim") return open_simulated_device();
  if (spec.rfind("log:", 0) == 0) return open_log_device(spec.substr(4));
  return open_serial_device(spec);
}

std::unique_ptr<HapticDevice> open_simulated_device() {
  return std::make_unique<SimulatedDevice>();
}

std::unique_ptr<HapticDevice> open_serial_device(const std::string& path) {
  return std::make_unique<SerialDevice>(path);
}

std::unique_ptr<HapticDevice> open_log_device(const std::string& path) {
  return std::make_unique<LogDevice>(path);
}

}  // namespace tsg

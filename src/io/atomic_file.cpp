#include "io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace tsg {

AtomicOutput::AtomicOutput(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) fail("cannot create temporary file");
}

AtomicOutput::~AtomicOutput() {
  if (file_) {
    std::fclose(file_);
    std::remove(tmp_.c_str());
  }
}

void AtomicOutput::fail(const char* what) {
  const std::string reason = std::strerror(errno);
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::remove(tmp_.c_str());
  throw std::runtime_error("cannot write '" + path_ + "': " + what + ": " + reason);
}

void AtomicOutput::write(std::string_view text) {
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': already committed");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail("write failed");
}

void AtomicOutput::commit() {
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': already committed");
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) {
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': write failed: " + std::strerror(errno));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': rename failed: " + reason);
  }
}

void write_file_atomically(const std::string& path, std::string_view content) {
  AtomicOutput out(path);
  out.write(content);
  out.commit();
}

}  // namespace tsg

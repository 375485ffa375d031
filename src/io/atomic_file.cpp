#include "io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace tsg {
namespace {

// A process killed while writing (SIGKILL, a crash, a power cut) leaves its temporary file
// PATH.tmp.PID behind: the next writer of PATH removes those whose process is gone.
void remove_stale_temporaries(const std::string& path) {
  const std::filesystem::path target(path);
  const std::string prefix = target.filename().string() + ".tmp.";
  std::error_code error;
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    if (::kill(::pid_t(std::stol(pid)), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(entry.path(), error);
  }
}

}  // namespace

AtomicOutput::AtomicOutput(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  remove_stale_temporaries(path_);
  file_ = std::fopen(tmp_.c_str(), "wb");
  if (!file_) fail("cannot create temporary file");
}

AtomicOutput::AtomicOutput(std::string path, std::uint64_t keep)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  remove_stale_temporaries(path_);
  reopen(keep);
}

void AtomicOutput::reopen(std::uint64_t keep) {
  std::error_code error;
  const std::uintmax_t have = std::filesystem::file_size(path_, error);
  if (error || have < keep)
    throw std::runtime_error(
        "cannot go on with '" + path_ +
        "': " + (error ? "it is not there" : "it is shorter than the checkpoint says") +
        " (was it moved or changed since?)");
  std::filesystem::copy_file(path_, tmp_, std::filesystem::copy_options::overwrite_existing, error);
  if (!error) std::filesystem::resize_file(tmp_, keep, error);
  if (error) {
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot go on with '" + path_ + "': " + error.message());
  }
  // Not "a": writes to a file opened for appending all go to its end, and overwrite() must not.
  file_ = std::fopen(tmp_.c_str(), "r+b");
  if (!file_ || std::fseek(file_, 0, SEEK_END) != 0) fail("cannot open temporary file");
  size_ = keep;
}

AtomicOutput::~AtomicOutput() {
  if (file_) std::fclose(file_);
  if (file_ || closed_) std::remove(tmp_.c_str());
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
  size_ += text.size();
}

void AtomicOutput::overwrite(std::uint64_t offset, std::string_view bytes) {
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': already committed");
  if (offset + bytes.size() > size_)
    throw std::logic_error("AtomicOutput::overwrite beyond what is written");
  if (std::fflush(file_) != 0 || ::pwrite(::fileno(file_), bytes.data(), bytes.size(),
                                          ::off_t(offset)) != ::ssize_t(bytes.size()))
    fail("write failed");
}

void AtomicOutput::close() {
  if (!file_) throw std::runtime_error("cannot write '" + path_ + "': already committed");
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) {
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': write failed: " + std::strerror(errno));
  }
  closed_ = true;
}

void AtomicOutput::commit() {
  if (!closed_) close();
  closed_ = false;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': rename failed: " + reason);
  }
}

void AtomicOutput::publish() {
  const std::uint64_t size = size_;
  commit();
  reopen(size);
}

void write_file_atomically(const std::string& path, std::string_view content) {
  AtomicOutput out(path);
  out.write(content);
  out.commit();
}

}  // namespace tsg

// Results are written to a temporary file beside the target and renamed over it, so a crash
// never leaves a half-written result.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>

namespace tsg {

// A file written piece by piece (a trajectory) that appears under its name only at commit().
// Destroyed without commit, it removes its temporary file. Errors throw std::runtime_error
// naming the file and the reason.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  void write(std::string_view text);
  void commit();  // flush, fsync, rename over the target
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* what);
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
};

void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace tsg

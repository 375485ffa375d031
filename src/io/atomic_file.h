// Results are written to a temporary file beside the target and renamed over it, so a crash
// never leaves a half-written result.
#pragma once

#include <cstdint>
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
  // Goes on with a committed file: the temporary file starts with its first `keep` bytes (a run
  // resumed from a checkpoint). Throws naming the file when it is missing or shorter.
  AtomicOutput(std::string path, std::uint64_t keep);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  void write(std::string_view text);
  // Writes `bytes` over what is written at `offset` (a header that counts the frames).
  void overwrite(std::uint64_t offset, std::string_view bytes);
  void commit();  // flush, fsync, rename over the target
  // The part of commit() before the rename (flush, fsync, close), which is where writing can
  // fail: several files are closed first and then committed, so that one failing leaves none
  // of them in place.
  void close();
  // Commits what is written so far and goes on writing after it (a checkpoint: the file under
  // its name is whole at every moment; costs a copy of it).
  void publish();
  std::uint64_t size() const { return size_; }  // bytes written, kept ones included
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* what);
  void reopen(std::uint64_t keep);
  std::string path_, tmp_;
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
  bool closed_ = false;  // closed, not yet renamed
};

void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace tsg

#include "backends/lammps/screen.h"

#include <string>

namespace tsg::lammps {
namespace {

ssize_t write_lines(void* cookie, const char* data, size_t size) {
  std::string& line = *static_cast<std::string*>(cookie);
  for (size_t i = 0; i < size; ++i) {
    line += data[i];
    if (data[i] != '\n') continue;
    if (line.rfind("ERROR", 0) == 0 || line.rfind("WARNING", 0) == 0)
      std::fprintf(stderr, "tsg: lammps: %s", line.c_str());
    line.clear();
  }
  return ssize_t(size);
}

int close_lines(void* cookie) {
  delete static_cast<std::string*>(cookie);
  return 0;
}

}  // namespace

std::FILE* errors_and_warnings_to_stderr() {
  cookie_io_functions_t io{};
  io.write = write_lines;
  io.close = close_lines;
  std::FILE* f = fopencookie(new std::string, "w", io);
  if (f) std::setvbuf(f, nullptr, _IOLBF, 0);
  return f;
}

}  // namespace tsg::lammps

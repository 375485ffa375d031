// An RGBA8 picture (top row first) and PNG files of it: written atomically (io/atomic_file.h),
// read back for tests and comparisons.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tsg {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4

  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (std::size_t(y) * width + x) * 4;
  }
};

// Throws std::runtime_error naming the file on failure.
void write_png(const std::string& path, const Image& image);
Image read_png(const std::string& path);

}  // namespace tsg

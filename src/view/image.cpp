#include "view/image.h"

#include <png.h>

#include <stdexcept>

#include "io/atomic_file.h"

namespace tsg {

void write_png(const std::string& path, const Image& image) {
  png_image p{};
  p.version = PNG_IMAGE_VERSION;
  p.width = png_uint_32(image.width);
  p.height = png_uint_32(image.height);
  p.format = PNG_FORMAT_RGBA;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(p, size, 0, image.rgba.data(), 0, nullptr))
    throw std::runtime_error("cannot encode " + path + ": " + p.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&p, bytes.data(), &size, 0, image.rgba.data(), 0, nullptr))
    throw std::runtime_error("cannot encode " + path + ": " + p.message);
  bytes.resize(size);
  write_file_atomically(path, bytes);
}

Image read_png(const std::string& path) {
  png_image p{};
  p.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&p, path.c_str()))
    throw std::runtime_error("cannot read " + path + ": " + p.message);
  p.format = PNG_FORMAT_RGBA;
  Image image{int(p.width), int(p.height), std::vector<std::uint8_t>(PNG_IMAGE_SIZE(p))};
  if (!png_image_finish_read(&p, nullptr, image.rgba.data(), 0, nullptr))
    throw std::runtime_error("cannot read " + path + ": " + p.message);
  return image;
}

}  // namespace tsg

#include "gl_images.h"

#include <epoxy/gl.h>
#include <epoxy/glx.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace tsg::xr_runtime {
namespace {

// Saves an integer state of the context and restores it on leaving the scope.
class SavedInteger {
 public:
  SavedInteger(GLenum query, void (*restore)(GLint)) : restore_(restore) {
    glGetIntegerv(query, &value_);
  }
  ~SavedInteger() { restore_(value_); }
  SavedInteger(const SavedInteger&) = delete;
  SavedInteger& operator=(const SavedInteger&) = delete;

 private:
  void (*restore_)(GLint);
  GLint value_ = 0;
};

void bind_texture(GLint t) { glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(t)); }
void bind_pack_buffer(GLint b) { glBindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(b)); }
void bind_unpack_buffer(GLint b) { glBindBuffer(GL_PIXEL_UNPACK_BUFFER, static_cast<GLuint>(b)); }
void pack_alignment(GLint v) { glPixelStorei(GL_PACK_ALIGNMENT, v); }
void pack_row_length(GLint v) { glPixelStorei(GL_PACK_ROW_LENGTH, v); }
void pack_skip_rows(GLint v) { glPixelStorei(GL_PACK_SKIP_ROWS, v); }
void pack_skip_pixels(GLint v) { glPixelStorei(GL_PACK_SKIP_PIXELS, v); }

}  // namespace

const std::vector<int64_t>& swapchain_formats() {
  static const std::vector<int64_t> formats{GL_SRGB8_ALPHA8, GL_RGBA8, GL_DEPTH_COMPONENT24,
                                            GL_DEPTH_COMPONENT32F};
  return formats;
}

bool is_color_format(int64_t format) { return format == GL_SRGB8_ALPHA8 || format == GL_RGBA8; }

bool gl_context_current() { return glXGetCurrentContext() != nullptr; }

std::vector<uint32_t> create_textures(int64_t format, uint32_t width, uint32_t height,
                                      uint32_t mip_count, int count) {
  SavedInteger texture(GL_TEXTURE_BINDING_2D, bind_texture);
  SavedInteger unpack(GL_PIXEL_UNPACK_BUFFER_BINDING, bind_unpack_buffer);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  const bool color = is_color_format(format);
  const GLenum pixel_format = color ? GL_RGBA : GL_DEPTH_COMPONENT;
  const GLenum pixel_type = format == GL_DEPTH_COMPONENT32F ? GL_FLOAT
                            : color                         ? GL_UNSIGNED_BYTE
                                                            : GL_UNSIGNED_INT;
  std::vector<uint32_t> names(static_cast<std::size_t>(count));
  glGenTextures(count, names.data());
  for (uint32_t name : names) {
    glBindTexture(GL_TEXTURE_2D, name);
    for (uint32_t level = 0; level < mip_count; ++level)
      glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(level), static_cast<GLint>(format),
                   static_cast<GLsizei>(std::max(1u, width >> level)),
                   static_cast<GLsizei>(std::max(1u, height >> level)), 0, pixel_format, pixel_type,
                   nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(mip_count - 1));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                    mip_count > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  return names;
}

void delete_textures(const std::vector<uint32_t>& textures) {
  glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
}

Picture read_rect(uint32_t texture, uint32_t texture_width, uint32_t texture_height, int32_t x,
                  int32_t y, uint32_t width, uint32_t height) {
  std::vector<uint8_t> all(std::size_t{texture_width} * texture_height * 4);
  {
    SavedInteger bound(GL_TEXTURE_BINDING_2D, bind_texture);
    SavedInteger pack(GL_PIXEL_PACK_BUFFER_BINDING, bind_pack_buffer);
    SavedInteger alignment(GL_PACK_ALIGNMENT, pack_alignment);
    SavedInteger row_length(GL_PACK_ROW_LENGTH, pack_row_length);
    SavedInteger skip_rows(GL_PACK_SKIP_ROWS, pack_skip_rows);
    SavedInteger skip_pixels(GL_PACK_SKIP_PIXELS, pack_skip_pixels);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glPixelStorei(GL_PACK_SKIP_ROWS, 0);
    glPixelStorei(GL_PACK_SKIP_PIXELS, 0);
    glBindTexture(GL_TEXTURE_2D, texture);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_UNSIGNED_BYTE, all.data());
  }
  Picture p{width, height, std::vector<uint8_t>(std::size_t{width} * height * 4)};
  for (uint32_t row = 0; row < height; ++row)
    std::memcpy(&p.rgba[std::size_t{row} * width * 4],
                &all[((std::size_t{row} + static_cast<uint32_t>(y)) * texture_width +
                      static_cast<uint32_t>(x)) *
                     4],
                std::size_t{width} * 4);
  return p;
}

double nonblank_fraction(const Picture& p) {
  const std::size_t pixels = std::size_t{p.width} * p.height;
  if (pixels == 0) return 0.0;
  std::size_t differing = 0;
  for (std::size_t i = 1; i < pixels; ++i)
    if (std::memcmp(&p.rgba[i * 4], &p.rgba[0], 4) != 0) ++differing;
  return static_cast<double>(differing) / static_cast<double>(pixels);
}

bool write_ppm(const std::string& file, const Picture& left, const Picture& right) {
  const uint32_t width = left.width + right.width;
  const uint32_t height = std::max(left.height, right.height);
  std::vector<uint8_t> rgb(std::size_t{width} * height * 3, 0);
  uint32_t column = 0;
  for (const Picture* p : {&left, &right}) {
    for (uint32_t row = 0; row < p->height; ++row)  // OpenGL's bottom row becomes the last
      for (uint32_t x = 0; x < p->width; ++x) {
        const uint8_t* from = &p->rgba[(std::size_t{row} * p->width + x) * 4];
        uint8_t* to = &rgb[(std::size_t{p->height - 1 - row} * width + column + x) * 3];
        std::memcpy(to, from, 3);
      }
    column += p->width;
  }
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "P6\n%u %u\n255\n", width, height);
  const bool written = std::fwrite(rgb.data(), 1, rgb.size(), f) == rgb.size();
  return std::fclose(f) == 0 && written;
}

}  // namespace tsg::xr_runtime

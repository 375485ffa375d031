#include "view/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "view/image.h"

namespace tsg {
namespace {

// Per instance: the sphere (centre, radius) and its colour. The quad is placed in view space in
// the plane through the sphere's centre facing the eye and covers the sphere's silhouette
// exactly: its x (y) edges are where the two planes through the eye that contain the y (x) axis
// and touch the sphere cross that plane. (The silhouette of a sphere off the axis is an ellipse
// whose centre lies further out than the sphere's: a square about the centre clips it.) A sphere
// that reaches across the eye's plane gets a quad over the whole viewport, one wholly behind it
// none (a headset's view has much of the scene behind the eye: a quad over the view for each of
// those made a frame 20 times slower in software). The fragment shader's ray-cast trims the quad
// to the sphere.
const char* sphere_vs = R"(#version 410 core
layout(location = 0) in vec4 sphere;
layout(location = 1) in vec3 colour;
uniform mat4 view;
uniform mat4 projection;
out vec3 v_centre;
out float v_radius;
out vec3 v_colour;
out vec3 v_point;
// Where the planes u = k w through the eye that touch the circle (u0, w0; radius r) cross the
// depth w0; needs w0 > r. The larger root for side > 0.
float tangent(float u0, float w0, float r, float side) {
  float k = (u0 * w0 + side * r * sqrt(max(u0 * u0 + w0 * w0 - r * r, 0.0))) / (w0 * w0 - r * r);
  return k * w0;
}
void main() {
  vec2 corner = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, (gl_VertexID & 2) == 0 ? -1.0 : 1.0);
  vec3 c = (view * vec4(sphere.xyz, 1.0)).xyz;
  // The view may carry a uniform scale (a headset's placement of the scene in the room).
  float r = sphere.w * length(view[0].xyz);
  float w0 = -c.z;  // depth in front of the eye
  v_centre = c;
  v_radius = r;
  v_colour = colour;
  if (w0 < -r) {
    // Wholly behind the eye: nothing to draw (a quad of no area, outside the view).
    v_point = vec3(0.0, 0.0, -1.0);
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
  } else if (w0 > r * 1.001) {
    float rr = r * 1.002;  // a pixel's rounding to spare
    vec3 p = vec3(tangent(c.x, w0, rr, corner.x), tangent(c.y, w0, rr, corner.y), c.z);
    v_point = p;
    gl_Position = projection * vec4(p, 1.0);
  } else {
    // The viewport's corner at depth 1 (asymmetric frusta too): x_ndc = P00 x + P20 z over -z.
    v_point = vec3((corner.x + projection[2][0]) / projection[0][0],
                   (corner.y + projection[2][1]) / projection[1][1], -1.0);
    gl_Position = vec4(corner, 0.0, 1.0);
  }
}
)";

const char* sphere_fs = R"(#version 410 core
in vec3 v_centre;
in float v_radius;
in vec3 v_colour;
in vec3 v_point;
uniform mat4 projection;
out vec4 frag;
void main() {
  vec3 dir = normalize(v_point);  // the eye is at the origin of view space
  float b = dot(dir, v_centre);
  float disc = b * b - dot(v_centre, v_centre) + v_radius * v_radius;
  if (disc < 0.0) discard;
  float t = b - sqrt(disc);
  if (t <= 0.0) discard;  // the eye inside the sphere, or the sphere behind it
  vec3 hit = t * dir;
  vec3 n = (hit - v_centre) / v_radius;
  vec3 light = normalize(vec3(0.4, 0.7, 0.6));
  float diffuse = max(dot(n, light), 0.0);
  float spec = pow(max(dot(reflect(-light, n), -dir), 0.0), 32.0);
  frag = vec4(v_colour * (0.25 + 0.75 * diffuse) + vec3(0.25 * spec), 1.0);
  vec4 clip = projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
}
)";

const char* line_vs = R"(#version 410 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 view;
uniform mat4 projection;
out vec3 v_colour;
void main() {
  v_colour = colour;
  gl_Position = projection * view * vec4(position, 1.0);
}
)";

const char* line_fs = R"(#version 410 core
in vec3 v_colour;
out vec4 frag;
void main() { frag = vec4(v_colour, 1.0); }
)";

unsigned compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compilation failed: ") + log);
  }
  return s;
}

unsigned link(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram(), v = compile(GL_VERTEX_SHADER, vs),
               f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader linking failed: ") + log);
  }
  return p;
}

void set_matrices(unsigned program, const Mat4& v, const Mat4& p) {
  glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE, v.data());
  glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE, p.data());
}

template <class T>
void upload(unsigned buffer, const std::vector<T>& data) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(T)), data.data(), GL_STREAM_DRAW);
}

}  // namespace

Renderer::Renderer() {
  sphere_program_ = link(sphere_vs, sphere_fs);
  line_program_ = link(line_vs, line_fs);
  glGenVertexArrays(1, &sphere_vao_);
  glGenVertexArrays(1, &line_vao_);
  glGenBuffers(1, &sphere_buffer_);
  glGenBuffers(1, &colour_buffer_);
  glGenBuffers(1, &line_buffer_);
  glGenBuffers(1, &line_colour_buffer_);

  glBindVertexArray(sphere_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, sphere_buffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glVertexAttribDivisor(0, 1);
  glBindBuffer(GL_ARRAY_BUFFER, colour_buffer_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glVertexAttribDivisor(1, 1);

  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_buffer_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, line_colour_buffer_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
}

Renderer::~Renderer() {
  glDeleteBuffers(1, &sphere_buffer_);
  glDeleteBuffers(1, &colour_buffer_);
  glDeleteBuffers(1, &line_buffer_);
  glDeleteBuffers(1, &line_colour_buffer_);
  glDeleteVertexArrays(1, &sphere_vao_);
  glDeleteVertexArrays(1, &line_vao_);
  glDeleteProgram(sphere_program_);
  glDeleteProgram(line_program_);
}

void Renderer::draw(const DrawList& list, const Mat4& view, const Mat4& projection, int width,
                    int height) {
  glViewport(0, 0, width, height);
  glClearColor(background[0], background[1], background[2], 1);
  glClearDepth(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  if (!list.spheres.empty()) {
    glUseProgram(sphere_program_);
    set_matrices(sphere_program_, view, projection);
    upload(sphere_buffer_, list.spheres);
    upload(colour_buffer_, list.sphere_colours);
    glBindVertexArray(sphere_vao_);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(list.spheres.size()));
  }
  if (!list.line_ends.empty()) {
    glUseProgram(line_program_);
    set_matrices(line_program_, view, projection);
    upload(line_buffer_, list.line_ends);
    if (list.line_colours.size() == list.line_ends.size())
      upload(line_colour_buffer_, list.line_colours);
    else
      upload(line_colour_buffer_, std::vector<Rgb>(list.line_ends.size(), spring_colour));
    glBindVertexArray(line_vao_);
    glDrawArrays(GL_LINES, 0, GLsizei(list.line_ends.size()));
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

Image read_pixels(int width, int height) {
  Image image{width, height, std::vector<std::uint8_t>(std::size_t(width) * height * 4)};
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> rows(image.rgba.size());
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const std::size_t row = std::size_t(width) * 4;
  for (int y = 0; y < height; ++y)  // OpenGL's first row is the bottom one
    std::copy_n(rows.data() + (height - 1 - y) * row, row, image.rgba.data() + y * row);
  return image;
}

std::string gl_description() {
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return "OpenGL " + str(GL_VERSION) + " on " + str(GL_RENDERER);
}

}  // namespace tsg

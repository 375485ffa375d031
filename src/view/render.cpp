#include "view/render.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "view/headless.h"
#include "view/renderer.h"

namespace tsg {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ffmpeg from the numbered pictures into FILE.mp4 (written under a temporary name, then
// renamed); empty when ffmpeg is absent or fails.
std::string make_video(const std::string& out, std::uint64_t count) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) return {};
  const std::filesystem::path p(out);
  const std::string pattern = (p.parent_path() / (p.stem().string() + "_%04d.png")).string();
  const std::string video = (p.parent_path() / (p.stem().string() + ".mp4")).string();
  const std::string tmp = video + ".tmp.mp4";
  const std::string command = "ffmpeg -y -loglevel error -framerate 30 -i '" + pattern +
                              "' -frames:v " + std::to_string(count) +
                              " -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" + tmp + "'";
  if (std::system(command.c_str()) != 0) {
    std::filesystem::remove(tmp);
    return {};
  }
  std::filesystem::rename(tmp, video);
  return video;
}

}  // namespace

std::string picture_path(const std::string& out, std::uint64_t index, std::uint64_t count) {
  if (count == 1) return out;
  const std::filesystem::path p(out);
  char number[32];
  std::snprintf(number, sizeof number, "_%04llu", (unsigned long long)index);
  return (p.parent_path() / (p.stem().string() + number + p.extension().string())).string();
}

RenderResult render_scene(const Scene& scene, const RenderOptions& options) {
  if (options.out.empty()) throw std::runtime_error("render: no output file (--out FILE.png)");
  if (options.frames < 1) throw std::runtime_error("render: --frames must be at least 1");
  const std::uint64_t every = options.every ? options.every : options.frames;
  const std::uint64_t count = options.frames / every;
  if (count == 0)
    throw std::runtime_error("render: --every " + std::to_string(every) +
                             " is more than --frames " + std::to_string(options.frames) +
                             ": no picture would be made");
  HeadlessContext context(options.width, options.height);
  Renderer renderer;
  FrameClock clock(frame_rate_hz(scene, options.settings));  // the same pictures every time
  ViewSession session(scene, options.settings, clock);
  session.structure = options.structure;
  session.colour = options.colour;

  RenderResult r;
  r.gl = gl_description();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t f = 1; f <= options.frames; ++f) {
    session.begin_frame();
    if (!session.failure.empty()) throw std::runtime_error(session.failure);
    const std::uint64_t cycle = session.cycle();
    clock.next();
    session.end_frame();
    const auto d0 = std::chrono::steady_clock::now();
    renderer.draw(session.draw_list(), view_matrix(session.camera),
                  projection_matrix(session.camera, double(options.width) / options.height),
                  options.width, options.height);
    context.finish();
    r.draw_s += seconds_since(d0);
    if (f % every == 0) {
      r.pictures.push_back(picture_path(options.out, r.pictures.size() + 1, count));
      write_png(r.pictures.back(), context.read());
    }
    r.cycles = cycle;
  }
  session.begin_frame();  // the last batch
  if (!session.failure.empty()) throw std::runtime_error(session.failure);
  r.frames = options.frames;
  r.wall_s = seconds_since(t0);
  r.simulate_s = session.simulation_seconds();
  if (options.video && count > 1) r.video = make_video(options.out, count);
  return r;
}

}  // namespace tsg

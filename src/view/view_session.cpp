#include "view/view_session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "scene/scene_topology.h"
#include "session/scene_backend.h"

namespace tsg {
namespace {

std::vector<TensegrityParams> scene_params(const Scene& scene) {
  std::vector<TensegrityParams> p;
  for (const SceneObject& o : scene.objects) p.push_back(o.params);
  return p;
}

// The session's own hands (if any) with their device, then the guests'.
std::vector<HandsUser> with_own(TrackingSource* own, HapticDevice* device,
                                std::vector<HandsUser> guests) {
  if (own) guests.insert(guests.begin(), HandsUser{own, device, ""});
  return guests;
}

}  // namespace

double frame_rate_hz(const Scene& scene, const ViewSettings& settings) {
  if (settings.frame_rate_hz > 0) return settings.frame_rate_hz;
  return settings.hands.empty() ? 60 : scene.hands.frame_rate_hz;
}

ViewSession::ViewSession(const Scene& scene, ViewSettings settings, const Clock& clock,
                         std::unique_ptr<TrackingSource> hands, std::vector<HandsUser> guests)
    : params(scene_params(scene)),
      settings_(std::move(settings)),
      hands_(hands ? std::move(hands) : open_tracking_source(settings_.hands)),
      mouse_hand_(dynamic_cast<PointerSource*>(hands_.get())),
      device_(open_haptic_device(settings_.haptic_device)),
      live_(scene, scene_backend(scene, settings_.backend), clock,
            with_own(hands_.get(), device_.get(), std::move(guests))),
      pacer_(clock, 1 / frame_rate_hz(scene, settings_), settings_.cycles_per_frame) {
  state_ = live_.simulation().state();
  reset_view();
}

void ViewSession::reset_view() { camera = frame_points(scene().system.nodes.position); }

void ViewSession::reset_simulation() {
  live_.finish();
  stop_recording();
  grab_.reset();
  live_.reset();
  pacer_.restart();
  params = scene_params(scene());
  state_ = live_.simulation().state();
  cycle_ = 0;
  failure.clear();
}

bool ViewSession::begin_frame() {
  if (!settings_.wait_for_batch && !live_.ready()) return false;
  last_batch_cycles_ = 0;
  try {
    live_.finish();
  } catch (const NumericalError& e) {
    failure = e.what();
    paused = true;
  }
  if (!failure.empty()) return true;
  last_batch_cycles_ = cycles_in_flight_;
  if (cycles_in_flight_ && live_.last_batch_seconds() > 0) {
    cycles_per_second_ = double(cycles_in_flight_) / live_.last_batch_seconds();
    simulation_seconds_ += live_.last_batch_seconds();
  }
  cycles_in_flight_ = 0;
  Simulation& sim = live_.simulation();
  if (HandsRun* hands = live_.hands()) {
    for (std::string& e : hands->events()) hand_events.push_back(std::move(e));
    hands->events().clear();
  }
  if (sim.cycle() != cycle_ || frame_ == 0) {
    state_ = sim.state();
    cycle_ = sim.cycle();
    if (recording_) recording_->frame(scene().system, state_, cycle_);
  }
  return true;
}

void ViewSession::end_frame(std::uint64_t most) {
  ++frame_;
  pacer_.set_cycles_per_frame(settings_.cycles_per_frame);
  if (failure.empty() && !paused) {
    if (settings_.keep_frame_rate && cycles_per_second_ > 0)
      most = std::min(most, std::max(std::uint64_t(1),
                                     std::uint64_t(cycles_per_second_ * pacer_.frame_period_s())));
    cycles_in_flight_ = pacer_.tick(most).cycles;
  } else {  // a pause owes nothing when it ends; a step is one frame's cycles
    pacer_.restart();
    cycles_in_flight_ = failure.empty() && step_ ? settings_.cycles_per_frame : 0;
  }
  step_ = false;
  live_.start(cycles_in_flight_);
}

DrawList ViewSession::draw_list() const {
  DrawList d = make_draw_list(
      scene().system, state_, node_colours(scene(), state_, colour), structure,
      colour == ColourBy::strain && structure ? spring_strains(scene().system, state_)
                                              : std::vector<double>{});
  if (const auto g = grabbed()) {
    const Vec3d x = state_.position[g->first], t = g->second;
    const float r = float(scene().system.nodes.radius[g->first]);
    d.spheres.push_back({float(x.x), float(x.y), float(x.z), 1.25f * r});
    d.sphere_colours.push_back(grab_colour);
    d.spheres.push_back({float(t.x), float(t.y), float(t.z), 0.3f * r});
    d.sphere_colours.push_back(grab_colour);
    d.line_ends.push_back({float(x.x), float(x.y), float(x.z)});
    d.line_ends.push_back({float(t.x), float(t.y), float(t.z)});
    d.line_colours.insert(d.line_colours.end(), 2, grab_colour);
  }
  return d;
}

std::optional<std::pair<std::uint32_t, Vec3d>> ViewSession::grabbed() const {
  if (!grab_) return std::nullopt;
  return std::pair{grab_->node, grab_->target};
}

std::optional<std::uint32_t> ViewSession::pick(double x, double y, int width, int height) const {
  const Ray ray = pixel_ray(camera, x, y, width, height);
  const Nodes& nodes = scene().system.nodes;
  double best = std::numeric_limits<double>::infinity();
  std::optional<std::uint32_t> hit;
  for (std::uint32_t i = 0; i < nodes.size(); ++i) {
    if (nodes.kind[i] != NodeKind::particle) continue;
    const Vec3d c = state_.position[i] - ray.origin;
    const double b = dot(c, ray.direction);
    const double disc = b * b - dot(c, c) + nodes.radius[i] * nodes.radius[i];
    if (disc < 0) continue;
    const double t = b - std::sqrt(disc);
    if (t > 0 && t < best) best = t, hit = i;
  }
  return hit;
}

// Moves the grab's trap to the point under the mouse in the plane through the grabbed node
// that faces the camera.
void ViewSession::pull(double x, double y, int width, int height) {
  const Ray ray = pixel_ray(camera, x, y, width, height);
  const Vec3d f = camera.forward();
  const double t = dot(state_.position[grab_->node] - ray.origin, f) / dot(ray.direction, f);
  grab_->target = ray.origin + ray.direction * t;
  live_.simulation().move_trap(grab_->trap, grab_->target);
}

// The mouse hand's index tip (or pinch point) goes to the point under the mouse in the plane
// through the camera's target that faces the camera.
void ViewSession::move_mouse_hand(double x, double y, int width, int height, bool pressed) {
  const Ray ray = pixel_ray(camera, x, y, width, height);
  const Vec3d f = camera.forward();
  const double t = dot(camera.target - ray.origin, f) / dot(ray.direction, f);
  const HandConfig& c = scene().hands.hand;
  mouse_hand_->set((ray.origin + ray.direction * t - c.origin) * (1.0 / c.scale), pressed);
}

void ViewSession::handle(const InputEvent& e, int width, int height) {
  if (hand_mode && mouse_hand_ && e.type != InputType::scroll && e.type != InputType::key) {
    if (e.type == InputType::press && e.button == MouseButton::left) hand_pressed_ = true;
    if (e.type == InputType::release) hand_pressed_ = false;
    if (e.type != InputType::release) mouse_x_ = e.x, mouse_y_ = e.y;
    move_mouse_hand(mouse_x_, mouse_y_, width, height, hand_pressed_);
    return;
  }
  switch (e.type) {
    case InputType::press:
      mouse_x_ = e.x, mouse_y_ = e.y;
      if (e.button == MouseButton::left) {
        if (const auto node = pick(e.x, e.y, width, height)) {
          const std::uint32_t id = scene().system.nodes.object[*node];
          for (std::size_t k = 0; k < scene().objects.size(); ++k)
            if (scene().objects[k].nodes.id == id) selected = k;
          grab_ = Grab{
              *node,
              live_.simulation().add_trap(*node, state_.position[*node], settings_.trap_stiffness),
              state_.position[*node]};
          return;
        }
      }
      dragging_ = e.button;
      return;
    case InputType::move:
      if (grab_)
        pull(e.x, e.y, width, height);
      else if (dragging_ == MouseButton::left)
        camera.orbit(e.x - mouse_x_, e.y - mouse_y_);
      else if (dragging_ == MouseButton::right)
        camera.pan(e.x - mouse_x_, e.y - mouse_y_, height);
      mouse_x_ = e.x, mouse_y_ = e.y;
      return;
    case InputType::release:
      if (grab_) live_.simulation().remove_trap(grab_->trap);
      grab_.reset();
      dragging_.reset();
      return;
    case InputType::scroll: camera.zoom(e.x); return;
    case InputType::key:
      switch (e.key) {
        case 'a': structure = !structure; break;
        case 'c': colour = next(colour); break;
        case ' ': paused = !paused; break;
        case 's': step(); break;
        case 'r': reset_view(); break;
        case 'x': reset_simulation(); break;
        case 't': recording() ? stop_recording() : (void)start_recording(); break;
        case 'h': hand_mode = mouse_hand_ && !hand_mode; break;
        default: break;
      }
      return;
  }
}

std::string ViewSession::output_path(const std::string& what, const std::string& extension) {
  std::filesystem::create_directories(settings_.out_dir);
  const std::string stem = scene().file.stem().string();
  for (;;) {
    const std::filesystem::path p = std::filesystem::path(settings_.out_dir) /
                                    (stem + "_" + what + "_" + std::to_string(++outputs_) +
                                     extension);
    if (!std::filesystem::exists(p)) return p.string();
  }
}

std::string ViewSession::start_recording() {
  if (!recording_) {
    // Extended XYZ: a frame per frame drawn, each with its own cycle and time.
    const std::string path = output_path("recording", ".xyz");
    const Topology topology = scene_topology(scene());
    recording_ = open_trajectory(path, topology, 1, cycle_);
    write_topology_files(path, scene().system, topology);
  }
  return recording_->path();
}

void ViewSession::stop_recording() {
  if (!recording_) return;
  recording_->commit();
  recording_.reset();
}

}  // namespace tsg

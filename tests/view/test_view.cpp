// The viewer as a person uses it (under Xvfb: ./tsg test starts one when there is no display),
// the headless renderer against a stored picture, and the panel's code path for live changes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include "backends/registry.h"
#include "session/live_parameters.h"
#include "session/scene_run.h"
#include "view/annotations.h"
#include "view/events.h"
#include "view/headless.h"
#include "view/image.h"
#include "view/render.h"
#include "view/renderer.h"
#include "view/scale_bar.h"
#include "view/video.h"
#include "view/viewer.h"

namespace tsg {
namespace {

// A short free filament (3 sections of 5), no load, no temperature: it stays where it is
// unless pulled.
const char* filament_scene = R"(
[environment]
drag = 0.05
temperature = 0

[[object]]
name = "filament"
type = "tensegrity"
n_sections = 3
section_length = 5
bridge = 1
origin = [0, 0, 0]
direction = [1, 0, 0]
)";

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("tsg_view_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

bool is_background(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(p[c]) - int(std::lround(255 * background_colour[c]))) > 1) return false;
  return true;
}

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

constexpr int width = 480, height = 270;

ViewerResult view(const Scene& scene, std::uint64_t frames, const std::string& events,
                  const std::string& screenshot = "") {
  ViewerOptions o;
  o.width = width, o.height = height;
  o.frames = frames;
  o.screenshot = screenshot;
  o.events = parse_events(events, "events");
  return run_viewer(scene, o);
}

// Pixel distance from q to the nearest projected particle centre, less that particle's radius
// on screen.
double gap_to_particles(const Scene& scene, const ViewerResult& r, std::array<double, 2> q) {
  double gap = 1e300;
  const double px = r.camera.pixel_size(r.height);
  for (std::uint32_t i = 0; i < scene.system.nodes.size(); ++i) {
    if (scene.system.nodes.kind[i] != NodeKind::particle) continue;
    const auto p = project(r.camera, r.state.position[i], r.width, r.height);
    gap = std::min(gap, std::hypot(p->at(0) - q[0], p->at(1) - q[1]) -
                            scene.system.nodes.radius[i] / px);
  }
  return gap;
}

TEST(Events, ParseTheDocumentedFormat) {
  const auto e = parse_events(
      "# a drag\n2 press 10 20\n3 move 15.5 20   # half a pixel\n\n4 release\n5 key A\n"
      "5 key space\n6 scroll -2\n7 press 1 2 right\n",
      "e.txt");
  ASSERT_EQ(e.size(), 7u);
  EXPECT_EQ(e[0].type, InputType::press);
  EXPECT_EQ(e[0].frame, 2u);
  EXPECT_EQ(e[1].x, 15.5);
  EXPECT_EQ(e[3].key, 'a');
  EXPECT_EQ(e[4].key, ' ');
  EXPECT_EQ(e[5].x, -2);
  EXPECT_EQ(e[6].button, MouseButton::right);
  auto message = [](const std::string& text) {
    try {
      parse_events(text, "e.txt");
    } catch (const std::runtime_error& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("1 press 10\n"), "e.txt:1: 'press' needs two pixel coordinates");
  EXPECT_EQ(message("1 key a\n2 jump\n"),
            "e.txt:2: unknown event 'jump' (press, move, release, "
            "scroll, key)");
  EXPECT_EQ(message("5 release\n4 release\n"), "e.txt:2: frame 4 comes after frame 5");
  EXPECT_EQ(message("1 key F1\n"), "e.txt:1: unknown key 'F1' (a letter, a digit or space)");
  // A negative frame is refused, not read as 2^64 - 1; a huge word is not echoed whole.
  EXPECT_EQ(message("-1 press 1 2\n"),
            "e.txt:1: expected a frame number (0, 1, 2, ...) first, got '-1'");
  EXPECT_LT(message("1 " + std::string(2000000, 'x') + "\n").size(), 200u);
}

// Event files with random words: each parses or gives one error naming file and line.
TEST(Events, MutatedFilesParseOrNameTheirLine) {
  const std::vector<std::string> words = {"1",
                                          "-1",
                                          "99999999999999999999",
                                          "press",
                                          "move",
                                          "release",
                                          "scroll",
                                          "key",
                                          "a",
                                          "10",
                                          "2.5",
                                          "nan",
                                          "right",
                                          "#",
                                          "x",
                                          "1e400",
                                          "18446744073709551616"};
  std::mt19937 rng(19);
  int refused = 0;
  for (int k = 0; k < 400; ++k) {
    std::string text;
    for (int line = 0; line < 4; ++line) {
      text += std::to_string(line);
      for (std::size_t w = rng() % 5; w > 0; --w) text += " " + words[rng() % words.size()];
      text += "\n";
    }
    try {
      parse_events(text, "e.txt");
    } catch (const std::runtime_error& e) {
      ++refused;
      EXPECT_EQ(std::string(e.what()).rfind("e.txt:", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(refused, 100);
}

TEST(Appearance, ColoursAndWhatIsDrawn) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  NodeState state{scene.system.nodes.position, scene.system.nodes.velocity};
  // At rest: no strain, no speed (the low end of the map, blue: not white, which the springs'
  // lines hid).
  for (const Rgb& c : node_colours(scene, state, ColourBy::strain)) EXPECT_EQ(c, diverging(0));
  for (const Rgb& c : node_colours(scene, state, ColourBy::speed)) EXPECT_EQ(c, diverging(0));
  // A node pulled 0.1 diameters along the axis: its springs are strained, it turns from blue
  // towards white (2.5 %) and red (5 %).
  const std::uint32_t end = scene.objects[0].nodes.particles.back();
  state.position[end] = state.position[end] + Vec3d{0.1, 0, 0};
  state.velocity[end] = {0, 0.01, 0};
  const Rgb strained = node_colours(scene, state, ColourBy::strain)[end];
  EXPECT_GT(strained[0], diverging(0)[0] + 0.3f);  // away from blue (red 0.23)
  EXPECT_EQ(node_colours(scene, state, ColourBy::speed)[end], diverging(1));

  const auto colours = node_colours(scene, state, ColourBy::object);
  const DrawList particles = make_draw_list(scene.system, state, colours, false);
  const DrawList all = make_draw_list(scene.system, state, colours, true);
  EXPECT_EQ(particles.spheres.size(), 15u);
  EXPECT_TRUE(particles.line_ends.empty());
  EXPECT_EQ(all.spheres.size(), scene.system.nodes.size());
  EXPECT_EQ(all.line_ends.size(), 2 * scene.system.springs.size());
  EXPECT_EQ(all.line_colours, std::vector<Rgb>(all.line_ends.size(), spring_colour));
  // In the strain mode the springs show their own strain: the pulled node's are the reddest.
  const DrawList strain = make_draw_list(scene.system, state, colours, true,
                                         spring_strains(scene.system, state));
  for (std::size_t k = 0; k < scene.system.springs.size(); ++k) {
    const Spring& s = scene.system.springs[k];
    const Rgb c = strain.line_colours[2 * k];
    if (s.a == end || s.b == end)
      EXPECT_GT(c[0], diverging(0)[0] + 0.2f) << "spring " << k;  // towards white and red
    else
      EXPECT_EQ(c, diverging(0)) << "spring " << k;
  }

  // Every mode has a legend: objects by name, the others as a colour bar with labels.
  const Legend objects = legend(scene, state, ColourBy::object);
  ASSERT_EQ(objects.swatches.size(), 1u);
  EXPECT_EQ(objects.swatches[0].second, "filament #0");
  EXPECT_EQ(objects.swatches[0].first, colours[end]);
  // More objects than fit: one row per name with its count (a swarm).
  Scene swarm = scene;
  for (int k = 1; k < 9; ++k) swarm.objects.push_back(scene.objects[0]);
  swarm.objects.back().name = "other";
  const Legend names = legend(swarm, state, ColourBy::object);
  ASSERT_EQ(names.swatches.size(), 2u);
  EXPECT_EQ(names.swatches[0].second, "filament \u00d7 8");
  EXPECT_EQ(names.swatches[1].second, "other");
  EXPECT_EQ(names.more, 0u);
  const Legend strains = legend(scene, state, ColourBy::strain);
  EXPECT_EQ(strains.ramp.front(), diverging(0));
  EXPECT_EQ(strains.ramp.back(), diverging(1));
  EXPECT_EQ(strains.ramp_labels[2], ">= 5 %");
  EXPECT_EQ(legend(scene, state, ColourBy::speed).ramp_labels[2], "0.01");  // the fastest
  EXPECT_TRUE(legend(scene, state, ColourBy::b_factor).ramp.empty());       // none here
}

TEST(Camera, ProjectionAndPixelRayAgree) {
  Camera c = frame_points({{0, 0, 0}, {10, 4, -3}});
  c.orbit(40, -25);
  c.pan(12, 7, 300);
  const Vec3d p{3, 1, -1};
  const auto q = project(c, p, 400, 300);
  ASSERT_TRUE(q);
  const Ray ray = pixel_ray(c, q->at(0), q->at(1), 400, 300);
  const Vec3d d = p - ray.origin;
  EXPECT_LT(norm(d - ray.direction * dot(d, ray.direction)), 1e-9);  // p lies on the ray
  EXPECT_FALSE(project(c, c.eye() - c.forward(), 400, 300));         // behind the eye
}

TEST(ScaleBar, RoundLengthsWithPrefixes) {
  const ScaleBar b = scale_bar(24e-9, 100);  // 24 nm per pixel, at most 100 pixels: 2 µm
  EXPECT_EQ(b.label, "2 \u00b5m");
  EXPECT_NEAR(b.pixels, 2e-6 / 24e-9, 1e-9);
  EXPECT_EQ(scale_bar(1, 120).label, "100 m");
  EXPECT_EQ(scale_bar(1e-3, 60).label, "50 mm");
  EXPECT_EQ(si_quantity(3.214e-12, "N"), "3.21 pN");
  EXPECT_EQ(si_quantity(2.5e-5, "m/s"), "25 \u00b5m/s");
  EXPECT_EQ(si_quantity(0, "N"), "0 N");
}

// The panel applies a change through set_object_parameter on the idle simulation: the constant
// is the new one from the next cycle, the cycle count and the state carry on.
TEST(Controls, ParameterChangeLandsBetweenTwoCycles) {
  const Scene scene = parse_scene(std::string(filament_scene) +
                                      "[object.load]\nend_particles = 5\nforce = [0, 1e-3, 0]\n",
                                  "filament.toml");
  SceneRun changed(scene, make_backend("cpu")), same(scene, make_backend("cpu"));
  changed.advance(50);
  same.advance(50);
  const NodeState before = changed.simulation().state();
  const ObjectParameter& k_ap = live_parameters()[2];
  ASSERT_STREQ(k_ap.name, "k_ap");
  set_object_parameter(changed.simulation(), {scene.objects[0].nodes.id}, k_ap, 0.4);
  EXPECT_EQ(changed.simulation().cycle(), 50u);  // no restart
  EXPECT_EQ(changed.simulation().state().position, before.position);
  std::size_t ends = 0;
  for (const Spring& s : changed.simulation().system().springs)
    if (s.role_a == SpringRole::anchor_particle) {
      EXPECT_EQ(s.k_a, 0.4);
      ++ends;
    }
  EXPECT_EQ(ends, tensegrity_counts(scene.objects[0].params).anchor_particle);

  changed.advance(1);
  same.advance(1);
  EXPECT_NE(changed.simulation().state().position, same.simulation().state().position);
  EXPECT_THROW(set_object_parameter(changed.simulation(), {0}, k_ap, -1), ParameterError);
}

// The viewer with particle hands (no window needed: the session is what the window drives):
// a procedural push is drawn as particles, presses the filament and reports its lost tracking.
TEST(ViewSession, HandsAreDrawnAndFeelWhatTheyPress) {
  const Scene scene = load_scene(std::string(TSG_EXAMPLES_DIR) + "/hands_push.toml");
  ViewSettings settings;
  settings.hands = "procedural:push";
  settings.haptic_device = "sim";
  settings.cycles_per_frame = 100;
  FrameClock clock(frame_rate_hz(scene, settings));
  ViewSession session(scene, settings, clock);
  const std::size_t hand_nodes = session.scene().system.nodes.size() - scene.system.nodes.size();
  EXPECT_GT(hand_nodes, 50u);
  EXPECT_EQ(session.draw_list().spheres.size(), session.scene().system.particle_count());
  int pressed = 0;
  for (int frame = 0; frame < 300; ++frame) {
    session.begin_frame();
    if (session.hands_frame())
      pressed += session.hands_frame()->hands[1]->sites[index_site].command.pressure > 0;
    clock.next();
    session.end_frame();
  }
  session.begin_frame();
  EXPECT_GT(pressed, 30);
  ASSERT_FALSE(session.hand_events.empty());
  EXPECT_NE(session.hand_events[0].find("tracking lost"), std::string::npos)
      << session.hand_events[0];
  EXPECT_EQ(session.hands_frame()->commands_sent, 6u);
}

// The mouse as a stand-in hand: in hand mode (key h) the index tip goes where the mouse points,
// in the plane through the camera's target.
TEST(ViewSession, MouseHandGoesWhereTheMousePoints) {
  const Scene scene = parse_scene(std::string(filament_scene) + "[hands]\nscale = 100\n",
                                  "filament.toml");
  ViewSettings settings;
  settings.hands = "mouse";
  FrameClock clock(frame_rate_hz(scene, settings));
  ViewSession session(scene, settings, clock);
  ASSERT_TRUE(session.has_mouse_hand());
  session.begin_frame();
  session.handle({0, InputType::key, 0, 0, MouseButton::left, 'h'}, width, height);
  EXPECT_TRUE(session.hand_mode);
  const double x = 0.5 * width + 60, y = 0.5 * height - 40;
  session.handle({0, InputType::move, x, y, MouseButton::left, 0}, width, height);
  const Ray ray = pixel_ray(session.camera, x, y, width, height);
  const Vec3d f = session.camera.forward();
  const Vec3d point = ray.origin + ray.direction * (dot(session.camera.target - ray.origin, f) /
                                                    dot(ray.direction, f));
  for (int frame = 0; frame < 3; ++frame) {
    clock.next();
    session.end_frame();
    session.begin_frame();
  }
  const Nodes& n = session.scene().system.nodes;
  double nearest = 1e300;
  for (std::uint32_t i = std::uint32_t(scene.system.nodes.size()); i < n.size(); ++i)
    nearest = std::min(nearest, norm(session.state().position[i] - point));
  // The index tip's lowest point is at the pointer: its centre is one tip radius (0.7) above.
  EXPECT_LT(nearest, 0.75);
  EXPECT_GT(norm(point), 5.0) << "the pointer moved the hand away from the origin";
}

// The session's clock paces the simulation: a frame period of the clock runs cycles_per_frame
// cycles, a still clock none, a late frame the frames it missed (at most four), and a pause or a
// step owes nothing afterwards.
TEST(ViewSession, TheClockPacesTheSimulation) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  ViewSettings settings;
  settings.cycles_per_frame = 10;
  FrameClock clock(frame_rate_hz(scene, settings));
  ViewSession session(scene, settings, clock);
  const auto frame = [&](std::uint64_t periods) {
    session.begin_frame();
    clock.next(periods);
    session.end_frame();
    session.begin_frame();
    return session.cycle();
  };
  EXPECT_EQ(frame(1), 10u);
  EXPECT_EQ(frame(0), 10u);
  EXPECT_EQ(frame(3), 40u);
  EXPECT_EQ(frame(1000), 80u);
  session.paused = true;
  EXPECT_EQ(frame(50), 80u);
  session.step();
  EXPECT_EQ(frame(5), 90u);
  session.paused = false;
  EXPECT_EQ(frame(1), 100u);
}

TEST(Controls, StiffnessRaisesRigidityAndCanCrossTheStabilityLimit) {
  TensegrityParams p;
  p.n_sections = 4;
  p.section_length = 5;
  const Units units = microtubule_units();
  const ObjectPrediction soft = predict(p, units);
  p.k_ap = 0.4;
  const ObjectPrediction stiff = predict(p, units);
  EXPECT_GT(stiff.ei_sim, 1.5 * soft.ei_sim);
  EXPECT_NEAR(stiff.ei_si, units.flexural_rigidity_si(stiff.ei_sim), 1e-12 * stiff.ei_si);
  Environment thesis;
  thesis.drag = 0.05;
  EXPECT_TRUE(is_stable(soft, thesis));
  p.k_ap = p.k_aa = 10;
  EXPECT_FALSE(is_stable(predict(p, units), thesis));
  Environment overdamped = thesis;  // its step is implicit in the springs: no limit
  overdamped.dynamics = "overdamped";
  EXPECT_TRUE(is_stable(predict(p, units), overdamped));
}

TEST(Viewer, ScreenshotShowsParticlesWhereTheCameraProjectsThem) {
  if (!have_display()) GTEST_SKIP() << "no display (DISPLAY unset); ./tsg test starts Xvfb";
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  const std::string hidden = (dir / "hidden.png").string(), shown = (dir / "shown.png").string();
  const ViewerResult r = view(scene, 3, "", hidden);
  const ViewerResult s = view(scene, 3, "0 key a\n", shown);  // anchors and springs on
  const Image a = read_png(hidden), b = read_png(shown);
  ASSERT_EQ(a.width, width);
  ASSERT_EQ(a.height, height);

  int particles = 0;
  for (std::uint32_t i = 0; i < scene.system.nodes.size(); ++i) {
    if (scene.system.nodes.kind[i] != NodeKind::particle) continue;
    const auto p = project(r.camera, r.state.position[i], width, height);
    ASSERT_TRUE(p);
    EXPECT_FALSE(is_background(a, int(p->at(0)), int(p->at(1)))) << "particle " << i;
    ++particles;
  }
  EXPECT_EQ(particles, 15);
  // Away from every particle the picture is background.
  int empty = 0;
  for (int y = 2; y < height; y += 8)
    for (int x = 2; x < width; x += 8)
      if (gap_to_particles(scene, r, {x + 0.5, y + 0.5}) > 2) {
        EXPECT_TRUE(is_background(a, x, y)) << x << "," << y;
        ++empty;
      }
  EXPECT_GT(empty, 1000);
  // Anchors clear of the particles: background until shown.
  int anchors = 0, seen = 0;
  for (std::uint32_t i = 0; i < scene.system.nodes.size(); ++i) {
    if (scene.system.nodes.kind[i] != NodeKind::anchor) continue;
    const auto p = project(s.camera, s.state.position[i], width, height);
    if (gap_to_particles(scene, r, *p) < 4) continue;
    ++anchors;
    EXPECT_TRUE(is_background(a, int(p->at(0)), int(p->at(1)))) << "anchor " << i;
    seen += !is_background(b, int(p->at(0)), int(p->at(1)));
  }
  EXPECT_GE(anchors, 4);
  EXPECT_EQ(seen, anchors);
  std::filesystem::remove_all(dir);
}

// Press on the middle particle, drag 100 pixels to the right over 20 frames and hold: the
// particle follows through the trap spring, to the camera's right.
TEST(Viewer, ReplayedDragPullsTheParticleInTheDragDirection) {
  if (!have_display()) GTEST_SKIP() << "no display (DISPLAY unset); ./tsg test starts Xvfb";
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const std::uint32_t node = scene.objects[0].nodes.particles[7];
  const Camera camera = frame_points(scene.system.nodes.position);  // the viewer's reset view
  const auto p = project(camera, scene.system.nodes.position[node], width, height);
  std::string events = "1 press " + std::to_string(p->at(0)) + " " + std::to_string(p->at(1)) +
                       "\n";
  for (int k = 1; k <= 20; ++k)
    events += std::to_string(1 + k) + " move " + std::to_string(p->at(0) + 5 * k) + " " +
              std::to_string(p->at(1)) + "\n";
  const ViewerResult pulled = view(scene, 60, events);
  const ViewerResult idle = view(scene, 60, "");
  const Vec3d moved = pulled.state.position[node] - scene.system.nodes.position[node];
  const Vec3d still = idle.state.position[node] - scene.system.nodes.position[node];
  EXPECT_EQ(pulled.cycle, idle.cycle);
  EXPECT_LT(norm(still), 1e-6);
  EXPECT_GT(dot(moved, camera.right()), 1.0)
      << "moved " << moved.x << " " << moved.y << " " << moved.z;
  EXPECT_LT(std::abs(dot(moved, camera.up())), 0.3 * dot(moved, camera.right()));
  ASSERT_TRUE(pulled.grabbed);  // still held: the panel-free picture shows it (ViewSession test)
  EXPECT_EQ(pulled.grabbed->first, node);
  EXPECT_FALSE(idle.grabbed);
}

// The grabbed particle is drawn highlighted (a larger sphere in grab_colour around it) with its
// trap spring: a line to a small sphere at the point it is pulled to; released, both go.
TEST(ViewSession, TheGrabbedParticleAndItsTrapAreHighlighted) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  FrameClock clock(60);
  ViewSession s(scene, ViewSettings{}, clock);
  const std::uint32_t node = scene.objects[0].nodes.particles[7];
  const auto p = project(s.camera, scene.system.nodes.position[node], width, height);
  const std::size_t spheres = s.draw_list().spheres.size();
  s.begin_frame();
  s.handle({0, InputType::press, p->at(0), p->at(1), MouseButton::left, 0}, width, height);
  s.handle({0, InputType::move, p->at(0) + 40, p->at(1), MouseButton::left, 0}, width, height);
  ASSERT_TRUE(s.grabbed());
  const DrawList d = s.draw_list();
  ASSERT_EQ(d.spheres.size(), spheres + 2);
  const Vec3d x = scene.system.nodes.position[node], target = s.grabbed()->second;
  EXPECT_GT(dot(target - x, s.camera.right()), 1.0);  // pulled to the right
  const auto& halo = d.spheres[spheres];
  EXPECT_NEAR(halo[0], x.x, 1e-6);
  EXPECT_GT(halo[3], scene.system.nodes.radius[node]);
  EXPECT_EQ(d.sphere_colours[spheres], grab_colour);
  EXPECT_NEAR(d.spheres[spheres + 1][0], target.x, 1e-5);
  ASSERT_EQ(d.line_ends.size(), 2u);  // the trap spring alone (structure hidden)
  EXPECT_EQ(d.line_colours, std::vector<Rgb>(2, grab_colour));
  s.handle({0, InputType::release, 0, 0, MouseButton::left, 0}, width, height);
  EXPECT_FALSE(s.grabbed());
  EXPECT_EQ(s.draw_list().spheres.size(), spheres);
  s.end_frame();
  s.begin_frame();
}

// The panel at the right edge fits the window from 1024 x 600 up: nothing sticks out at the side
// (text wraps: the content is no wider than the panel) or below (it scrolls), with the hands'
// section, the longest, open.
TEST(Viewer, PanelFitsSmallWindowsAndScrolls) {
  if (!have_display()) GTEST_SKIP() << "no display (DISPLAY unset); ./tsg test starts Xvfb";
  const Scene scene = load_scene(std::string(TSG_EXAMPLES_DIR) + "/hands_pinch.toml");
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1024, 600}, {1280, 720}}) {
    ViewerOptions o;
    o.width = w, o.height = h;
    o.frames = 4;
    o.settings.hands = "procedural:pinch";
    o.settings.cycles_per_frame = 1;
    const ViewerResult r = run_viewer(scene, o);
    const Panel::Layout& p = r.panel;
    EXPECT_GE(p.x, 0) << w << "x" << h;
    EXPECT_GE(p.y, 0);
    EXPECT_LE(p.x + p.width, float(r.width)) << w << "x" << h;
    EXPECT_LE(p.y + p.height, float(r.height)) << w << "x" << h;
    EXPECT_EQ(p.scroll_max_x, 0) << "content wider than the panel at " << w << "x" << h;
    if (h == 600) {
      EXPECT_GT(p.scroll_max_y, 0) << "the hands' section does not fit: it scrolls";
    }
  }
}

// Key t starts a recording and stops it: one XYZ frame per frame drawn in between, and the
// file appears only when the recording stops.
TEST(Viewer, KeyTRecordsATrajectory) {
  if (!have_display()) GTEST_SKIP() << "no display (DISPLAY unset); ./tsg test starts Xvfb";
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  ViewerOptions o;
  o.width = width, o.height = height;
  o.frames = 6;
  o.settings.out_dir = dir.string();
  o.events = parse_events("0 key t\n4 key t\n", "events");
  run_viewer(scene, o);
  std::ifstream in(dir / "filament_recording_1.xyz");
  ASSERT_TRUE(in) << "no recording";
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 4 * (scene.system.nodes.size() + 2));  // frames 1 ... 4
  std::filesystem::remove_all(dir);
}

// Constants far past the stability limit blow the filament up: the viewer pauses on the last
// good state instead of closing.
TEST(Viewer, ANumericalFailurePausesOnTheLastGoodState) {
  if (!have_display()) GTEST_SKIP() << "no display (DISPLAY unset); ./tsg test starts Xvfb";
  std::string text = filament_scene;
  text +=
      "k_pp = 20\nk_aa = 20\nk_ap = 20\n[object.load]\nend_particles = 5\nforce = [0, 1e-3, 0]\n";
  const Scene scene = parse_scene(text, "unstable.toml");
  const ViewerResult r = view(scene, 200, "");
  EXPECT_EQ(r.frames, 200u);
  EXPECT_LT(r.cycle, 1990u);  // it stopped early
  for (const Vec3d& x : r.state.position) EXPECT_TRUE(is_finite(x));
  EXPECT_EQ(r.panel.scroll_max_x, 0);  // the failure's message wraps in the panel
}

TEST(Viewer, NoDisplayIsAClearError) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  ::unsetenv("DISPLAY");
  try {
    view(scene, 1, "");
    ADD_FAILURE() << "no error";
  } catch (const DisplayError& e) {
    EXPECT_NE(std::string(e.what()).find("no display"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tsg render"), std::string::npos) << e.what();
  }
  if (!saved.empty()) ::setenv("DISPLAY", saved.c_str(), 1);
}

// The headless renderer against tests/fixtures/view_filament.png (made by this test with
// TSG_UPDATE_REFERENCE=1, which is refused when CI is set). llvmpipe rasterises
// deterministically; what may change between Mesa versions is the rounding of shader
// arithmetic, which moves sphere edges by a pixel and shading by a level or two. So: a pixel
// differs when a channel differs by more than 24 of 255, and at most 1 % of the pixels may differ
// (a wrong camera, a missing sphere, wrong colours or lost depth order all change far more: the
// filament covers about 10 %).
TEST(Render, HeadlessPictureMatchesTheReference) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.out = (dir / "filament.png").string();
  o.width = 240, o.height = 135;
  o.frames = 2;
  o.structure = true;
  o.overlay = false;  // the scene alone (the overlay has tests of its own)
  const RenderResult r = render_scene(scene, o);
  ASSERT_EQ(r.pictures, std::vector<std::string>{o.out});
  const std::string reference = std::string(TSG_FIXTURES_DIR) + "/view_filament.png";
  if (std::getenv("TSG_UPDATE_REFERENCE")) {
    // In CI the reference is what the picture is checked against, never what it is made from.
    ASSERT_EQ(std::getenv("CI"), nullptr)
        << "TSG_UPDATE_REFERENCE is refused when CI is set: regenerate the reference locally";
    std::filesystem::copy_file(o.out, reference, std::filesystem::copy_options::overwrite_existing);
  }
  const Image got = read_png(o.out), want = read_png(reference);
  ASSERT_EQ(got.width, want.width);
  ASSERT_EQ(got.height, want.height);
  int differ = 0, covered = 0;
  for (int y = 0; y < got.height; ++y)
    for (int x = 0; x < got.width; ++x) {
      bool d = false;
      for (int c = 0; c < 3; ++c) d |= std::abs(got.pixel(x, y)[c] - want.pixel(x, y)[c]) > 24;
      differ += d;
      covered += !is_background(want, x, y);
    }
  const int pixels = got.width * got.height;
  EXPECT_LE(differ, pixels / 100) << differ << " of " << pixels << " pixels differ";
  EXPECT_GT(covered, pixels / 20);  // the reference shows the filament
  std::filesystem::remove_all(dir);
}

// Draws white spheres (the last one red) and compares each pixel with what its eye ray hits
// (pixel_ray here against the ray-cast in the fragment shader): the pixels covered, and those
// that show the wrong sphere or background.
struct Coverage {
  int hit = 0, wrong = 0;
};
Coverage sphere_coverage(const Camera& camera, const std::vector<std::array<double, 4>>& spheres,
                         int w, int h) {
  HeadlessContext context(w, h);
  Renderer renderer;
  DrawList list;
  for (const auto& s : spheres) {
    list.spheres.push_back({float(s[0]), float(s[1]), float(s[2]), float(s[3])});
    list.sphere_colours.push_back({1, 1, 1});
  }
  const int red = int(spheres.size()) - 1;
  list.sphere_colours[red] = {1, 0, 0};
  renderer.draw(list, view_matrix(camera), projection_matrix(camera, double(w) / h), w, h);
  const Image image = context.read();
  Coverage n;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Ray ray = pixel_ray(camera, x + 0.5, y + 0.5, w, h);
      double nearest = 1e300;
      int which = -1;
      for (int k = 0; k < int(spheres.size()); ++k) {
        const Vec3d c = Vec3d{spheres[k][0], spheres[k][1], spheres[k][2]} - ray.origin;
        const double b = dot(c, ray.direction),
                     disc = b * b - dot(c, c) + spheres[k][3] * spheres[k][3];
        if (disc > 0 && b - std::sqrt(disc) < nearest) nearest = b - std::sqrt(disc), which = k;
      }
      const std::uint8_t* p = image.pixel(x, y);
      const int seen = is_background(image, x, y) ? -1 : p[1] < 40 && p[0] > 60 ? red : 0;
      n.hit += which >= 0;
      n.wrong += (which == red ? red : which >= 0 ? 0 : -1) != seen;
    }
  return n;
}

// Each sphere covers exactly the pixels whose eye ray hits it, also off the axis where its
// silhouette stretches, and the nearer of two overlapping spheres wins by its true depth.
TEST(Render, SpheresCoverThePixelsTheirRaysHit) {
  Camera camera;
  camera.distance = 20;
  camera.scene_radius = 10;
  // Far off the axis (near the right edge), on the axis, and a nearer one across it.
  const Coverage n = sphere_coverage(camera, {{8, 2, 0, 1.2}, {0, 0, 0, 1.5}, {-1.2, 0, 3, 1.0}},
                                     640, 480);
  // Only edge pixels may disagree (the shader's float arithmetic against the double ray here):
  // 0.23 % of the covered pixels on llvmpipe.
  EXPECT_GT(n.hit, 10000);
  EXPECT_LE(n.wrong, n.hit / 250) << n.wrong << " of " << n.hit << " covered pixels wrong";
}

// Large spheres near the left and right edges of a wide picture (a coarse-grained grain seen
// from close by) are round: their silhouettes, ellipses whose centres lie further out than the
// spheres' own, are not cut flat at the outer side. A square quad about the centre, even
// stretched by d / |z|, misses their outer rims: 1095 of 170,033 covered pixels wrong here on
// llvmpipe before the fix, 1 after (float rounding at an edge). One sphere also reaches behind
// the eye's plane and is drawn from a quad over the whole picture.
TEST(Render, LargeSpheresNearTheEdgeAreNotClipped) {
  Camera camera;
  camera.distance = 12;
  camera.scene_radius = 20;
  const Coverage n = sphere_coverage(
      camera, {{-7.5, 1, -2, 3.2}, {8, -1.5, -3, 3.3}, {0, 3, 0, 1}, {2.5, -1, 11, 2.2}}, 960, 400);
  EXPECT_GT(n.hit, 60000);
  EXPECT_LE(n.wrong, n.hit / 5000) << n.wrong << " of " << n.hit << " covered pixels wrong";
}

TEST(Render, NumberedPicturesAndClearErrors) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.out = (dir / "f.png").string();
  o.width = 32, o.height = 32;
  o.frames = 4;
  o.every = 2;
  const RenderResult r = render_scene(scene, o);
  EXPECT_EQ(r.pictures, (std::vector<std::string>{(dir / "f_0001.png").string(),
                                                  (dir / "f_0002.png").string()}));
  for (const auto& p : r.pictures) EXPECT_TRUE(std::filesystem::exists(p));
  o.every = 5;
  EXPECT_THROW(render_scene(scene, o), std::runtime_error);  // no picture would be made
  o.every = 1;
  o.width = 0;
  EXPECT_THROW(render_scene(scene, o), std::runtime_error);
  std::filesystem::remove_all(dir);
}

// N frames of C cycles run N * C cycles and the last picture shows that state (before, the
// first frame showed cycle 0 and a run stopped one frame's cycles short); --frames 0 is the start.
TEST(Render, FramesRunExactlyTheirCycles) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.out = (dir / "f.png").string();
  o.width = 32, o.height = 32;
  o.settings.cycles_per_frame = 7;
  o.frames = 5;
  RenderResult r = render_scene(scene, o);
  EXPECT_EQ(r.cycles, 35u);
  EXPECT_EQ(r.pictures.size(), 1u);
  o.every = 2;  // frames 2 and 4
  r = render_scene(scene, o);
  EXPECT_EQ(r.cycles, 35u);
  EXPECT_EQ(r.pictures.size(), 2u);
  o.frames = 0;
  o.every = 0;
  r = render_scene(scene, o);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_EQ(r.pictures, std::vector<std::string>{o.out});
  std::filesystem::remove_all(dir);
}

// Several pictures make an MP4 through ffmpeg (odd sizes padded to even); without ffmpeg the
// pictures stay and the message names the Debian package.
TEST(Render, VideoThroughFfmpegOrAClearMessage) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.out = (dir / "f.png").string();
  o.width = 33, o.height = 21;
  o.frames = 3;
  o.every = 1;
  o.video = (dir / "f.mp4").string();
  o.ffmpeg = "/nonexistent/ffmpeg";
  RenderResult r = render_scene(scene, o);
  EXPECT_TRUE(r.video.empty());
  EXPECT_NE(r.video_message.find("apt install ffmpeg"), std::string::npos) << r.video_message;
  EXPECT_EQ(r.pictures.size(), 3u);
  for (const auto& p : r.pictures) EXPECT_TRUE(std::filesystem::exists(p));
  EXPECT_FALSE(std::filesystem::exists(o.video));
  if (find_program("ffmpeg").empty()) {
    std::filesystem::remove_all(dir);
    GTEST_SKIP() << "no ffmpeg (the Debian package ffmpeg, in deps/debian.txt)";
  }
  o.ffmpeg.clear();
  r = render_scene(scene, o);
  EXPECT_EQ(r.video, o.video) << r.video_message;
  std::ifstream in(o.video, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  EXPECT_EQ(std::string(head + 4, 4), "ftyp");                    // an MP4 (ISO base media) file
  for (const auto& e : std::filesystem::directory_iterator(dir))  // no temporary file left
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  std::filesystem::remove_all(dir);
}

bool near_colour(const std::uint8_t* p, std::array<int, 3> c, int tolerance) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(p[k]) - c[k]) > tolerance) return false;
  return true;
}

std::array<int, 3> bytes(const Rgb& c) {
  return {int(std::lround(255 * c[0])), int(std::lround(255 * c[1])), int(std::lround(255 * c[2]))};
}

// The overlay of a picture: only the caption (top left), the scale bar (bottom left) and the
// legend (bottom right) differ from the picture without it. The bar is a round SI length (1, 2
// or 5 x 10^n m) at the camera's metres per pixel, at most a quarter of the width; the legend
// of the strain mode runs from its low colour on the left to its high one on the right.
TEST(Render, OverlayShowsTheScaleBarAndTheLegend) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.width = 480, o.height = 270;
  o.colour = ColourBy::strain;
  o.out = (dir / "with.png").string();
  const RenderResult r = render_scene(scene, o);
  o.overlay = false;
  o.out = (dir / "without.png").string();
  render_scene(scene, o);
  const Image with = read_png((dir / "with.png").string()), without = read_png(o.out);
  int differ = 0, misplaced = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      bool d = false;
      for (int c = 0; c < 3; ++c) d |= with.pixel(x, y)[c] != without.pixel(x, y)[c];
      differ += d;
      misplaced += d && y > 45 && y < o.height - 95;  // the caption above, bar and legend below
    }
  EXPECT_GT(differ, 500);
  EXPECT_EQ(misplaced, 0);
  // The bar: the longest white run of a row in the bottom left quarter (its end ticks add about
  // a pixel on each side).
  int bar = 0;
  for (int y = o.height / 2; y < o.height; ++y)
    for (int x = 0, run = 0; x < o.width / 2; ++x) {
      run = near_colour(with.pixel(x, y), {255, 255, 255}, 12) ? run + 1 : 0;
      bar = std::max(bar, run);
    }
  const double metres_per_pixel = scene.units.length_m(r.camera.pixel_size(o.height));
  EXPECT_LE(bar, o.width / 4 + 3);
  const double shown = (bar - 2) * metres_per_pixel,
               decade = std::pow(10, std::floor(std::log10(shown)));
  double closest = 1e300;
  for (double round : {1.0, 2.0, 5.0, 10.0})
    closest = std::min(closest, std::abs(shown - round * decade) / metres_per_pixel);
  EXPECT_LE(closest, 2.5) << bar << " pixels of " << metres_per_pixel << " m";
  // The legend's colour bar (drawn pixels only: the filament at rest is blue too).
  double blue_x = 0, red_x = 0;
  int blue = 0, red = 0;
  for (int y = o.height - 95; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      if (std::equal(with.pixel(x, y), with.pixel(x, y) + 3, without.pixel(x, y))) continue;
      if (near_colour(with.pixel(x, y), bytes(diverging(0)), 6)) blue_x += x, ++blue;
      if (near_colour(with.pixel(x, y), bytes(diverging(1)), 6)) red_x += x, ++red;
    }
  ASSERT_GT(blue, 10);
  ASSERT_GT(red, 10);
  EXPECT_LT(blue_x / blue + 50, red_x / red);
  std::filesystem::remove_all(dir);
}

// A cantilever's mechanics in the picture: the clamp as a wall across the clamped end, and the
// load as an arrow onto the loaded end from the side the force comes from (the force points up
// the screen: the arrow comes from below).
TEST(Render, TheClampAndTheLoadOfABendAreShown) {
  std::string text = filament_scene;
  text += "fix_anchor_sets = [0]\n[object.load]\nend_particles = 3\nforce = [0, 1e-4, 0]\n";
  const Scene scene = parse_scene(text, "cantilever.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.width = 480, o.height = 270;
  o.frames = 0;  // the start: nodes where the scene put them
  o.out = (dir / "bend.png").string();
  o.camera.azimuth_deg = 0, o.camera.elevation_deg = 0;  // from the front: y is up the screen
  const RenderResult r = render_scene(scene, o);
  const Image image = read_png(o.out);
  const Nodes& nodes = scene.system.nodes;
  Vec3d clamp{}, loaded{};
  int fixed = 0;
  for (std::uint32_t i = 0; i < nodes.size(); ++i)
    if (nodes.fixed[i]) clamp += nodes.position[i], ++fixed;
  const auto& particles = scene.objects[0].nodes.particles;
  for (std::size_t k = particles.size() - 3; k < particles.size(); ++k)
    loaded += nodes.position[particles[k]];
  ASSERT_GT(fixed, 0);
  const auto c = project(r.camera, clamp * (1.0 / fixed), o.width, o.height);
  const auto l = project(r.camera, loaded * (1.0 / 3), o.width, o.height);
  const OverlayStyle style;
  auto rgb = [](const Rgb& c) { return bytes(c); };
  int wall = 0, arrow = 0, arrow_above = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (near_colour(p, rgb(style.clamp), 8) && std::abs(x - c->at(0)) < 20 &&
          std::abs(y - c->at(1)) < 40)
        ++wall;
      if (near_colour(p, rgb(style.load), 8) && std::abs(x - l->at(0)) < 15) {
        ++arrow;
        arrow_above += y < l->at(1);
      }
    }
  EXPECT_GT(wall, 30);
  EXPECT_GT(arrow, 60);
  EXPECT_EQ(arrow_above, 0);
  std::filesystem::remove_all(dir);
}

// --camera fit (the default) frames every sphere with a margin: the picture's border is
// background and the filament, long in x, reaches across all but the margin; the azimuth and
// elevation turn the view (straight down the filament it is a small disc); the background is
// the one asked for.
TEST(Render, TheCameraFitsTheSceneAndTheBackgroundIsChosen) {
  const Scene scene = parse_scene(filament_scene, "filament.toml");
  const auto dir = temp_dir();
  RenderOptions o;
  o.width = 320, o.height = 180;
  o.overlay = false;
  o.out = (dir / "fit.png").string();
  render_scene(scene, o);
  auto extent = [](const Image& image, std::array<int, 3> background) {
    int lo = image.width, hi = -1, covered = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (!near_colour(image.pixel(x, y), background, 1)) {
          lo = std::min(lo, x), hi = std::max(hi, x), ++covered;
        }
    return std::array<int, 3>{lo, hi, covered};
  };
  const Image fit = read_png(o.out);
  const auto [lo, hi, covered] = extent(fit, bytes(background_colour));
  EXPECT_GT(lo, 2);
  EXPECT_LT(hi, o.width - 3);
  // A sphere touches a plane of the frustum shrunk by 6 %: on one side the filament reaches
  // within 6 % of the half-width (9.6 pixels) of the edge, a pixel of rounding to spare.
  EXPECT_LE(std::min(lo, o.width - 1 - hi), 0.06 * o.width / 2 + 1.5) << lo << " ... " << hi;
  o.camera.azimuth_deg = 90, o.camera.elevation_deg = 0;  // along the axis
  o.background = {1, 1, 1};
  o.out = (dir / "end_on.png").string();
  render_scene(scene, o);
  const Image end_on = read_png(o.out);
  EXPECT_TRUE(near_colour(end_on.pixel(0, 0), {255, 255, 255}, 0));
  const auto [lo2, hi2, covered2] = extent(end_on, {255, 255, 255});
  EXPECT_LT(hi2 - lo2, hi - lo);
  EXPECT_GT(covered2, 100);
  o.camera.distance = 1000;  // far away: small
  render_scene(scene, o);
  EXPECT_LT(extent(read_png(o.out), {255, 255, 255})[2], covered2 / 4);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tsg

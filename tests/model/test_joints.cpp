// Joints through joint anchors: each leaves free exactly the rotations it should. Arm 1 is
// clamped (all its anchors fixed); arm 2 gets a torque about one axis through the joint, and
// the angle it turns by is compared between axes.
#include <gtest/gtest.h>

#include <cmath>

#include "backends/cpu.h"
#include "core/error.h"
#include "core/simulation.h"
#include "model/joint.h"
#include "model/tensegrity.h"

namespace tsg::test {
namespace {

constexpr double pi = 3.14159265358979323846;

struct Pair {
  System system;
  ObjectNodes arm1, arm2;
};

Pair two_arms(JointKind kind) {
  TensegrityParams p;
  p.n_sections = 4;
  p.section_length = 5;  // 20 particles, length 19
  p.twist_brace = true;  // so that a twist turns the whole arm (docs/model.md, zero modes)
  Pair out;
  out.arm1 = add_tensegrity(out.system, p, CentreLine::straight({0, 0, 0}, {1, 0, 0}), 0);
  out.arm2 = add_tensegrity(out.system, p, CentreLine::straight({22, 0, 0}, {1, 0, 0}), 1);
  for (const auto& set : out.arm1.anchor_sets)
    for (std::uint32_t a : set) out.system.nodes.fixed[a] = 1;
  for (std::uint32_t i : out.arm1.particles) out.system.nodes.fixed[i] = 1;
  JointParams j;
  j.kind = kind;
  j.hinge_axis = Vec3d{0, 0, 1};
  add_joint(out.system, out.arm1, out.arm2, j, 2);
  return out;
}

// Angle (degrees) arm 2 turns about `axis` when a couple of moment `torque` about that axis is
// applied to it: for a swing, opposite forces on its two ends; for the twist, tangential forces
// on the corners of all its anchor sets.
double turn(JointKind kind, Vec3d axis, double torque, std::uint64_t cycles) {
  Pair pair = two_arms(kind);
  Environment env;
  Simulation sim(pair.system, make_cpu_backend<double>(), env);
  const System& s = pair.system;
  const bool twist = std::abs(axis.x) > 0.5;
  Vec3d before;
  auto direction = [&](const NodeState& st) {
    if (!twist)
      return normalized(st.position[pair.arm2.particles.back()] -
                        st.position[pair.arm2.particles.front()]);
    const auto& set = pair.arm2.anchor_sets.back();
    Vec3d c{};
    for (std::uint32_t a : set) c += st.position[a] * 0.25;
    return normalized(st.position[set[0]] - c);
  };
  before = direction(sim.state());
  if (!twist) {
    // Force F at the far end and -F at the near end, perpendicular to the arm and to the axis.
    const Vec3d f = cross(axis, Vec3d{1, 0, 0}) * (torque / 19.0);
    sim.set_force(pair.arm2.particles.back(), f);
    sim.set_force(pair.arm2.particles.front(), -f);
  } else {
    std::size_t corners = 0;
    for (const auto& set : pair.arm2.anchor_sets) corners += set.size();
    for (const auto& set : pair.arm2.anchor_sets) {
      Vec3d c{};
      for (std::uint32_t a : set) c += s.nodes.position[a] * 0.25;
      for (std::uint32_t a : set) {
        const Vec3d r = s.nodes.position[a] - c;
        sim.set_force(a, cross(Vec3d{1, 0, 0}, r) * (torque / (double(corners) * dot(r, r))));
      }
    }
  }
  sim.run(cycles);
  const Vec3d after = direction(sim.state());
  return std::acos(std::min(1.0, dot(before, after))) * 180.0 / pi;
}

const Vec3d hinge_axis{0, 0, 1}, other_swing{0, 1, 0}, along{1, 0, 0};

// Under a constant torque a free rotation keeps turning (the angle doubles when the time
// doubles, the drag being the only resistance) while a resisted one settles. The torques are
// 1e-2 for swings and 2e-4 for the twist, so that a free rotation turns 5-40 degrees in the
// 4000 and 8000 cycles compared.
struct Response {
  double early, late;  // degrees after 4000 and 8000 cycles
  bool free() const { return early > 2.0 && late > 1.7 * early; }
  bool resisted() const { return late < 1.15 * early && late < 10.0; }
};

Response response(JointKind kind, Vec3d axis) {
  const double torque = std::abs(axis.x) > 0.5 ? 2e-4 : 1e-2;
  const Response r{turn(kind, axis, torque, 4000), turn(kind, axis, torque, 8000)};
  std::printf("joint %d, axis (%g %g %g): %.3f deg after 4000 cycles, %.3f after 8000\n", int(kind),
              axis.x, axis.y, axis.z, r.early, r.late);
  return r;
}

TEST(Joints, HingeLeavesOneSwingFree) {
  EXPECT_TRUE(response(JointKind::hinge, hinge_axis).free());
  EXPECT_TRUE(response(JointKind::hinge, other_swing).resisted());
  EXPECT_TRUE(response(JointKind::hinge, along).resisted());
}

TEST(Joints, RotationalJointLeavesTheAxialRotationFree) {
  EXPECT_TRUE(response(JointKind::rotational, along).free());
  EXPECT_TRUE(response(JointKind::rotational, hinge_axis).resisted());
  EXPECT_TRUE(response(JointKind::rotational, other_swing).resisted());
}

TEST(Joints, BallAndSocketLeavesEveryRotationFreeAndKeepsTheDistance) {
  EXPECT_TRUE(response(JointKind::ball_and_socket, hinge_axis).free());
  EXPECT_TRUE(response(JointKind::ball_and_socket, other_swing).free());
  EXPECT_TRUE(response(JointKind::ball_and_socket, along).free());
  // The distance from the joint anchor to arm 2's facing set stays (a distance constraint).
  Pair pair = two_arms(JointKind::ball_and_socket);
  Environment env;
  Simulation sim(pair.system, make_cpu_backend<double>(), env);
  sim.set_force(pair.arm2.particles.back(), {0, 2e-4, 0});
  const std::uint32_t joint = std::uint32_t(pair.system.nodes.size() - 1);
  const auto& set = pair.arm2.anchor_sets.front();
  auto gap = [&](const NodeState& st) {
    Vec3d c{};
    for (std::uint32_t a : set) c += st.position[a] * 0.25;
    return norm(st.position[joint] - c);
  };
  const double d0 = gap(sim.state());
  sim.run(4000);
  EXPECT_NEAR(gap(sim.state()), d0, 0.02 * d0);  // 2 %: the joint springs stretch under load
}

TEST(Joints, EndsMustBeApart) {
  TensegrityParams p;
  p.n_sections = 2;
  System s;
  const ObjectNodes a = add_tensegrity(s, p, CentreLine::straight({0, 0, 0}, {1, 0, 0}), 0);
  const ObjectNodes b = add_tensegrity(s, p, CentreLine::straight({0, 0, 0}, {1, 0, 0}), 1);
  EXPECT_THROW(add_joint(s, a, b, {}, 2), ParameterError);
}

}  // namespace
}  // namespace tsg::test

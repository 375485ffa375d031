// Every backend against the reference on the same random scenes, 500 cycles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "backends/backend_cases.h"
#include "backends/random_scene.h"
#include "backends/reference.h"
#include "core/error.h"

namespace tsg::test {
namespace {

class Parity : public testing::TestWithParam<BackendCase> {
 protected:
  void SetUp() override { TSG_SKIP_IF_UNAVAILABLE(GetParam()); }
};

Simulation start(const RandomScene& scene, std::unique_ptr<Backend> backend, Environment env) {
  Simulation sim(scene.system, std::move(backend), env);
  for (std::uint32_t i = 0; i < scene.external.force.size(); ++i)
    if (!(scene.external.force[i] == Vec3d{})) sim.set_force(i, scene.external.force[i]);
  for (const Trap& t : scene.external.traps) sim.add_trap(t.node, t.target, t.stiffness);
  return sim;
}

struct Deviation {
  double position = 0, velocity = 0;
};

Deviation deviation(const NodeState& a, const NodeState& b) {
  Deviation d;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    d.position = std::max(d.position, norm(a.position[i] - b.position[i]));
    d.velocity = std::max(d.velocity, norm(a.velocity[i] - b.velocity[i]));
  }
  return d;
}

void expect_parity(const BackendCase& backend, Environment env, std::uint64_t seed) {
  const RandomScene scene = random_scene(seed);
  Simulation ref = start(scene, make_reference_backend(), env);
  Simulation sim = start(scene, backend.make(), env);
  RunReport ref_report, sim_report;
  for (int chunk = 0; chunk < 5; ++chunk) {  // 5 x 100 cycles, with a trap moved in between
    ref_report = ref.run(100);
    sim_report = sim.run(100);
    ref.move_trap(0, {2.0 + 0.1 * chunk, 2.5, 3.0});
    sim.move_trap(0, {2.0 + 0.1 * chunk, 2.5, 3.0});
  }
  ASSERT_GT(ref_report.contacts, 2000u) << "the scene must exercise contacts";
  // Tolerance. In double the backends differ only in summation order (1e-16 per operation);
  // this scene roughly doubles a difference every 40 cycles, so after 500 cycles 1e-9
  // diameters leaves three orders of margin (measured: <= 7e-10 at collision strength 0.1,
  // <= 1e-13 here) while any real difference in the physics shows at 1e-6 or more.
  // In float, positions up to 7 diameters carry an ulp of 4.8e-7; one ulp per cycle
  // accumulated over 500 cycles is 2.4e-4, the bound used here (measured: <= 2.1e-4 with the
  // kinematic nodes and harder contacts of the scene, <= 5.5e-5 without).
  const bool is_double = backend.make()->epsilon() < 1e-10;
  const double tol = is_double ? 1e-9 : 2.4e-4;
  const Deviation d = deviation(ref.state(), sim.state());
  EXPECT_LT(d.position, tol) << backend.label << " seed " << seed;
  EXPECT_LT(d.velocity, tol) << backend.label << " seed " << seed;
  // What the fixed nodes felt over the last 100 cycles: a sum of 100 forces, each within the
  // force tolerance of the state's (spring constants <= 0.12 times the position deviation, and
  // contacts as stiff as 0.1 with the largest contact scale), so 100 x 0.2 x tol.
  const std::vector<Vec3d> ref_reaction = ref.fixed_reactions(), reaction = sim.fixed_reactions();
  ASSERT_EQ(reaction.size(), ref_reaction.size());
  ASSERT_GT(reaction.size(), 0u);
  double reaction_deviation = 0;
  for (std::size_t i = 0; i < reaction.size(); ++i)
    reaction_deviation = std::max(reaction_deviation, norm(reaction[i] - ref_reaction[i]));
  EXPECT_LT(reaction_deviation, 100 * 0.2 * tol) << backend.label << " seed " << seed;
  // The same pairs touch; in float a pair within rounding of touching may differ.
  const double contacts_tol = is_double ? 0 : 0.005 * double(ref_report.contacts);
  EXPECT_LE(std::abs(double(ref_report.contacts) - double(sim_report.contacts)), contacts_tol)
      << "touching pairs in the last 100 cycles";
  std::printf("[ %s seed %llu ] max deviation after 500 cycles: position %.3g, velocity %.3g\n",
              backend.label.c_str(), (unsigned long long)seed, d.position, d.velocity);
}

TEST_P(Parity, RandomScenesMatchReference) {
  for (std::uint64_t seed : {1, 2, 3}) expect_parity(GetParam(), random_scene_environment(), seed);
}

TEST_P(Parity, ExcludingBondedContactsMatchesReference) {
  Environment env = random_scene_environment();
  expect_parity(GetParam(), env, 4);
}

// One cycle of a violent scene: deep overlaps (many contacts capped), stiff contacts, every force
// term. After one cycle a float position differs from the reference by its own rounding plus
// that of a force of at most ~1: 8 ulp of 7 diameters = 4e-6; double: 1e-13.
TEST_P(Parity, OneViolentCycleMatchesReference) {
  SceneShape shape;
  shape.jitter = 0.5;
  shape.radius_min = 0.4;
  shape.radius_span = 0.3;
  const RandomScene scene = random_scene(21, shape);
  Environment env = random_scene_environment();
  env.collision_strength = 2.0;
  env.contact_force_cap = 0.2;
  env.temperature = 1e-3;
  env.exclude_bonded_contacts = false;
  Simulation ref = start(scene, make_reference_backend(), env);
  Simulation sim = start(scene, GetParam().make(), env);
  const RunReport r = ref.run(1), s = sim.run(1);
  ASSERT_GT(r.capped_contacts, 20u) << "the scene must exercise the cap";
  EXPECT_EQ(r.contacts, s.contacts);
  EXPECT_EQ(r.capped_contacts, s.capped_contacts);
  const double tol = GetParam().make()->epsilon() < 1e-10 ? 1e-13 : 4e-6;
  const Deviation d = deviation(ref.state(), sim.state());
  EXPECT_LT(d.position, tol);
  EXPECT_LT(d.velocity, tol);
}

INSTANTIATE_TEST_SUITE_P(Backends, Parity, testing::ValuesIn(backends_except_reference()),
                         case_name);

}  // namespace
}  // namespace tsg::test

namespace tsg::test {
namespace {

// The neighbour list stays exact whatever its skin: a particle shot through a lattice (0.3
// diameters per cycle) forces rebuilds nearly every cycle at a small skin and rarely at a large
// one; in double both match the reference to summation order.
TEST(NeighbourList, AnySkinGivesTheReferenceResult) {
  RandomScene scene = random_scene(5);
  const std::uint32_t bullet = scene.system.nodes.add(NodeKind::particle, {-2, 3.1, 2.9}, 0.45);
  scene.system.nodes.velocity[bullet] = {0.3, 0.01, 0};
  Environment env = random_scene_environment();
  env.drag = 0.01;
  Simulation ref(scene.system, make_reference_backend(), env);
  ref.run(60);
  for (double skin : {0.05, 0.8, 3.0, tuned_skin}) {
    Simulation sim(scene.system, make_cpu_backend<double>(2, skin), env);
    const RunReport r = sim.run(60);
    // The bullet moves more than 0.45 skin for every skin, so each list is rebuilt mid-run.
    EXPECT_GT(r.neighbour_list_builds, skin == tuned_skin || skin > 0.1 ? 1u : 30u)
        << "skin " << skin;
    const Deviation d = deviation(ref.state(), sim.state());
    EXPECT_LT(d.position, 1e-9) << "skin " << skin;
  }
  EXPECT_GT(ref.state().position[bullet].x, 1.5) << "the bullet entered the lattice";
}

TEST(NeighbourList, ANegativeOrNanSkinIsRefusedAndZeroTunesItself) {
  EXPECT_THROW(make_cpu_backend<float>(1, -0.5), ParameterError);
  EXPECT_THROW(make_cpu_backend<float>(1, std::nan("")), ParameterError);
  EXPECT_NO_THROW(make_cpu_backend<float>(1, tuned_skin));
}

}  // namespace
}  // namespace tsg::test

// The lammps backend on two ranks against the same backend on one, in one MPI job: ctest's
// lammps_2_ranks runs this program under `mpirun -np 2` (with the backend suites, which run on
// both ranks there, each rank making the same calls: closed forms, parity against the
// reference, reactions). Alone it skips.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "backends/overdamped_scene.h"
#include "backends/random_scene.h"
#include "backends/reference.h"
#include "backends/registry.h"
#if defined(TSG_HAVE_LAMMPS)
#include "backends/lammps.h"
#endif

namespace tsg::test {
namespace {

#if defined(TSG_HAVE_LAMMPS)
Simulation start(const RandomScene& scene, std::unique_ptr<Backend> backend) {
  Simulation sim(scene.system, std::move(backend), random_scene_environment());
  for (std::uint32_t i = 0; i < scene.external.force.size(); ++i)
    if (!(scene.external.force[i] == Vec3d{})) sim.set_force(i, scene.external.force[i]);
  for (const Trap& t : scene.external.traps) sim.add_trap(t.node, t.target, t.stiffness);
  return sim;
}

// The random scene (343 nodes, every force term, Brownian kicks) for 500 cycles. The two
// decompositions differ only in the order LAMMPS sums each atom's forces (its neighbour and bond
// lists are built per rank) and in the reactions' sum over ranks: differences of 1e-16 per
// operation, which this scene roughly doubles every 40 cycles, so the parity suite's double
// bound of 1e-9 diameters applies (test_parity.cpp); the kicks are keyed by node and cycle, so
// they do not depend on the ranks at all.
TEST(LammpsRanks, TwoRanksAgreeWithOne) {
  if (lammps_rank_count() < 2)
    GTEST_SKIP() << "needs 2 MPI ranks: ctest runs it as lammps_2_ranks (mpirun -np 2)";
  const RandomScene scene = random_scene(3);
  Simulation one = start(scene, make_lammps_backend_on_this_rank(lammps_skin));
  Simulation two = start(scene, make_lammps_backend(lammps_skin));
  EXPECT_NE(two.backend().device().find("2 MPI ranks"), std::string::npos);
  RunReport r1, r2;
  for (int chunk = 0; chunk < 5; ++chunk) {
    r1 = one.run(100);
    r2 = two.run(100);
    one.move_trap(0, {2.0 + 0.1 * chunk, 2.5, 3.0});
    two.move_trap(0, {2.0 + 0.1 * chunk, 2.5, 3.0});
  }
  ASSERT_GT(r1.contacts, 2000u) << "the scene must exercise contacts";
  EXPECT_EQ(r1.contacts, r2.contacts);
  const NodeState a = one.state(), b = two.state();
  double dx = 0, dv = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, norm(a.position[i] - b.position[i]));
    dv = std::max(dv, norm(a.velocity[i] - b.velocity[i]));
  }
  EXPECT_LT(dx, 1e-9);
  EXPECT_LT(dv, 1e-9);
  // Reactions: 100 forces each within 0.2 x the state's tolerance (test_parity.cpp).
  const std::vector<Vec3d> f1 = one.fixed_reactions(), f2 = two.fixed_reactions();
  ASSERT_EQ(f1.size(), f2.size());
  ASSERT_GT(f1.size(), 0u);
  double df = 0;
  for (std::size_t i = 0; i < f1.size(); ++i) df = std::max(df, norm(f1[i] - f2[i]));
  EXPECT_LT(df, 100 * 0.2 * 1e-9);
  std::printf("[ lammps 1 vs 2 ranks ] position %.3g, velocity %.3g, reaction %.3g\n", dx, dv, df);
}

// The overdamped dynamics on two ranks (each network solved by the rank holding most of its
// atoms, with the springs rank 0 dealt it; the atoms sent there and their displacements back)
// against one: the same bound, for the same reason. With Newton's iteration too, over 1200
// cycles: the networks are assigned to the ranks again after 1000 (every rank count then makes
// its steps afresh), and a calm network's step starts from its last factorisation.
TEST(LammpsRanks, TwoRanksAgreeWithOneInTheOverdampedDynamics) {
  if (lammps_rank_count() < 2)
    GTEST_SKIP() << "needs 2 MPI ranks: ctest runs it as lammps_2_ranks (mpirun -np 2)";
  for (std::uint32_t newton : {0u, 1u}) {
    OverdampedScene scene = overdamped_scene();
    scene.environment.newton_iterations = newton;
    Simulation one = start(scene, make_lammps_backend_on_this_rank(lammps_skin));
    Simulation two = start(scene, make_lammps_backend(lammps_skin));
    EXPECT_NE(two.backend().device().find("2 MPI ranks"), std::string::npos);
    const int runs = newton ? 6 : 1;
    RunReport r1, r2;
    for (int run = 0; run < runs; ++run) r1 = one.run(200), r2 = two.run(200);
    ASSERT_GT(r1.contacts, 0u);
    EXPECT_EQ(r1.contacts, r2.contacts);
    const NodeState a = one.state(), b = two.state();
    double dx = 0;
    for (std::size_t i = 0; i < a.position.size(); ++i)
      dx = std::max(dx, norm(a.position[i] - b.position[i]));
    EXPECT_LT(dx, 1e-9) << newton << " Newton iterations";
    const std::vector<Vec3d> f1 = one.fixed_reactions(), f2 = two.fixed_reactions();
    ASSERT_EQ(f1.size(), f2.size());
    double df = 0;
    for (std::size_t i = 0; i < f1.size(); ++i) df = std::max(df, norm(f1[i] - f2[i]));
    EXPECT_LT(df, 200 * 0.2 * 1e-9) << newton << " Newton iterations";
    std::printf("[ lammps 1 vs 2 ranks, overdamped, %u Newton ] position %.3g, reaction %.3g\n",
                newton, dx, df);
  }
}

// Rank 0 hands each rank the nodes its subdomain holds (atoms.h): here a cube of 5 x 5 x 5
// particles centred on the origin, so that a fifth of them lie on the plane x = 0 (and y = 0,
// z = 0), exactly where two ranks' subdomains meet (the middle of the box, which is the nodes'
// bounds and the ghost cut-off around them). Each node must become one atom, with its position
// and velocity bit for bit, and its springs (along x, across that plane) bonds to the right
// atoms: after 50 cycles against the reference, the parity suite's double bound of 1e-9
// diameters (test_parity.cpp). On one rank in ctest's run of the suite, on two under
// lammps_2_ranks.
TEST(LammpsRanks, NodesOnTheSubdomainsFacesBecomeOneAtomEach) {
  System s;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const std::uint32_t n = s.nodes.add(NodeKind::particle,
                                            {1.1 * (i - 2), 1.1 * (j - 2), 1.1 * (k - 2)}, 0.5);
        s.nodes.velocity[n] = {0.01 * (j - 2), 0.01 * (k - 2), 0.002 * n};
        if (i > 0) s.add_spring(n - 25, n, 0.1);
      }
  Simulation two(s, make_lammps_backend(lammps_skin), Environment{});
  Simulation reference(s, make_reference_backend(), Environment{});
  const NodeState loaded = two.state();
  ASSERT_EQ(loaded.position.size(), s.nodes.size());
  for (std::size_t n = 0; n < s.nodes.size(); ++n) {
    EXPECT_EQ(loaded.position[n], s.nodes.position[n]) << "node " << n;
    EXPECT_EQ(loaded.velocity[n], s.nodes.velocity[n]) << "node " << n;
  }
  two.run(50);
  reference.run(50);
  const NodeState a = two.state(), b = reference.state();
  double dx = 0;
  for (std::size_t n = 0; n < a.position.size(); ++n)
    dx = std::max(dx, norm(a.position[n] - b.position[n]));
  EXPECT_LT(dx, 1e-9);
  EXPECT_GT(norm(a.position[0] - s.nodes.position[0]), 0.01) << "the nodes must move";
}

// Live changes of rest lengths and constants where springs share bond types (spring_types.h):
// the random scene with its springs of four kinds, then a change of some springs' rest lengths
// (they leave their kinds for new ones), of every constant (each kind rewritten in place) and of
// a few rest lengths back to an existing kind. On one rank in ctest's run of the suite and on
// two under lammps_2_ranks, against the reference: the parity suite's double bound (1e-9
// diameters after 500 cycles, test_parity.cpp). A bond left with its old type would be off by
// the change itself (rest lengths 5 % apart).
TEST(LammpsSprings, LiveChangesOfSharedKindsActAsOnTheReference) {
  RandomScene scene = random_scene(4);
  for (std::size_t s = 0; s < scene.system.springs.size(); ++s) {
    Spring& sp = scene.system.springs[s];
    sp.rest = s % 2 ? 1.0 : 0.9;
    sp.k_a = s % 4 < 2 ? 0.05 : 0.1;
    sp.k_b = 0.08;
  }
  Simulation ref = start(scene, make_reference_backend());
  Simulation lmp = start(scene, make_lammps_backend(lammps_skin));
  const std::size_t springs = scene.system.springs.size();
  ASSERT_GT(springs, 300u);
  const std::vector<double> longer(100, 0.95), back(20, 1.0);
  for (int chunk = 0; chunk < 5; ++chunk) {
    for (Simulation* sim : {&ref, &lmp}) {
      sim->run(100);
      if (chunk == 0) sim->set_rest_lengths(100, longer);
      if (chunk == 1) sim->set_spring_constants(0, SpringRole::generic, 0.06);
      if (chunk == 2) sim->set_rest_lengths(150, back);
      if (chunk == 3) sim->set_spring_constants(0, SpringRole::generic, 0.09);
    }
  }
  const NodeState a = ref.state(), b = lmp.state();
  double dx = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i)
    dx = std::max(dx, norm(a.position[i] - b.position[i]));
  EXPECT_LT(dx, 1e-9);
  std::printf("[ lammps live spring changes ] position %.3g against the reference\n", dx);
}

// Live changes in the overdamped dynamics, where each rank holds its networks' springs by id
// and type (fix tsg/update): the overdamped scene with a third of its springs made 5 % longer
// (new kinds: a retype), then its filament's anchor-particle constants halved, then those
// springs back to their rest lengths (their kinds again), with reactions at the clamp. On one
// rank in ctest's run of the suite and on two under lammps_2_ranks, against the reference:
// Overdamped.StepsAsTheReferenceDoes's bound (1e-9 diameters; a spring left as it was would be
// off by the change itself).
TEST(LammpsSprings, LiveChangesActOnTheOverdampedStepAsOnTheReference) {
  const OverdampedScene scene = overdamped_scene();
  Simulation ref = start(scene, make_reference_backend());
  Simulation lmp = start(scene, make_lammps_backend(lammps_skin));
  const std::size_t third = scene.system.springs.size() / 3;
  std::vector<double> longer, rest;
  for (std::size_t s = 0; s < third; ++s) {
    rest.push_back(scene.system.springs[s].rest);
    longer.push_back(1.05 * rest.back());
  }
  for (int chunk = 0; chunk < 4; ++chunk) {
    for (Simulation* sim : {&ref, &lmp}) {
      sim->run(50);
      if (chunk == 0) sim->set_rest_lengths(0, longer);
      if (chunk == 1) {
        ASSERT_GT(sim->set_spring_constants(0, SpringRole::anchor_particle, 25), 0u);
      }
      if (chunk == 2) sim->set_rest_lengths(0, rest);
    }
  }
  const NodeState a = ref.state(), b = lmp.state();
  double dx = 0, moved = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, norm(a.position[i] - b.position[i]));
    moved = std::max(moved, norm(a.position[i] - scene.system.nodes.position[i]));
  }
  EXPECT_GT(moved, 0.05) << "the scene must move";
  EXPECT_LT(dx, 1e-9);
  const std::vector<Vec3d> f = ref.fixed_reactions(), g = lmp.fixed_reactions();
  ASSERT_EQ(f.size(), g.size());
  double df = 0;
  for (std::size_t i = 0; i < f.size(); ++i) df = std::max(df, norm(f[i] - g[i]));
  EXPECT_LT(df, 50 * 0.2 * 1e-9);
  std::printf(
      "[ lammps live spring changes, overdamped ] position %.3g, reaction %.3g against "
      "the reference\n",
      dx, df);
}

// The process's resident bytes (Linux: /proc/self/statm).
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long size = 0, resident = 0;
  const bool read = f && std::fscanf(f, "%lu %lu", &size, &resident) == 2;
  if (f) std::fclose(f);
  return read ? double(resident) * double(sysconf(_SC_PAGESIZE)) : 0;
}

// A sparse system keeps a few of LAMMPS's bins a node (lammps_backend.cpp: bins): two chains
// of 10 particles 600 diameters apart span a box of 2.3e8 cubic diameters (the ghost cut-off of
// 2.45 around them), which LAMMPS's default sorting bins (half the lists' bins: 0.9 diameters)
// would cut into 3.1e8 bins and the list cut-off's neighbour bins (1.8) into 3.9e7, an int
// each: 1.3 GB and 157 MB. MPI and the instance itself stay under the bound of 100 MB.
TEST(LammpsMemory, ASparseSystemKeepsAFewBinsANode) {
  System s;
  for (double corner : {0.0, 600.0})
    for (int i = 0; i < 10; ++i) {
      s.nodes.add(NodeKind::particle, {corner + 1.1 * i, corner, corner}, 0.5);
      if (i > 0) s.add_spring(s.nodes.size() - 2, s.nodes.size() - 1, 0.1);
    }
  const double before = resident_bytes();
  ASSERT_GT(before, 0) << "no /proc/self/statm";
  Simulation sim(s, make_lammps_backend(lammps_skin), Environment{});
  sim.run(10);
  const double grown = resident_bytes() - before;
  EXPECT_LT(grown, 100e6) << "LAMMPS's sorting or neighbour bins of the whole box?";
  std::printf("[ lammps sparse system ] resident memory grew by %.1f MB\n", grown / 1e6);
}
#endif

}  // namespace
}  // namespace tsg::test

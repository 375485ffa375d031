// Same backend + same seed -> bitwise the same result, whatever the thread count.
#include <gtest/gtest.h>

#include "backends/bitwise.h"
#include "backends/cpu.h"
#include "backends/random_scene.h"
#include "model/chain_swarm.h"

namespace tsg::test {
namespace {

NodeState run_swarm(int threads, std::uint64_t seed) {
  ChainSwarmParams p;
  p.chains = 40;
  p.length = 50;
  p.density = 0.3;
  Environment env;
  env.temperature = 1e-4;
  env.seed = seed;
  Simulation sim(build_chain_swarm(p), make_cpu_backend<float>(threads), env);
  sim.set_force(7, {0.01, 0, 0});
  sim.add_trap(100, {0, 0, 0}, 0.01);
  sim.run(300);
  return sim.state();
}

TEST(Determinism, CpuIsBitwiseIdenticalForOneAndTwoThreads) {
  EXPECT_TRUE(bitwise_equal(run_swarm(1, 5), run_swarm(2, 5)));
}

TEST(Determinism, SameSeedRepeatsAndOtherSeedDiffers) {
  const NodeState a = run_swarm(2, 5);
  EXPECT_TRUE(bitwise_equal(a, run_swarm(2, 5)));
  EXPECT_FALSE(bitwise_equal(a, run_swarm(2, 6)));
}

TEST(Determinism, SplittingARunIntoPiecesChangesNothing) {
  const RandomScene scene = random_scene(9);
  Environment env = random_scene_environment();
  Simulation whole(scene.system, make_cpu_backend<float>(2), env);
  Simulation pieces(scene.system, make_cpu_backend<float>(2), env);
  whole.run(150);
  pieces.run(50);
  pieces.run(1);
  pieces.run(99);
  EXPECT_TRUE(bitwise_equal(whole.state(), pieces.state()));
}

}  // namespace
}  // namespace tsg::test

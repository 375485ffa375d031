// The cuda backend's kernel bodies on the host (cuda_host_device.h). The closed-form and parity
// suites run them too (backend_cases.h); here what is particular to them: they reproduce the
// cpu backend bit for bit (a swarm with every runtime change, the recorded hand scenes), long
// neighbour rows are exact, bounds keys keep the order. Then the
// real backend: on a device it should give the same bits (no fused multiply-adds, IEEE sqrt and
// division); without one it refuses clearly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "backends/bitwise.h"
#include "backends/cuda_host_device.h"
#include "backends/random_scene.h"
#include "backends/registry.h"
#include "core/error.h"
#include "interact/haptic_device.h"
#include "model/chain_swarm.h"
#include "scene/scene.h"
#include "session/hands_run.h"

namespace tsg::test {
namespace {

struct Outcome {
  NodeState state;
  RunReport report;
  std::vector<Vec3d> reactions;
};

Outcome run_swarm(std::unique_ptr<Backend> backend, bool exclude_bonded) {
  ChainSwarmParams p;
  p.chains = 30;
  p.length = 40;
  p.density = 0.3;
  Environment env;
  env.temperature = 1e-4;
  env.exclude_bonded_contacts = exclude_bonded;
  System s = build_chain_swarm(p);
  s.nodes.fixed[3] = s.nodes.fixed[4] = s.nodes.fixed[900] = 1;
  s.nodes.velocity[900] = {0.01, 0, 0};
  for (std::uint32_t i = 0; i < s.nodes.size(); i += 7) s.nodes.contact_scale[i] = 2.5;
  Simulation sim(s, std::move(backend), env);
  sim.set_force(7, {0.01, 0, 0});
  sim.add_trap(100, {0, 0, 0}, 0.01);
  sim.add_trap(100, {1, 0, 0}, 0.02);
  sim.add_trap(50, {0, 1, 0}, 0.01);
  RunReport report = sim.run(120);
  sim.move_fixed({{900, {2, 2, 2}, {0, 0.02, 0}}, {3, {0, 0, 1}, {}}});
  sim.set_spring_constants(0, SpringRole::generic, 0.3);
  std::vector<double> rest(50, 0.9);
  sim.set_rest_lengths(100, rest);
  report = sim.run(80);
  return {sim.state(), report, sim.fixed_reactions()};
}

// Same neighbour list, same order of every sum, same rebuild decisions: the same numbers, with
// harder contacts, kinematic nodes moved between runs and springs changed live.
TEST(CudaBodies, ReproduceTheCpuBackendBitForBit) {
  for (bool exclude : {false, true}) {
    const Outcome cpu = run_swarm(make_cpu_backend<float>(1), exclude);
    const Outcome bodies = run_swarm(make_cuda_bodies_on_host<float>(), exclude);
    EXPECT_GT(cpu.report.contacts, 1000u);
    EXPECT_EQ(cpu.report.contacts, bodies.report.contacts);
    EXPECT_EQ(cpu.report.neighbour_list_builds, bodies.report.neighbour_list_builds);
    EXPECT_TRUE(bitwise_equal(cpu.state, bodies.state)) << "exclude bonded " << exclude;
    ASSERT_EQ(cpu.reactions.size(), 3u);
    ASSERT_EQ(bodies.reactions.size(), 3u);
    EXPECT_EQ(std::memcmp(cpu.reactions.data(), bodies.reactions.data(), 3 * sizeof(Vec3d)), 0);
    // and the cpu backend's node-by-node code (what a processor without AVX-512 runs) too
    const Outcome rows = run_swarm(make_cpu_backend<float>(1, tuned_skin, false), exclude);
    EXPECT_TRUE(bitwise_equal(rows.state, bodies.state)) << "exclude bonded " << exclude;
  }
}

// The skin that tunes itself (core/neighbour_list.h) counts what it weighs, so it takes the same
// skins, and so builds the same lists, on every executor and thread count: tensegrity filaments
// through the tuner's warm-up and searches, bit for bit. It thickens their skin, as it should
// for filaments (mt_swarm_512: docs/performance.md): a quarter fewer builds than the fixed 0.8
// at the least (measured: 19 against 31).
TEST(CudaBodies, TheTunedSkinIsTheSameOnEveryExecutorAndThickensAFilamentsSkin) {
  const Scene scene = parse_scene(R"(
[units]
preset = "microtubule"
[environment]
drag = 0.05
temperature = 1e-4
[[object]]
name = "mt"
type = "tensegrity"
n_sections = 4
section_length = 10
placement = "random"
count = 16
box_min = [0, 0, 0]
box_max = [40, 40, 40]
placement_seed = 7
)",
                                  "swarm.toml");
  struct Outcome {
    NodeState state;
    RunReport report;
  };
  auto run = [&](std::unique_ptr<Backend> backend) {
    Simulation sim(scene.system, std::move(backend), scene.environment);
    RunReport r = sim.run(700);
    const RunReport more = sim.run(700);  // a second run goes on with the tuner's state
    r.neighbour_list_builds += more.neighbour_list_builds;
    return Outcome{sim.state(), r};
  };
  const Outcome one = run(make_cpu_backend<float>(1));
  const Outcome two = run(make_cpu_backend<float>(2));
  const Outcome bodies = run(make_cuda_bodies_on_host<float>());
  const Outcome fixed = run(make_cpu_backend<float>(1, 0.8));
  EXPECT_EQ(one.report.neighbour_list_builds, two.report.neighbour_list_builds);
  EXPECT_EQ(one.report.neighbour_list_builds, bodies.report.neighbour_list_builds);
  EXPECT_TRUE(bitwise_equal(one.state, two.state));
  EXPECT_TRUE(bitwise_equal(one.state, bodies.state));
  EXPECT_LT(4 * one.report.neighbour_list_builds, 3 * fixed.report.neighbour_list_builds)
      << one.report.neighbour_list_builds << " builds tuned, " << fixed.report.neighbour_list_builds
      << " at 0.8";
}

// A recorded hand pushing and one pinching (kinematic hand particles moved every frame, their
// reactions driving the glove, grabs): the same state at the end and the same glove pressure at
// every site in every frame.
struct HandsOutcome {
  NodeState state;
  std::vector<double> pressures;
};

HandsOutcome run_hands(const std::string& name, std::unique_ptr<Backend> backend) {
  const std::string examples = TSG_EXAMPLES_DIR;
  ReplaySource source(read_recording(examples + "/recordings/hand_" + name + ".hands"));
  const Scene scene = load_scene(examples + "/hands_" + name + ".toml");
  FrameClock clock(scene.hands.frame_rate_hz);
  HandsRun run(scene, source, std::move(backend), nullptr, clock);
  HandsOutcome o;
  while (!run.done()) {
    clock.next();
    for (const auto& hand : run.frame().hands)
      if (hand)
        for (const HapticSiteFrame& site : hand->sites)
          o.pressures.push_back(site.command.pressure);
  }
  o.state = run.scene_run().simulation().state();
  return o;
}

TEST(CudaBodies, RecordedHandsGiveTheCpuBits) {
  for (const char* name : {"push", "pinch"}) {
    const HandsOutcome cpu = run_hands(name, make_cpu_backend<float>(1));
    const HandsOutcome bodies = run_hands(name, make_cuda_bodies_on_host<float>());
    EXPECT_TRUE(bitwise_equal(cpu.state, bodies.state)) << name;
    EXPECT_EQ(cpu.pressures, bodies.pressures) << name;
    EXPECT_GT(*std::max_element(cpu.pressures.begin(), cpu.pressures.end()), 0.0) << name;
  }
}

// Rows longer than the stored capacity are enumerated again from the cell list, in the same
// order, and the capacity then grows: the result does not depend on the capacity.
TEST(CudaBodies, RowCapacityDoesNotChangeTheResult) {
  const Outcome full = run_swarm(make_cuda_bodies_on_host<float>(64), false);
  const Outcome tiny = run_swarm(make_cuda_bodies_on_host<float>(1), false);
  EXPECT_TRUE(bitwise_equal(full.state, tiny.state));
  EXPECT_EQ(full.report.contacts, tiny.report.contacts);
}

TEST(CudaBodies, SplittingARunIntoPiecesChangesNothing) {
  const RandomScene scene = random_scene(9);
  const Environment env = random_scene_environment();
  Simulation whole(scene.system, make_cuda_bodies_on_host<float>(2), env);
  Simulation pieces(scene.system, make_cuda_bodies_on_host<float>(2), env);
  whole.run(150);
  pieces.run(50);
  pieces.run(1);
  pieces.run(99);
  EXPECT_TRUE(bitwise_equal(whole.state(), pieces.state()));
}

TEST(CudaBodies, OrderedKeysKeepTheOrderOfFloats) {
  const float values[] = {-1e30f, -2.0f, -1.0f, -0.0f, 0.0f, 1e-30f, 1.0f, 3.5f, 1e30f};
  for (std::size_t a = 0; a + 1 < std::size(values); ++a) {
    EXPECT_LE(cuda::ordered_key(values[a]), cuda::ordered_key(values[a + 1]));
    EXPECT_EQ(cuda::from_ordered_key<float>(cuda::ordered_key(values[a])), values[a]);
  }
  EXPECT_LT(cuda::ordered_key(-1.5), cuda::ordered_key(-1.25));
  EXPECT_EQ(cuda::from_ordered_key<double>(cuda::ordered_key(-1.5)), -1.5);
}

bool cuda_built() {
  const std::vector<std::string> names = backend_names();
  return std::find(names.begin(), names.end(), "cuda") != names.end();
}

TEST(CudaDevice, GivesTheBitsOfItsBodiesOnTheHost) {
  if (!cuda_built()) GTEST_SKIP() << "this build has no cuda backend (no CUDA compiler found)";
  if (const std::string why = backend_unavailable("cuda"); !why.empty()) GTEST_SKIP() << why;
  for (bool exclude : {false, true}) {
    const Outcome host = run_swarm(make_cuda_bodies_on_host<float>(), exclude);
    const Outcome device = run_swarm(make_backend("cuda"), exclude);
    EXPECT_EQ(host.report.contacts, device.report.contacts);
    EXPECT_EQ(host.report.neighbour_list_builds, device.report.neighbour_list_builds);
    EXPECT_TRUE(bitwise_equal(host.state, device.state)) << "exclude bonded " << exclude;
  }
}

// Run to run, and a run split into pieces (single-cycle and 16-cycle graphs mixed) against whole.
TEST(CudaDevice, IsDeterministicRunToRunAndAcrossPieces) {
  if (!cuda_built()) GTEST_SKIP() << "this build has no cuda backend (no CUDA compiler found)";
  if (const std::string why = backend_unavailable("cuda"); !why.empty()) GTEST_SKIP() << why;
  EXPECT_TRUE(bitwise_equal(run_swarm(make_backend("cuda"), false).state,
                            run_swarm(make_backend("cuda"), false).state));
  const RandomScene scene = random_scene(9);
  const Environment env = random_scene_environment();
  Simulation whole(scene.system, make_backend("cuda"), env);
  Simulation pieces(scene.system, make_backend("cuda"), env);
  whole.run(150);
  pieces.run(50);
  pieces.run(1);
  pieces.run(99);
  EXPECT_TRUE(bitwise_equal(whole.state(), pieces.state()));
}

TEST(CudaDevice, RecordedHandsGiveTheBitsOfTheBodiesOnTheHost) {
  if (!cuda_built()) GTEST_SKIP() << "this build has no cuda backend (no CUDA compiler found)";
  if (const std::string why = backend_unavailable("cuda"); !why.empty()) GTEST_SKIP() << why;
  for (const char* name : {"push", "pinch"}) {
    const HandsOutcome host = run_hands(name, make_cuda_bodies_on_host<float>());
    const HandsOutcome device = run_hands(name, make_backend("cuda"));
    EXPECT_TRUE(bitwise_equal(host.state, device.state)) << name;
    EXPECT_EQ(host.pressures, device.pressures) << name;
  }
}

TEST(CudaDevice, WithoutADeviceTheBackendIsRefusedClearly) {
  if (!cuda_built()) GTEST_SKIP() << "this build has no cuda backend (no CUDA compiler found)";
  if (backend_unavailable("cuda").empty()) GTEST_SKIP() << "a CUDA device is present";
  try {
    make_backend("cuda");
    ADD_FAILURE() << "make_backend(\"cuda\") should throw without a device";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no CUDA device"), std::string::npos) << what;
    EXPECT_NE(what.find("use --backend cpu"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tsg::test

// The tensegrity builder: spring counts and wiring for many parameter sets, equilibrium of the
// built shape, and its rigidity against the spring-compound baseline.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "backends/cpu.h"
#include "backends/reference.h"
#include "core/error.h"
#include "core/simulation.h"
#include "model/spring_compound.h"
#include "model/tensegrity.h"

namespace tsg::test {
namespace {

std::map<std::pair<SpringRole, SpringRole>, std::uint32_t> count_roles(const System& s) {
  std::map<std::pair<SpringRole, SpringRole>, std::uint32_t> out;
  for (const Spring& sp : s.springs) ++out[{sp.role_a, sp.role_b}];
  return out;
}

TEST(Tensegrity, CountsAndWiringFollowTheParameters) {
  int cases = 0;
  for (std::uint32_t n : {1u, 2u, 3u, 4u, 10u})
    for (std::uint32_t l : {1u, 2u, 5u, 10u})
      for (std::uint32_t b = 0; b < n; ++b)
        for (bool brace : {false, true})
          for (bool all : {false, true}) {
            TensegrityParams p;
            p.n_sections = n, p.section_length = l, p.bridge = b, p.twist_brace = brace;
            p.bridge_all_corners = all;
            System s;
            const ObjectNodes obj = add_tensegrity(s, p, CentreLine::straight({}, {1, 0, 0}), 3);
            const std::uint32_t sets = n + 1;
            // Expected counts, from the definition (SPEC section 3), not from the builder.
            EXPECT_EQ(obj.particles.size(), n * l);
            EXPECT_EQ(obj.anchor_sets.size(), sets);
            EXPECT_EQ(s.nodes.size(), n * l + 4 * sets);
            auto roles = count_roles(s);
            EXPECT_EQ((roles[{SpringRole::particle_particle, SpringRole::particle_particle}]),
                      n * l - 1);
            EXPECT_EQ((roles[{SpringRole::anchor_anchor, SpringRole::anchor_anchor}]), 6 * sets);
            EXPECT_EQ((roles[{SpringRole::anchor_particle, SpringRole::particle_anchor}]),
                      8 * n * l);
            EXPECT_EQ((roles[{SpringRole::bridge, SpringRole::bridge}]),
                      b ? (all ? 16 : 4) * (sets - b) : 0);
            EXPECT_EQ((roles[{SpringRole::brace, SpringRole::brace}]), brace ? 8 * n : 0);
            const TensegrityCounts c = tensegrity_counts(p);
            EXPECT_EQ(c.springs(), s.springs.size());
            EXPECT_EQ(c.particles + c.anchors, s.nodes.size());
            EXPECT_EQ(obj.spring_count, s.springs.size());

            // Wiring: every particle feels 4 anchors of each of its two sets with k_ap; an anchor
            // of set k feels the particles of the sections beside it, each with 1 / (their number).
            std::map<std::uint32_t, std::set<std::uint32_t>> anchors_of_particle,
                particles_of_anchor;
            std::map<std::uint32_t, double> k_pa;
            for (const Spring& sp : s.springs)
              if (sp.role_a == SpringRole::anchor_particle) {
                EXPECT_EQ(s.nodes.kind[sp.a], NodeKind::particle);
                EXPECT_EQ(s.nodes.kind[sp.b], NodeKind::anchor);
                EXPECT_DOUBLE_EQ(sp.k_a, p.k_ap);
                anchors_of_particle[sp.a].insert(sp.b);
                particles_of_anchor[sp.b].insert(sp.a);
                k_pa[sp.b] = sp.k_b;
              }
            for (std::uint32_t i : obj.particles) EXPECT_EQ(anchors_of_particle[i].size(), 8u);
            for (std::uint32_t k = 0; k < sets; ++k)
              for (std::uint32_t a : obj.anchor_sets[k]) {
                const std::uint32_t sections = (k > 0) + (k < n);
                const std::size_t joined = particles_of_anchor[a].size();
                EXPECT_EQ(joined, sections * l) << "set " << k;
                EXPECT_DOUBLE_EQ(k_pa[a], 1.0 / double(joined));
                for (std::uint32_t i : particles_of_anchor[a]) {
                  const std::uint32_t section = i /
                                                l;  // particles are numbered from 0 along the chain
                  EXPECT_TRUE(section + 1 == k || section == k)
                      << "anchor set " << k << " particle " << i;
                }
                EXPECT_EQ(s.nodes.object[a], 3u);
              }
            ++cases;
          }
  EXPECT_EQ(cases, 320);  // 4 section lengths x (1 + 2 + 3 + 4 + 10) bridges x 2 x 2 options
}

TEST(Tensegrity, AnchorSetsAreSquaresAcrossTheAxis) {
  TensegrityParams p;
  p.anchor_distance = 3.0;
  System s;
  const Vec3d dir = normalized(Vec3d{1, 2, -0.5});
  const ObjectNodes obj = add_tensegrity(s, p, CentreLine::straight({5, -2, 1}, dir), 0);
  for (std::size_t k = 0; k < obj.anchor_sets.size(); ++k) {
    const auto& set = obj.anchor_sets[k];
    Vec3d centre{};
    for (std::uint32_t a : set) centre += s.nodes.position[a] * 0.25;
    // The centre sits on the axis half a diameter beyond the particles it ends.
    const Vec3d expected = Vec3d{5, -2, 1} + dir * (double(k) * p.section_length - 0.5);
    EXPECT_LT(norm(centre - expected), 1e-12);
    for (int c = 0; c < 4; ++c) {
      const Vec3d r = s.nodes.position[set[c]] - centre;
      EXPECT_NEAR(norm(r), 3.0, 1e-12);
      EXPECT_NEAR(dot(r, dir), 0.0, 1e-12);
      EXPECT_NEAR(norm(s.nodes.position[set[(c + 1) % 4]] - s.nodes.position[set[c]]),
                  3.0 * std::sqrt(2.0), 1e-12);
    }
  }
}

TEST(Tensegrity, BadParametersAreRefusedByName) {
  auto message = [](TensegrityParams p) {
    try {
      System s;
      add_tensegrity(s, p, CentreLine::straight({}, {1, 0, 0}), 0);
    } catch (const ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TensegrityParams p;
  p.bridge = p.n_sections;
  EXPECT_NE(message(p).find("bridge must be below n_sections"), std::string::npos) << message(p);
  p = {};
  p.n_sections = 0;
  EXPECT_NE(message(p).find("n_sections"), std::string::npos);
  p = {};
  p.k_ap = -1;
  EXPECT_NE(message(p).find("k_ap"), std::string::npos);
  p = {};
  p.anchor_distance = 0;
  EXPECT_NE(message(p).find("anchor_distance"), std::string::npos);
  p = {};
  System s;
  EXPECT_THROW(add_tensegrity(s, p, CentreLine::path({{0, 0, 0}, {10, 0, 0}}, false), 0),
               ParameterError);  // a path shorter than the filament
}

TEST(SpringCompound, JoinsEveryPairWithinTheCutoff) {
  struct Case {
    std::array<std::uint32_t, 3> size;
    double cutoff;
    std::size_t springs;               // counted by hand
  } cases[] = {{{10, 1, 1}, 1.5, 9},   // chain: neighbours
               {{10, 1, 1}, 2.5, 17},  // and next neighbours
               {{3, 3, 1}, 1.5, 20},   // sheet: 6 + 6 edges, 8 diagonals of sqrt 2
               {{2, 2, 2}, 1.5, 24},   // cube: 12 edges, 12 face diagonals
               {{2, 2, 2}, 1.8, 28}};  // and the 4 body diagonals of sqrt 3
  for (const Case& c : cases) {
    System s;
    const ObjectNodes obj = add_spring_compound(s, lattice_points(c.size, 1.0), c.cutoff, 0.1, 0.5,
                                                0);
    EXPECT_EQ(obj.particles.size(), std::size_t(c.size[0] * c.size[1] * c.size[2]));
    EXPECT_EQ(s.springs.size(), c.springs) << c.size[0] << "x" << c.size[1] << "x" << c.size[2];
    EXPECT_EQ(s.nodes.size() - s.particle_count(), 0u);  // no anchors
  }
  System s;
  EXPECT_THROW(add_spring_compound(s, {}, 1.5, 0.1, 0.5, 0), ParameterError);
  EXPECT_THROW(add_spring_compound(s, lattice_points({2, 1, 1}, 1.0), 0, 0.1, 0.5, 0),
               ParameterError);
}

double max_displacement(const System& s, const NodeState& now) {
  double d = 0;
  for (std::size_t i = 0; i < now.position.size(); ++i)
    d = std::max(d, norm(now.position[i] - s.nodes.position[i]));
  return d;
}

// Largest |length - rest| over the springs.
double max_strain(const System& s, const NodeState& now) {
  double d = 0;
  for (const Spring& sp : s.springs)
    d = std::max(d, std::abs(norm(now.position[sp.b] - now.position[sp.a]) - sp.rest));
  return d;
}

// Built at rest lengths, an object feels no force: over 1000 cycles it stays where it was built
// (reference, double: every node within 1e-9 diameters, anywhere in space; the residual is
// round-off, ~1e-13). In float, coordinates are rounded to ~6e-8 |x|; the residual forces do
// not cancel (k_ap and k_pa differ, so the springs do not conserve momentum) and move the free
// object slowly as a whole (measured up to 1.5e-5 per 1000 cycles on the smooth curve), so the
// float check is on its shape: every spring stays within 1e-5 of its rest length. A wiring error
// (a rest length 1 % off) would move nodes by ~1e-2.
TEST(Tensegrity, BuiltShapeIsInEquilibrium) {
  const std::vector<std::vector<Vec3d>> paths = {
      {{-15, 0, 0}, {15, 0, 0}},
      {{-8, 8, -12}, {1, -10, 14}},
      {{0, 0, 15}, {0, 0, -15}},
      {{-16, 0, 0}, {-6, 4, 0}, {4, 0, 3}, {16, -2, 0}},    // smooth curve
      {{-7, -8, -2}, {8, -8, -2}, {8, 7, -2}, {8, 7, 3}}};  // polyline with corners
  for (std::size_t k = 0; k < paths.size(); ++k)
    for (bool brace : {false, true}) {
      TensegrityParams p;
      p.n_sections = 5;
      p.section_length = 6;
      p.twist_brace = brace;
      Environment env;
      for (Vec3d offset : {Vec3d{}, Vec3d{100, -50, 30}}) {
        std::vector<Vec3d> path = paths[k];
        for (Vec3d& x : path) x += offset;
        System s;
        add_tensegrity(s, p, CentreLine::path(path, k == 3), 0);
        Simulation ref(s, make_reference_backend(), env);
        ref.run(1000);
        EXPECT_LT(max_displacement(s, ref.state()), 1e-9) << "path " << k << " brace " << brace;
        if (!(offset == Vec3d{})) continue;
        Simulation fast(s, make_cpu_backend<float>(), env);
        fast.run(1000);
        EXPECT_LT(max_strain(s, fast.state()), 1e-5) << "path " << k << " (cpu, float)";
        EXPECT_LT(max_displacement(s, fast.state()), 1e-4) << "path " << k << " (cpu, float)";
      }
    }
}

// End deflection of a 100-particle chain clamped at one end and pushed at the other, after
// 80000 and 160000 cycles, as a tensegrity filament and as a spring compound of the same
// particles and constants.
std::pair<double, double> end_deflection(bool tensegrity) {
  TensegrityParams p;  // 10 x 10, k 0.1, anchor distance 2, bridge 1
  System s;
  ObjectNodes obj;
  if (tensegrity) {
    obj = add_tensegrity(s, p, CentreLine::straight({}, {1, 0, 0}), 0);
    for (std::uint32_t a : obj.anchor_sets[0]) s.nodes.fixed[a] = 1;
  } else {
    // Next-nearest neighbours too (cutoff 2.5): still a straight chain, as the thesis's
    // compound of one row of particles.
    obj = add_spring_compound(s, lattice_points({100, 1, 1}, 1.0), 2.5, p.k_pp, 0.5, 0);
    for (int i = 0; i < 10; ++i) s.nodes.fixed[obj.particles[std::size_t(i)]] = 1;  // the clamp
  }
  Environment env;
  Simulation sim(s, make_cpu_backend<double>(), env);
  for (std::size_t i = 90; i < 100; ++i) sim.set_force(obj.particles[i], {0, 1e-6, 0});
  sim.run(80000);
  const double early = sim.state().position[obj.particles.back()].y;
  sim.run(80000);
  return {early, sim.state().position[obj.particles.back()].y};
}

// A straight chain of springs has no bending stiffness: the compound keeps drifting under the
// load, while the tensegrity filament settles (its creep has a time constant of ~3e4 cycles,
// so it is still within 10 % of its final deflection at 80000).
TEST(Tensegrity, ResistsBendingFarMoreThanASpringCompound) {
  const auto [t80, t160] = end_deflection(true);
  const auto [c80, c160] = end_deflection(false);
  std::printf(
      "end deflection under 10 x 1e-6 after 80000 / 160000 cycles: tensegrity %.4g / "
      "%.4g, spring compound %.4g / %.4g (ratio %.1f at 160000)\n",
      t80, t160, c80, c160, c160 / t160);
  EXPECT_GT(t160, 0);
  EXPECT_LT(t160 - t80, 0.1 * t160);  // settled
  EXPECT_GT(c160, 1.8 * c80);         // still drifting
  EXPECT_GT(c160 / t160, 20.0);
}

}  // namespace
}  // namespace tsg::test

#include "backends/overdamped.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "backends/block_factor.h"
#include "backends/overdamped_lanes.h"
#include "core/error.h"
#include "core/philox.h"
#include "core/vec3.h"

namespace tsg {
namespace {

constexpr std::uint32_t no_node = std::numeric_limits<std::uint32_t>::max();

// The springs' kernel on eight lanes with AVX-512 where the processor has it (asked here, in
// code built for any x86-64).
#if defined(TSG_OVERDAMPED_AVX512)
const bool avx512 = __builtin_cpu_supports("avx512f");
#else
constexpr bool avx512 = false;
#endif

// A node without drag (an anchor) follows its springs within each step: its rows are force
// balance, K dx = F, held only by this fraction of its own stiffness (the constants it feels)
// on the diagonal, so that the free spin of an anchor set (a zero mode of K) stays determined.
// It must be far below the stiffness of the filament's softest bending mode as the anchor
// feels it (a few 1e-4 of its own at 100 particles, less where k_ap >> k_pa): a drag of 1e-3 of
// a particle's, tried first, slowed the real microtubule's bending 36-fold (docs/model.md).
constexpr double anchor_regularisation = 1e-9;

// A network's step starts from the factorisation its last step's Newton iteration made where
// that iteration corrected the step by at most this fraction (in norm): the network turned
// little since. Measured on the free filament of 12 x 5 particles at dt = tau_free (the step
// advice's limit is half of it): Lp / (EI / kT) 0.999 as without reuse at 0.2, 0.43 at 0.3 (the
// iteration from a stale start no longer converges); the swarm of examples/ at 0.3 ms reuses
// in 73 % of its steps (docs/performance.md).
constexpr double calm_correction = 0.2;

// Three independent standard normal numbers from a node's words in a cycle (Box-Muller on the
// exact (0, 1) floats of philox.h; tails cut at 5.8 sigma by their 24 bits).
Vec3d gaussian3(const Philox4& w) {
  constexpr double two_pi = 6.283185307179586;
  const double r1 = std::sqrt(-2 * std::log(open_unit<double>(w.v[0])));
  const double r2 = std::sqrt(-2 * std::log(open_unit<double>(w.v[2])));
  const double a1 = two_pi * open_unit<double>(w.v[1]);
  const double a2 = two_pi * open_unit<double>(w.v[3]);
  return {r1 * std::cos(a1), r1 * std::sin(a1), r2 * std::cos(a2)};
}

// A spring of a component: the local rows of its free ends (no_node: a fixed end).
struct Link {
  std::uint32_t spring;
  std::uint32_t a = no_node, b = no_node;
};
static_assert(LinkPlace::no_end == no_node);

struct Component {
  std::vector<std::uint32_t> nodes;  // free nodes, increasing
  std::vector<Link> links;
  std::vector<double> gamma;      // per local node: drag length (0: an anchor, no drag)
  std::vector<double> stiffness;  // per local node: the constants it feels
  std::vector<double> theta;      // per local node: its rows' implicitness
  // A spanning tree of the network (breadth first from local node 0): each other node's link
  // towards its parent, in an order where the parent comes first.
  std::vector<std::uint32_t> tree_order, tree_link;
  std::vector<double> scale;  // per local node: its rows' factor that makes A symmetric (or 1)
  bool symmetric = true;      // with those factors
  std::uint32_t shape = 0;    // components of one shape have the same nodes and links
  bool changed = true;        // the spring constants or the implicitness changed
  double implicitness = 0;    // of the last step
};

// Components of one shape and symmetry (copies of an object), up to eight, factorised and
// solved together: one lane each (block_factor.h), the other lanes of a batch of fewer than
// eight holding the identity.
struct Batch {
  std::vector<std::uint32_t> members;
  BlockFactor factor;
  std::vector<double> b;
  std::vector<double> forces;  // the step's explicit and thermal forces (lanes' layout, unscaled)
  std::vector<double> b0, dx;  // Newton's iterations: the first right-hand side, the step
  // Whether the factor holds the factorisation of the last step's Newton iteration, and the
  // constants it was made with; per lane, whether that iteration's correction was small
  // (calm), so that its member's next step may start from it (OverdampedStep::Impl::step).
  bool factored = false;
  double factored_time_step = 0, factored_viscosity = 0;
  std::vector<std::uint8_t> calm;
  std::vector<double> kept;  // the step from the kept factorisation, where lanes differ
  // Per link of the shape: where its blocks lie (ab: the stored one of (a, b), (b, a) where
  // symmetric); per link and lane, what the springs' kernel reads (overdamped_lanes.h).
  std::vector<LinkPlace> places;
  std::vector<std::uint32_t> node_a, node_b;
  std::vector<double> rest, k_a, k_b, c_a, c_b;
};
constexpr std::uint32_t batch_lanes = 8;

// Union-find over the free nodes joined by springs.
std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::vector<std::uint32_t> spring_networks(const std::vector<std::uint8_t>& fixed,
                                           std::size_t springs, const EndsOf& ends) {
  const std::size_t n = fixed.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t s = 0; s < springs; ++s) {
    const auto [a, b] = ends(s);
    if (!fixed[a] && !fixed[b]) parent[find(parent, a)] = find(parent, b);
  }
  std::vector<std::uint32_t> of(n, no_component), index_of_root(n, no_component);
  std::uint32_t networks = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (fixed[i]) continue;
    std::uint32_t& index = index_of_root[find(parent, i)];
    if (index == no_component) index = networks++;
    of[i] = index;
  }
  return of;
}

std::vector<std::uint32_t> spring_networks(const std::vector<std::uint8_t>& fixed,
                                           const std::vector<double>& drag_length,
                                           std::size_t springs, const EndsOf& ends) {
  std::vector<std::uint32_t> of = spring_networks(fixed, springs, ends);
  std::vector<std::uint8_t> dragged;
  for (std::size_t i = 0; i < of.size(); ++i)
    if (of[i] != no_component) {
      if (of[i] >= dragged.size()) dragged.resize(of[i] + 1, 0);
      dragged[of[i]] = dragged[of[i]] || drag_length[i] > 0;
    }
  for (std::uint32_t i = 0; i < of.size(); ++i)
    if (of[i] != no_component && !dragged[of[i]])
      throw ParameterError("overdamped dynamics: node " + std::to_string(i) +
                           " and the nodes joined to it have no drag (drag length 0): "
                           "nothing holds them in a liquid");
  return of;
}

struct OverdampedStep::Impl {
  std::vector<Spring> springs;
  std::vector<double> drag_length;
  std::vector<std::uint8_t> fixed;
  std::vector<std::uint32_t> ids;  // per node, its id in the whole system (empty: its index)
  std::vector<Component> components;
  bool analysed = false;
  std::vector<Batch> batches;
  bool grouped = false;

  std::uint32_t id(std::uint32_t node) const { return ids.empty() ? node : ids[node]; }

  void analyse() {
    const std::vector<std::uint32_t> component_of = spring_networks(
        fixed, drag_length, springs.size(), [&](std::size_t s) {
          return std::pair{springs[s].a, springs[s].b};
        });
    const std::size_t n = fixed.size();
    std::vector<std::uint32_t> local(n, no_node);
    components.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      if (fixed[i]) continue;
      if (component_of[i] >= components.size()) components.resize(component_of[i] + 1);
      Component& c = components[component_of[i]];
      local[i] = std::uint32_t(c.nodes.size());
      c.nodes.push_back(i);
    }
    for (std::uint32_t s = 0; s < springs.size(); ++s) {
      const Spring& sp = springs[s];
      if (fixed[sp.a] && fixed[sp.b]) continue;
      Link l{s};
      if (!fixed[sp.a]) l.a = local[sp.a];
      if (!fixed[sp.b]) l.b = local[sp.b];
      components[component_of[fixed[sp.a] ? sp.b : sp.a]].links.push_back(l);
    }
    for (Component& c : components) {
      for (std::uint32_t i : c.nodes) c.gamma.push_back(drag_length[i]);
      spanning_tree(c);
    }
    // The shapes: components of the same nodes' count and links (local ends) share a pattern.
    std::map<std::vector<std::uint32_t>, std::uint32_t> shapes;
    for (Component& c : components) {
      std::vector<std::uint32_t> key{std::uint32_t(c.nodes.size())};
      for (const Link& e : c.links) key.insert(key.end(), {e.a, e.b});
      c.shape = shapes.try_emplace(std::move(key), std::uint32_t(shapes.size())).first->second;
    }
    analysed = true;
    grouped = false;
  }

  static void spanning_tree(Component& c) {
    std::vector<std::vector<std::uint32_t>> links_of(c.nodes.size());
    for (std::uint32_t e = 0; e < c.links.size(); ++e)
      if (c.links[e].a != no_node && c.links[e].b != no_node) {
        links_of[c.links[e].a].push_back(e);
        links_of[c.links[e].b].push_back(e);
      }
    std::vector<std::uint8_t> seen(c.nodes.size(), 0);
    c.tree_link.assign(c.nodes.size(), 0);
    c.tree_order = {0};
    seen[0] = 1;
    for (std::size_t q = 0; q < c.tree_order.size(); ++q) {
      const std::uint32_t from = c.tree_order[q];
      for (std::uint32_t e : links_of[from]) {
        const std::uint32_t to = c.links[e].a == from ? c.links[e].b : c.links[e].a;
        if (seen[to]) continue;
        seen[to] = 1;
        c.tree_link[to] = e;
        c.tree_order.push_back(to);
      }
    }
  }

  // The constant a link's end at local node l feels.
  double felt(const Component& c, const Link& e, std::uint32_t l) const {
    const Spring& s = springs[e.spring];
    return c.theta[l] * (l == e.a ? s.k_a : s.k_b);
  }

  // Row factors s_i with s_i theta_i k_i = s_j theta_j k_j for every spring (k_i the constant
  // node i feels): they exist when the forces have an energy after scaling (the overdamped
  // dynamics' tensegrity objects, with one k_pa: docs/model.md), and then s A is symmetric
  // and factorised as such. Found along the spanning tree, checked on every spring; false
  // (every factor 1, the matrix as it is) where they do not exist.
  bool symmetric_scales(Component& c) const {
    c.scale.assign(c.nodes.size(), 1.0);
    bool exist = c.tree_order.size() == c.nodes.size();
    for (std::size_t q = 1; exist && q < c.tree_order.size(); ++q) {
      const std::uint32_t l = c.tree_order[q];
      const Link& e = c.links[c.tree_link[l]];
      const std::uint32_t p = l == e.a ? e.b : e.a;
      const double mine = felt(c, e, l), theirs = felt(c, e, p);
      exist = mine > 0 && theirs > 0;
      if (exist) c.scale[l] = c.scale[p] * theirs / mine;
    }
    for (const Link& e : c.links) {
      if (!exist) break;
      if (e.a == no_node || e.b == no_node) continue;
      const double mine = c.scale[e.a] * felt(c, e, e.a), theirs = c.scale[e.b] * felt(c, e, e.b);
      exist = std::abs(mine - theirs) <= 1e-12 * std::max(mine, theirs);
    }
    if (!exist) c.scale.assign(c.nodes.size(), 1.0);
    return exist;
  }

  // After new spring constants or implicitness: the rows' constants and factors.
  void prepare(Component& c, double implicitness) {
    c.implicitness = implicitness;
    c.theta.resize(c.nodes.size());
    c.stiffness.assign(c.nodes.size(), 0.0);
    for (std::uint32_t l = 0; l < c.nodes.size(); ++l)
      c.theta[l] = c.gamma[l] > 0 ? implicitness : 1.0;
    for (const Link& e : c.links) {
      if (e.a != no_node) c.stiffness[e.a] += springs[e.spring].k_a;
      if (e.b != no_node) c.stiffness[e.b] += springs[e.spring].k_b;
    }
    const bool symmetric = symmetric_scales(c);
    if (symmetric != c.symmetric) grouped = false;
    c.symmetric = symmetric;
    c.changed = false;
  }

  // The components in batches of one shape and symmetry, in increasing order of
  // component within each (so that a step does not depend on the threads); each batch's
  // pattern analysed, where its links' blocks lie found, and its lanes' springs read.
  void group() {
    std::map<std::pair<std::uint32_t, bool>, std::vector<std::uint32_t>> kinds;
    for (std::uint32_t p = 0; p < components.size(); ++p)
      kinds[{components[p].shape, components[p].symmetric}].push_back(p);
    batches.clear();
    for (const auto& [kind, members] : kinds)
      for (std::size_t first = 0; first < members.size(); first += batch_lanes) {
        Batch& batch = batches.emplace_back();
        batch.members.assign(members.begin() + first,
                             members.begin() + std::min(members.size(), first + batch_lanes));
        const Component& c = components[batch.members[0]];
        std::vector<std::pair<std::uint32_t, std::uint32_t>> couplings;
        for (const Link& e : c.links)
          if (e.a != no_node && e.b != no_node) couplings.emplace_back(e.a, e.b);
        const std::uint32_t lanes = batch.members.size() > 1 ? batch_lanes : 1;
        batch.factor.analyse(std::uint32_t(c.nodes.size()), couplings, kind.second, lanes);
        batch.b.assign(3 * std::size_t(lanes) * c.nodes.size(), 0.0);
        batch.places.clear();
        for (const Link& e : c.links) {
          LinkPlace& p = batch.places.emplace_back();
          p.a = e.a, p.b = e.b;
          if (e.a != no_node) p.diagonal_a = batch.factor.block(e.a, e.a);
          if (e.b != no_node) p.diagonal_b = batch.factor.block(e.b, e.b);
          if (e.a == no_node || e.b == no_node) continue;
          p.ab = batch.factor.stored(e.a, e.b) ? batch.factor.block(e.a, e.b)
                                               : batch.factor.block(e.b, e.a);
          p.ba = batch.factor.block(e.b, e.a);
        }
        refresh(batch);
      }
    grouped = true;
  }

  // The springs' ends, constants and block coefficients of every lane (after a prepare); a lane
  // without a network takes the first one's ends and nothing else (it adds zeros).
  void refresh(Batch& batch) const {
    batch.factored = false;
    const std::uint32_t W = batch.factor.lanes();
    const std::size_t links = batch.places.size();
    for (auto* v : {&batch.node_a, &batch.node_b}) v->assign(links * W, 0);
    for (auto* v : {&batch.rest, &batch.k_a, &batch.k_b, &batch.c_a, &batch.c_b})
      v->assign(links * W, 0.0);
    for (std::uint32_t lane = 0; lane < W; ++lane) {
      const bool held = lane < batch.members.size();
      const Component& c = components[batch.members[held ? lane : 0]];
      for (std::size_t n = 0; n < links; ++n) {
        const Link& e = c.links[n];
        const Spring& s = springs[e.spring];
        const std::size_t at = n * W + lane;
        batch.node_a[at] = s.a, batch.node_b[at] = s.b;
        if (!held) continue;
        batch.rest[at] = s.rest, batch.k_a[at] = s.k_a, batch.k_b[at] = s.k_b;
        if (e.a != no_node) batch.c_a[at] = c.scale[e.a] * c.theta[e.a] * s.k_a;
        if (e.b != no_node) batch.c_b[at] = c.scale[e.b] * c.theta[e.b] * s.k_b;
      }
    }
  }

  // The members' explicit and thermal forces into the batch's `forces`, a node of all lanes at
  // a time: what a step's right-hand side holds whatever the springs do.
  void explicit_forces(Batch& batch, const OverdampedConstants& k, std::uint64_t cycle,
                       const std::vector<Vec3d>& f) const {
    const std::uint32_t W = batch.factor.lanes();
    batch.forces.assign(batch.b.size(), 0.0);
    const auto nodes = std::uint32_t(components[batch.members[0]].nodes.size());
    for (std::uint32_t l = 0; l < nodes; ++l) {
      double* bl = batch.forces.data() + 3 * std::size_t(W) * l;
      for (std::uint32_t lane = 0; lane < batch.members.size(); ++lane) {
        const Component& c = components[batch.members[lane]];
        const std::uint32_t i = c.nodes[l];
        const double gamma = k.viscosity * c.gamma[l];
        Vec3d force = f[i];
        if (gamma > 0 && k.kT > 0)
          force += gaussian3(random_words(k.seed, id(i), cycle, 1)) *
                   std::sqrt(2 * k.kT * gamma / k.time_step);
        bl[lane] = force.x, bl[W + lane] = force.y, bl[2 * W + lane] = force.z;
      }
    }
  }

  // The right-hand side at x into b: the step's forces and the springs' at x, rows scaled; with
  // `matrix`, the members' matrices at x too (the diagonals and the springs linearised there)
  // into their lanes of the factor, else the factor is left as it is.
  void assemble(Batch& batch, const OverdampedConstants& k, const std::vector<Vec3d>& x,
                bool matrix) const {
    BlockFactor& factor = batch.factor;
    const std::uint32_t W = factor.lanes();
    const auto members = std::uint32_t(batch.members.size());
    double* v = matrix ? factor.values() : nullptr;
    double* b = batch.b.data();
    std::copy(batch.forces.begin(), batch.forces.end(), batch.b.begin());
    const auto nodes = std::uint32_t(components[batch.members[0]].nodes.size());
    if (matrix) {
      factor.zero();
      for (std::uint32_t l = 0; l < nodes; ++l) {
        double* d = v + 9 * std::size_t(W) * factor.block(l, l);
        for (std::uint32_t lane = 0; lane < members; ++lane) {
          const Component& c = components[batch.members[lane]];
          for (int a = 0; a < 3; ++a) d[4 * a * W + lane] = c.scale[l] * diagonal_of(c, l, k);
        }
        for (std::uint32_t lane = members; lane < W; ++lane)  // the identity
          for (int a = 0; a < 3; ++a) d[4 * a * W + lane] = 1;
      }
    }
    const LinkLanes in{batch.node_a.data(), batch.node_b.data(), batch.rest.data(),
                       batch.k_a.data(),    batch.k_b.data(),    batch.c_a.data(),
                       batch.c_b.data()};
    static_assert(sizeof(Vec3d) == 3 * sizeof(double));
    const auto* xs = reinterpret_cast<const double*>(x.data());
    const bool symmetric = factor.symmetric();
    if (W == 1)
      lanes::add_springs<1>(batch.places.data(), batch.places.size(), in, xs, symmetric, v, b);
    else if (avx512)
      add_springs_8_avx512(batch.places.data(), batch.places.size(), in, xs, symmetric, v, b);
    else
      lanes::add_springs<batch_lanes>(batch.places.data(), batch.places.size(), in, xs, symmetric,
                                      v, b);
    for (std::uint32_t lane = 0; lane < members; ++lane) {
      const Component& c = components[batch.members[lane]];
      for (std::size_t r = 0; r < 3 * std::size_t(nodes); ++r) b[r * W + lane] *= c.scale[r / 3];
    }
  }

  // One batch's step; returns the first node of a member whose solve failed or left it
  // non-finite (no_node if none). A member whose factorisation failed does not move.
  //
  // With Newton's iterations, a member whose last step's iteration was calm solves its first,
  // linearised, system with the factorisation that iteration left: of its matrix at the last
  // step's first estimate of where it would end, a correction away from this step's x. The
  // iteration then linearises at this step's estimate as before. One factorisation a step
  // instead of two where every member of the batch reuses; where some do, the batch solves
  // with both and each member takes its own, so that a member's step does not depend on the
  // others in its batch.
  std::uint32_t step(Batch& batch, const OverdampedConstants& k, std::uint64_t cycle,
                     std::vector<Vec3d>& x, const std::vector<Vec3d>& f, std::vector<Vec3d>& dx) {
    BlockFactor& factor = batch.factor;
    const std::uint32_t W = factor.lanes();
    const auto members = std::uint32_t(batch.members.size());
    explicit_forces(batch, k, cycle, f);
    const bool kept = k.newton_iterations > 0 && batch.factored &&
                      batch.factored_time_step == k.time_step &&
                      batch.factored_viscosity == k.viscosity;
    std::uint32_t reusing = 0;  // the calm members, where the factor is kept
    for (std::uint32_t lane = 0; kept && lane < members; ++lane) reusing += batch.calm[lane];
    const bool mixed = reusing > 0 && reusing < members;
    if (reusing > 0) {  // the kept factorisation's solve, before a new matrix takes its place
      assemble(batch, k, x, false);
      if (mixed) {
        batch.kept = batch.b;
        factor.solve(batch.kept);
      }
    }
    if (reusing < members) {
      assemble(batch, k, x, true);
      factor.factorize();
    }
    if (k.newton_iterations > 0) batch.b0 = batch.b;
    factor.solve(batch.b);
    for (std::uint32_t lane = 0; mixed && lane < members; ++lane)
      if (batch.calm[lane])
        for (std::size_t q = lane; q < batch.b.size(); q += W) batch.b[q] = batch.kept[q];
    for (std::uint32_t n = 0; n < k.newton_iterations; ++n) iterate(batch, k, x);
    batch.factored = k.newton_iterations > 0;
    batch.factored_time_step = k.time_step, batch.factored_viscosity = k.viscosity;
    std::uint32_t bad = no_node;
    for (std::uint32_t lane = 0; lane < members; ++lane) {
      const Component& c = components[batch.members[lane]];
      if (factor.failed(lane) || !advance(c, batch.b, W, lane, x, dx))
        bad = std::min(bad, id(c.nodes[0]));
    }
    return bad;
  }

  // One Newton iteration on the nonlinear step: with b holding the step dx so far, the step's
  // equation G(dx) = D dx - (1 - theta) F_s(x) - theta F_s(x + dx) - F_explicit - xi = 0 (D the
  // diagonal of drag / dt or an anchor's regularisation, theta 1 on an anchor's rows, all rows
  // scaled) linearised again at x + dx, J(x + dx) delta = -G(dx), and b <- dx + delta. The
  // explicit and thermal forces stay those of the step's start.
  void iterate(Batch& batch, const OverdampedConstants& k, std::vector<Vec3d>& x) {
    BlockFactor& factor = batch.factor;
    const std::uint32_t W = factor.lanes();
    const auto members = std::uint32_t(batch.members.size());
    const auto nodes = std::uint32_t(components[batch.members[0]].nodes.size());
    batch.dx = batch.b;
    // The members' nodes to x + dx while the matrix and forces are taken there (no other batch
    // reads them: networks share only fixed nodes, which do not move).
    const auto shift = [&](double sign) {
      for (std::uint32_t lane = 0; lane < members; ++lane) {
        const Component& c = components[batch.members[lane]];
        for (std::uint32_t l = 0; l < nodes; ++l) {
          const double* d = batch.dx.data() + 3 * std::size_t(W) * l + lane;
          x[c.nodes[l]] += Vec3d{d[0], d[W], d[2 * W]} * sign;
        }
      }
    };
    shift(1);
    assemble(batch, k, x, true);
    shift(-1);
    for (std::uint32_t lane = 0; lane < members; ++lane) {
      const Component& c = components[batch.members[lane]];
      for (std::uint32_t l = 0; l < nodes; ++l) {
        const double theta = c.theta[l], diagonal = c.scale[l] * diagonal_of(c, l, k);
        for (std::size_t r = 0; r < 3; ++r) {
          const std::size_t q = (3 * std::size_t(l) + r) * W + lane;
          batch.b[q] = (1 - theta) * batch.b0[q] + theta * batch.b[q] - diagonal * batch.dx[q];
        }
      }
    }
    factor.factorize();
    factor.solve(batch.b);
    batch.calm.assign(W, 0);
    for (std::uint32_t lane = 0; lane < members; ++lane) {
      double correction = 0, step = 0;
      for (std::size_t q = lane; q < batch.b.size(); q += W) {
        correction += batch.b[q] * batch.b[q];
        step += batch.dx[q] * batch.dx[q];
      }
      batch.calm[lane] = correction <= calm_correction * calm_correction * step;
    }
    for (std::size_t q = 0; q < batch.b.size(); ++q) batch.b[q] += batch.dx[q];
  }

  // A node's diagonal: its drag over the step, or an anchor's regularisation.
  static double diagonal_of(const Component& c, std::uint32_t l, const OverdampedConstants& k) {
    const double gamma = k.viscosity * c.gamma[l];
    return gamma > 0 ? gamma / k.time_step : anchor_regularisation * c.stiffness[l];
  }

  // The component's nodes moved by its lane of the solution; false when one became non-finite.
  static bool advance(const Component& c, const std::vector<double>& b, std::uint32_t W,
                      std::uint32_t lane, std::vector<Vec3d>& x, std::vector<Vec3d>& dx) {
    bool finite = true;
    for (std::uint32_t l = 0; l < c.nodes.size(); ++l) {
      const std::uint32_t i = c.nodes[l];
      const double* bl = b.data() + 3 * std::size_t(W) * l + lane;
      dx[i] = {bl[0], bl[W], bl[2 * W]};
      x[i] += dx[i];
      finite = finite && is_finite(x[i]);
    }
    return finite;
  }
};

OverdampedStep::OverdampedStep() : impl_(std::make_unique<Impl>()) {}
OverdampedStep::~OverdampedStep() = default;
OverdampedStep::OverdampedStep(OverdampedStep&&) noexcept = default;
OverdampedStep& OverdampedStep::operator=(OverdampedStep&&) noexcept = default;

void OverdampedStep::load(const System& system) {
  load(system.springs, system.nodes.fixed, system.nodes.drag_length);
}

void OverdampedStep::load(std::vector<Spring> springs, std::vector<std::uint8_t> fixed,
                          std::vector<double> drag_length, std::vector<std::uint32_t> ids) {
  impl_->springs = std::move(springs);
  impl_->drag_length = std::move(drag_length);
  impl_->fixed = std::move(fixed);
  impl_->ids = std::move(ids);
  impl_->components.clear();
  impl_->analysed = false;
}

void OverdampedStep::update_springs(const std::vector<Spring>& springs) {
  for (std::size_t s = 0; s < springs.size(); ++s) {
    impl_->springs[s].rest = springs[s].rest;
    impl_->springs[s].k_a = springs[s].k_a;
    impl_->springs[s].k_b = springs[s].k_b;
  }
  for (Component& c : impl_->components) c.changed = true;
}

std::uint32_t OverdampedStep::step(const OverdampedConstants& c, std::uint64_t cycle,
                                   std::vector<Vec3d>& x, const std::vector<Vec3d>& f,
                                   std::vector<Vec3d>& dx, int threads) {
  Impl& m = *impl_;
  if (!m.analysed) m.analyse();
  bool prepared = false;
  for (Component& part : m.components)
    if (part.changed || part.implicitness != c.implicitness) {
      m.prepare(part, c.implicitness);
      prepared = true;
    }
  if (!m.grouped)
    m.group();
  else if (prepared)
    for (Batch& batch : m.batches) m.refresh(batch);
  std::vector<Batch>& batches = m.batches;
  std::uint32_t bad = no_node;
  // Batches are independent: each thread takes whole ones, so the result does not depend on
  // the threads.
#pragma omp parallel for schedule(dynamic, 1) reduction(min    \
                                                        : bad) \
    num_threads(threads) if (batches.size() > 1 && threads > 1)
  for (std::size_t p = 0; p < batches.size(); ++p)
    bad = std::min(bad, m.step(batches[p], c, cycle, x, f, dx));
  return bad;
}

}  // namespace tsg

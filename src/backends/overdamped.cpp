#include "backends/overdamped.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/philox.h"
#include "core/physics.h"

namespace tsg {
namespace {

constexpr std::uint32_t no_node = std::numeric_limits<std::uint32_t>::max();

// A node without drag (an anchor) follows its springs within each step: its rows are force
// balance, K dx = F, held only by this fraction of its own stiffness (the constants it feels)
// on the diagonal, so that the free spin of an anchor set (a zero mode of K) stays determined.
// It must be far below the stiffness of the filament's softest bending mode as the anchor
// feels it (a few 1e-4 of its own at 100 particles, less where k_ap >> k_pa): a drag of 1e-3 of
// a particle's, tried first, slowed the real microtubule's bending 36-fold (docs/model.md).
constexpr double anchor_regularisation = 1e-9;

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

// Where the nine entries of one 3x3 block lie in the matrix's values.
using Block = std::array<std::ptrdiff_t, 9>;

struct SpringEnd {
  std::uint32_t spring;
  bool is_b;                    // the end felt is spring.b (else spring.a)
  std::uint32_t row;            // local node of the end felt
  Block diagonal;               // its own block
  Block off = {};               // the block coupling it to the other end, if that end is free
  bool coupled = false;         // the other end is free (in the component)
  std::uint32_t other_row = 0;  // local node of the other end, when coupled
};

struct Component {
  std::vector<std::uint32_t> nodes;  // free nodes, increasing
  std::vector<SpringEnd> ends;
  std::vector<Block> drag_block;  // per local node: its diagonal block
  std::vector<double> gamma;      // per local node: drag length (0: an anchor, no drag)
  std::vector<double> stiffness;  // per local node: the constants it feels, this step
  // A spanning tree of the network (breadth first from local node 0): each other node's end
  // towards its parent, in an order where the parent comes first.
  std::vector<std::uint32_t> tree_order, tree_end;
  std::vector<double> scale;  // per local node: its rows' factor that makes A symmetric
  Eigen::SparseMatrix<double> A;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool lu_analysed = false;
  Eigen::VectorXd b, u;
};

// Union-find over the free nodes joined by springs.
std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

Block block_at(Eigen::SparseMatrix<double>& A, Eigen::Index row, Eigen::Index col) {
  Block b;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) b[3 * r + c] = &A.coeffRef(row + r, col + c) - A.valuePtr();
  return b;
}

// K's block of one spring end: the derivative of the force it feels by the other end's
// position, k [P + max(0, 1 - rest/len)(I - P)], P the projector on the spring. The transverse
// term of a compressed spring (negative) is left out, so that the matrix stays well posed.
std::array<double, 9> spring_block(Vec3d d, double rest, double k) {
  const double len = norm(d);
  std::array<double, 9> m{};
  if (len == 0) return m;
  const double e[3] = {d.x / len, d.y / len, d.z / len};
  const double t = std::max(0.0, 1 - rest / len);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[3 * r + c] = k * ((1 - t) * e[r] * e[c] + (r == c ? t : 0));
  return m;
}

}  // namespace

struct OverdampedStep::Impl {
  std::vector<Spring> springs;
  std::vector<double> drag_length;
  std::vector<std::uint8_t> fixed;
  std::deque<Component> components;  // a deque: SparseLU cannot move
  bool analysed = false;

  void analyse() {
    const std::size_t n = fixed.size();
    std::vector<std::uint32_t> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    for (const Spring& s : springs)
      if (!fixed[s.a] && !fixed[s.b]) parent[find(parent, s.a)] = find(parent, s.b);
    std::vector<std::uint32_t> index_of_root(n, no_node), local(n, no_node), component_of(n);
    components.clear();
    for (std::uint32_t i = 0; i < n; ++i) {
      if (fixed[i]) continue;
      const std::uint32_t r = find(parent, i);
      if (index_of_root[r] == no_node) {
        index_of_root[r] = std::uint32_t(components.size());
        components.emplace_back();
      }
      Component& c = components[index_of_root[r]];
      component_of[i] = index_of_root[r];
      local[i] = std::uint32_t(c.nodes.size());
      c.nodes.push_back(i);
    }
    for (std::uint32_t s = 0; s < springs.size(); ++s)
      for (bool is_b : {false, true}) {
        const std::uint32_t i = is_b ? springs[s].b : springs[s].a;
        const std::uint32_t j = is_b ? springs[s].a : springs[s].b;
        if (fixed[i]) continue;
        SpringEnd e{};
        e.spring = s;
        e.is_b = is_b;
        e.row = local[i];
        e.coupled = !fixed[j];
        e.other_row = e.coupled ? local[j] : 0;
        components[component_of[i]].ends.push_back(e);
      }
    for (Component& c : components) {
      const auto size = Eigen::Index(3 * c.nodes.size());
      std::vector<Eigen::Triplet<double>> t;
      auto pattern = [&](std::uint32_t r, std::uint32_t col) {
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) t.emplace_back(3 * r + a, 3 * col + b, 1.0);
      };
      for (std::uint32_t l = 0; l < c.nodes.size(); ++l) pattern(l, l);
      for (const SpringEnd& e : c.ends) {
        const Spring& s = springs[e.spring];
        if (e.coupled) pattern(e.row, local[e.is_b ? s.a : s.b]);
      }
      c.A.resize(size, size);
      c.A.setFromTriplets(t.begin(), t.end());
      c.A.makeCompressed();
      for (std::uint32_t l = 0; l < c.nodes.size(); ++l)
        c.drag_block.push_back(block_at(c.A, 3 * l, 3 * l));
      for (SpringEnd& e : c.ends) {
        const Spring& s = springs[e.spring];
        e.diagonal = block_at(c.A, 3 * e.row, 3 * e.row);
        if (e.coupled) e.off = block_at(c.A, 3 * e.row, 3 * local[e.is_b ? s.a : s.b]);
      }
      bool any = false;
      for (std::uint32_t i : c.nodes) {
        c.gamma.push_back(drag_length[i]);
        any = any || drag_length[i] > 0;
      }
      if (!any)
        throw ParameterError("overdamped dynamics: node " + std::to_string(c.nodes[0]) +
                             " and the nodes joined to it have no drag (drag length 0): "
                             "nothing holds them in a liquid");
      c.stiffness.resize(c.nodes.size());
      spanning_tree(c);
      c.llt.analyzePattern(c.A);
      c.b.resize(size);
    }
    analysed = true;
  }

  static void spanning_tree(Component& c) {
    std::vector<std::vector<std::uint32_t>> ends_of(c.nodes.size());
    for (std::uint32_t e = 0; e < c.ends.size(); ++e)
      if (c.ends[e].coupled) ends_of[c.ends[e].other_row].push_back(e);  // ends felt from it
    std::vector<std::uint8_t> seen(c.nodes.size(), 0);
    c.tree_end.assign(c.nodes.size(), 0);
    c.tree_order = {0};
    seen[0] = 1;
    for (std::size_t q = 0; q < c.tree_order.size(); ++q)
      for (std::uint32_t e : ends_of[c.tree_order[q]])
        if (!seen[c.ends[e].row]) {
          seen[c.ends[e].row] = 1;
          c.tree_end[c.ends[e].row] = e;
          c.tree_order.push_back(c.ends[e].row);
        }
    c.scale.resize(c.nodes.size());
  }

  // Row factors s_i with s_i theta_i k_i = s_j theta_j k_j for every spring (k_i the constant
  // node i feels): they exist when the forces have an energy after scaling (the overdamped
  // dynamics' tensegrity objects, with one k_pa: docs/model.md), and then s A is symmetric
  // positive definite and Cholesky solves it. Found along the spanning tree, checked on every
  // spring; false (LU then) where they do not exist.
  bool symmetric_scales(Component& c, const OverdampedConstants& k) const {
    const auto felt = [&](const SpringEnd& e, bool own) {
      const Spring& s = springs[e.spring];
      return (own == e.is_b) ? s.k_b : s.k_a;  // own: the end's node; else the other node
    };
    const auto theta = [&](std::uint32_t l) { return c.gamma[l] > 0 ? k.implicitness : 1.0; };
    c.scale[0] = 1;
    for (std::size_t q = 1; q < c.tree_order.size(); ++q) {
      const std::uint32_t l = c.tree_order[q];
      const SpringEnd& e = c.ends[c.tree_end[l]];
      const double mine = theta(l) * felt(e, true), theirs = theta(e.other_row) * felt(e, false);
      if (!(mine > 0 && theirs > 0)) return false;
      c.scale[l] = c.scale[e.other_row] * theirs / mine;
    }
    if (c.tree_order.size() != c.nodes.size()) return false;
    for (const SpringEnd& e : c.ends) {
      if (!e.coupled) continue;
      const double mine = c.scale[e.row] * theta(e.row) * felt(e, true);
      const double theirs = c.scale[e.other_row] * theta(e.other_row) * felt(e, false);
      if (!(std::abs(mine - theirs) <= 1e-12 * std::max(mine, theirs))) return false;
    }
    return true;
  }

  // One component's step; returns false when its solve fails or leaves it non-finite.
  bool step(Component& c, const OverdampedConstants& k, std::uint64_t cycle, std::vector<Vec3d>& x,
            const std::vector<Vec3d>& f, std::vector<Vec3d>& dx) {
    double* value = c.A.valuePtr();
    std::fill(value, value + c.A.nonZeros(), 0.0);
    std::fill(c.stiffness.begin(), c.stiffness.end(), 0.0);
    for (const SpringEnd& e : c.ends) {
      const Spring& s = springs[e.spring];
      c.stiffness[e.row] += e.is_b ? s.k_b : s.k_a;
    }
    for (std::uint32_t l = 0; l < c.nodes.size(); ++l) {
      const std::uint32_t i = c.nodes[l];
      const double gamma = k.viscosity * c.gamma[l];
      const double diagonal = gamma > 0 ? gamma / k.time_step
                                        : anchor_regularisation * c.stiffness[l];
      for (int a = 0; a < 3; ++a) value[c.drag_block[l][4 * a]] = diagonal;
      Vec3d force = f[i];
      if (gamma > 0 && k.kT > 0)
        force += gaussian3(random_words(k.seed, i, cycle, 1)) *
                 std::sqrt(2 * k.kT * gamma / k.time_step);
      c.b.segment<3>(3 * l) << force.x, force.y, force.z;
    }
    for (const SpringEnd& e : c.ends) {
      const Spring& s = springs[e.spring];
      const std::uint32_t i = e.is_b ? s.b : s.a, j = e.is_b ? s.a : s.b;
      const double k_i = e.is_b ? s.k_b : s.k_a;
      const double theta = c.gamma[e.row] > 0 ? k.implicitness : 1.0;
      const Vec3d fs = spring_force(x[i], x[j], s.rest, k_i);
      c.b.segment<3>(3 * e.row) += Eigen::Vector3d(fs.x, fs.y, fs.z);
      const std::array<double, 9> m = spring_block(x[j] - x[i], s.rest, theta * k_i);
      for (int q = 0; q < 9; ++q) {
        value[e.diagonal[q]] += m[q];
        if (e.coupled) value[e.off[q]] -= m[q];
      }
    }
    if (symmetric_scales(c, k)) {
      const int* row = c.A.innerIndexPtr();
      for (Eigen::Index n = 0; n < c.A.nonZeros(); ++n) value[n] *= c.scale[row[n] / 3];
      for (Eigen::Index r = 0; r < c.b.size(); ++r) c.b[r] *= c.scale[r / 3];
      c.llt.factorize(c.A);
      if (c.llt.info() == Eigen::Success) {
        c.u = c.llt.solve(c.b);
        return advance(c, x, dx);
      }
    }
    if (!c.lu_analysed) {
      c.lu.analyzePattern(c.A);
      c.lu_analysed = true;
    }
    c.lu.factorize(c.A);
    if (c.lu.info() != Eigen::Success) return false;
    c.u = c.lu.solve(c.b);
    return advance(c, x, dx);
  }

  // The component's nodes moved by the solution; false when one became non-finite.
  static bool advance(Component& c, std::vector<Vec3d>& x, std::vector<Vec3d>& dx) {
    bool finite = true;
    for (std::uint32_t l = 0; l < c.nodes.size(); ++l) {
      const std::uint32_t i = c.nodes[l];
      dx[i] = {c.u[3 * l], c.u[3 * l + 1], c.u[3 * l + 2]};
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
  impl_->springs = system.springs;
  impl_->drag_length = system.nodes.drag_length;
  impl_->fixed = system.nodes.fixed;
  impl_->components.clear();
  impl_->analysed = false;
}

void OverdampedStep::update_springs(const std::vector<Spring>& springs) {
  for (std::size_t s = 0; s < springs.size(); ++s) {
    impl_->springs[s].rest = springs[s].rest;
    impl_->springs[s].k_a = springs[s].k_a;
    impl_->springs[s].k_b = springs[s].k_b;
  }
}

std::uint32_t OverdampedStep::step(const OverdampedConstants& c, std::uint64_t cycle,
                                   std::vector<Vec3d>& x, const std::vector<Vec3d>& f,
                                   std::vector<Vec3d>& dx) {
  if (!impl_->analysed) impl_->analyse();
  std::deque<Component>& parts = impl_->components;
  std::uint32_t bad = no_node;
  // Components are independent: each thread takes whole ones, so the result does not depend on
  // the threads.
#pragma omp parallel for schedule(dynamic, 1) reduction(min : bad) if (parts.size() > 1)
  for (std::size_t p = 0; p < parts.size(); ++p)
    if (!impl_->step(parts[p], c, cycle, x, f, dx)) bad = std::min(bad, parts[p].nodes[0]);
  return bad;
}

}  // namespace tsg

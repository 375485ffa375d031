// A sparse matrix of 3x3 blocks (one block row and column per node) on a symmetric pattern,
// factorised in place and solved: the overdamped step's linear system (backends/overdamped.h).
//
// The nodes are ordered once by minimum degree and the blocks of the factor that fill in are
// found once (the elimination tree), so that each step only adds into fixed places, factorises
// and solves with dense 3x3 blocks: A = L D U, L and U unit triangular by blocks, D block
// diagonal. A symmetric matrix keeps its lower blocks only and U = L^T (block LDL^T); any other
// keeps both. There is no pivoting between nodes: the overdamped step's matrices have a drag or
// a stiffness on every diagonal block, and each diagonal block is inverted whole.
//
// One or eight lanes: eight matrices of the same pattern (the copies of an object) factorised
// and solved together, eight doubles a vector on AVX-512 (block_factor_lanes.h); every lane
// gives bit for bit what one lane alone gives.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace tsg {

struct FactorShape;  // block_factor_lanes.h

class BlockFactor {
 public:
  // `nodes` block rows; `couplings` the node pairs (i != j, either order, repeats allowed) whose
  // blocks are not zero. `symmetric`: block (j, i) is the transpose of block (i, j).
  // `lanes`: 1 or 8.
  void analyse(std::uint32_t nodes,
               const std::vector<std::pair<std::uint32_t, std::uint32_t>>& couplings,
               bool symmetric, std::uint32_t lanes = 1);
  bool symmetric() const { return symmetric_; }
  std::uint32_t lanes() const { return lanes_; }

  // Where block (i, j) (row i, column j, nodes as given) lies in `values()`: nine doubles, row
  // major, entry q of block p of lane l at values()[(9 p + q) lanes + l]. For a symmetric
  // matrix only i >= j in the elimination order is stored: `stored(i, j)` says whether (i, j)
  // is that one (else add the transpose at (j, i)). Every diagonal block and every coupling has
  // a place.
  std::uint32_t block(std::uint32_t i, std::uint32_t j) const;
  bool stored(std::uint32_t i, std::uint32_t j) const {
    return !symmetric_ || rank_[i] >= rank_[j];
  }
  double* values() { return values_.data(); }
  void zero();

  // Factorises the values in place; false if a diagonal block of some lane became singular or
  // not finite, and then `failed(l)` says which.
  bool factorize();
  bool failed(std::uint32_t lane) const { return failed_[lane] != 0; }
  // Solves A x = b in place (3 doubles per node and lane, nodes in their order as given: entry
  // r of node i of lane l at b[(3 i + r) lanes + l]).
  void solve(std::vector<double>& b);

 private:
  bool symmetric_ = true;
  std::uint32_t lanes_ = 1;
  std::vector<std::uint8_t> failed_;  // per lane, by the last factorize()
  std::vector<std::uint32_t> rank_;   // node -> position in the elimination order
  std::vector<std::uint32_t> order_;  // position -> node
  // Column j (positions): its lower blocks' rows (positions > j, increasing) and their blocks.
  std::vector<std::uint32_t> column_begin_, column_row_;
  // Per column, the blocks that its elimination updates, for each pair of its rows (i, k) in
  // the order of the loops in factorize(): k <= i where symmetric, every k otherwise.
  std::vector<std::uint32_t> target_begin_, target_;
  std::uint32_t lower_base_ = 0, upper_base_ = 0;  // first lower / upper block
  std::vector<double> values_;
  std::vector<double> scratch_, work_;
  bool avx512_ = false;  // eight lanes on AVX-512 (asked once, at analyse)

  // Where block (ri, rj) of the elimination order lies (the transpose's place for ri < rj
  // where symmetric).
  std::uint32_t placed(std::uint32_t ri, std::uint32_t rj) const;
  FactorShape shape() const;
};

}  // namespace tsg

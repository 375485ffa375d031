// A sparse matrix of 3x3 blocks (one block row and column per node) on a symmetric pattern,
// factorised in place and solved: the overdamped step's linear system (backends/overdamped.h).
//
// The nodes are ordered once by minimum degree and the blocks of the factor that fill in are
// found once (the elimination tree), so that each step only adds into fixed places, factorises
// and solves with dense 3x3 blocks: A = L D U, L and U unit triangular by blocks, D block
// diagonal. A symmetric matrix keeps its lower blocks only and U = L^T (block LDL^T); any other
// keeps both. There is no pivoting between nodes: the overdamped step's matrices have a drag or
// a stiffness on every diagonal block, and each diagonal block is inverted whole.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace tsg {

class BlockFactor {
 public:
  // `nodes` block rows; `couplings` the node pairs (i != j, either order, repeats allowed) whose
  // blocks are not zero. `symmetric`: block (j, i) is the transpose of block (i, j).
  void analyse(std::uint32_t nodes,
               const std::vector<std::pair<std::uint32_t, std::uint32_t>>& couplings,
               bool symmetric);
  bool symmetric() const { return symmetric_; }

  // Where block (i, j) (row i, column j, nodes as given) lies in `values()`: nine doubles, row
  // major. For a symmetric matrix only i >= j in the elimination order is stored: `stored(i, j)`
  // says whether (i, j) is that one (else add the transpose at (j, i)). Every diagonal block and
  // every coupling has a place.
  std::uint32_t block(std::uint32_t i, std::uint32_t j) const;
  bool stored(std::uint32_t i, std::uint32_t j) const {
    return !symmetric_ || rank_[i] >= rank_[j];
  }
  double* values() { return values_.data(); }
  void zero();

  // Factorises the values in place; false if a diagonal block became singular or not finite.
  bool factorize();
  // Solves A x = b in place (3 doubles per node, in the nodes' order as given).
  void solve(std::vector<double>& b);

 private:
  bool symmetric_ = true;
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

  // Where block (ri, rj) of the elimination order lies (the transpose's place for ri < rj
  // where symmetric).
  std::uint32_t placed(std::uint32_t ri, std::uint32_t rj) const;
};

}  // namespace tsg

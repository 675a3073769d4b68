#include "core/assembly.hpp"

#include <algorithm>
#include <cstdint>

namespace beatfield {

SparsityPattern::SparsityPattern(const IndexMatrix& cells, int num_nodes, int dofs_per_node)
    : cells_(cells), num_nodes_(num_nodes), dofs_(dofs_per_node) {
  const int n = static_cast<int>(cells.rows());
  const int num_cells = static_cast<int>(cells.cols());
  // Node adjacency in one flat array: node j's segment holds the nodes of every cell of j, then
  // each segment is sorted and made unique (in parallel; the segments are independent).
  std::vector<size_t> start(static_cast<size_t>(num_nodes) + 1, 0);
  for (int c = 0; c < num_cells; ++c)
    for (int j = 0; j < n; ++j) start[cells(j, c) + 1] += n;
  for (int j = 0; j < num_nodes; ++j) start[j + 1] += start[j];
  std::vector<int> flat(start.back());
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  for (int c = 0; c < num_cells; ++c)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) flat[fill[cells(j, c)]++] = cells(i, c);
  std::vector<int> unique_count(num_nodes);
#pragma omp parallel for schedule(dynamic, 256)
  for (int j = 0; j < num_nodes; ++j) {
    int* b = flat.data() + start[j];
    int* e = flat.data() + start[j + 1];
    std::sort(b, e);
    unique_count[j] = static_cast<int>(std::unique(b, e) - b);
  }
  outer_.assign(num_nodes + 1, 0);
  for (int j = 0; j < num_nodes; ++j) outer_[j + 1] = outer_[j] + unique_count[j];
  inner_.resize(outer_.back());
#pragma omp parallel for schedule(static)
  for (int j = 0; j < num_nodes; ++j)
    std::copy_n(flat.data() + start[j], unique_count[j], inner_.data() + outer_[j]);
  std::vector<int>().swap(flat);
  rank_.resize(static_cast<size_t>(num_cells) * n * n);
#pragma omp parallel for
  for (int c = 0; c < num_cells; ++c)
    for (int j = 0; j < n; ++j) {
      const int* begin = inner_.data() + outer_[cells(j, c)];
      const int* end = inner_.data() + outer_[cells(j, c) + 1];
      for (int i = 0; i < n; ++i)
        rank_[(static_cast<size_t>(c) * n + j) * n + i] =
            static_cast<int>(std::lower_bound(begin, end, cells(i, c)) - begin);
    }
  // Greedy colouring: each cell takes the first colour none of its nodes has yet. The colours a
  // node has are bits of `words` 64-bit masks; when a cell finds none free, it starts over with
  // twice the words.
  std::vector<int> colour(num_cells);
  int colours = 0;
  for (int words = 1;; words *= 2) {
    std::vector<uint64_t> taken(static_cast<size_t>(num_nodes) * words, 0);
    bool enough = true;
    colours = 0;
    for (int c = 0; c < num_cells && enough; ++c) {
      int k = -1;
      for (int w = 0; w < words && k < 0; ++w) {
        uint64_t used = 0;
        for (int j = 0; j < n; ++j) used |= taken[static_cast<size_t>(cells(j, c)) * words + w];
        if (~used) k = 64 * w + __builtin_ctzll(~used);
      }
      if (k < 0) {
        enough = false;
        break;
      }
      colour[c] = k, colours = std::max(colours, k + 1);
      for (int j = 0; j < n; ++j)
        taken[static_cast<size_t>(cells(j, c)) * words + k / 64] |= uint64_t{1} << (k % 64);
    }
    if (enough) break;
  }
  colour_start_.assign(colours + 1, 0);
  for (int c = 0; c < num_cells; ++c) ++colour_start_[colour[c] + 1];
  for (int k = 0; k < colours; ++k) colour_start_[k + 1] += colour_start_[k];
  coloured_.resize(num_cells);
  std::vector<int> next(colour_start_.begin(), colour_start_.end() - 1);
  for (int c = 0; c < num_cells; ++c) coloured_[next[colour[c]]++] = c;
}

SparseMatrix SparsityPattern::zero_matrix() const {
  const int N = size();
  SparseMatrix A(N, N);
  A.resizeNonZeros(static_cast<int>(inner_.size()) * dofs_ * dofs_);
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  int pos = 0;
  for (int j = 0; j < num_nodes_; ++j)
    for (int cj = 0; cj < dofs_; ++cj) {
      outer[j * dofs_ + cj] = pos;
      for (int k = outer_[j]; k < outer_[j + 1]; ++k)
        for (int ci = 0; ci < dofs_; ++ci) inner[pos++] = inner_[k] * dofs_ + ci;
    }
  outer[N] = pos;
  std::fill(A.valuePtr(), A.valuePtr() + pos, 0.0);
  return A;
}

template <bool Atomic>
void SparsityPattern::add_values(SparseMatrix& A, int cell, const Eigen::MatrixXd& Ke) const {
  const int n = static_cast<int>(cells_.rows());
  const int* outer = A.outerIndexPtr();
  double* values = A.valuePtr();
  for (int j = 0; j < n; ++j) {
    const int node_j = cells_(j, cell);
    for (int cj = 0; cj < dofs_; ++cj) {
      const int col_start = outer[node_j * dofs_ + cj];
      for (int i = 0; i < n; ++i) {
        const int base = col_start + rank_[(static_cast<size_t>(cell) * n + j) * n + i] * dofs_;
        for (int ci = 0; ci < dofs_; ++ci) {
          if constexpr (Atomic) {
#pragma omp atomic
            values[base + ci] += Ke(i * dofs_ + ci, j * dofs_ + cj);
          } else {
            values[base + ci] += Ke(i * dofs_ + ci, j * dofs_ + cj);
          }
        }
      }
    }
  }
}

void SparsityPattern::add(SparseMatrix& A, int cell, const Eigen::MatrixXd& Ke) const {
  add_values<true>(A, cell, Ke);
}

void SparsityPattern::add_exclusive(SparseMatrix& A, int cell, const Eigen::MatrixXd& Ke) const {
  add_values<false>(A, cell, Ke);
}

} // namespace beatfield

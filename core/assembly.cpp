#include "core/assembly.hpp"

#include <algorithm>

namespace beatfield {

SparsityPattern::SparsityPattern(const IndexMatrix& cells, int num_nodes, int dofs_per_node)
    : cells_(cells), num_nodes_(num_nodes), dofs_(dofs_per_node) {
  const int n = static_cast<int>(cells.rows());
  const int num_cells = static_cast<int>(cells.cols());
  // Node adjacency: node j's column holds every node sharing a cell with it.
  std::vector<std::vector<int>> columns(num_nodes);
  for (int c = 0; c < num_cells; ++c)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) columns[cells(j, c)].push_back(cells(i, c));
  outer_.assign(num_nodes + 1, 0);
  for (int j = 0; j < num_nodes; ++j) {
    auto& col = columns[j];
    std::sort(col.begin(), col.end());
    col.erase(std::unique(col.begin(), col.end()), col.end());
    outer_[j + 1] = outer_[j] + static_cast<int>(col.size());
  }
  inner_.reserve(outer_.back());
  for (auto& col : columns) {
    inner_.insert(inner_.end(), col.begin(), col.end());
    std::vector<int>().swap(col);
  }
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
  // Greedy colouring: each cell takes the first colour none of its nodes has yet.
  std::vector<std::vector<bool>> node_has(num_nodes);
  std::vector<int> colour(num_cells);
  int colours = 0;
  for (int c = 0; c < num_cells; ++c) {
    int k = 0;
    for (;; ++k) {
      bool free = true;
      for (int j = 0; j < n && free; ++j) {
        const auto& h = node_has[cells(j, c)];
        free = !(k < static_cast<int>(h.size()) && h[k]);
      }
      if (free) break;
    }
    colour[c] = k, colours = std::max(colours, k + 1);
    for (int j = 0; j < n; ++j) {
      auto& h = node_has[cells(j, c)];
      if (static_cast<int>(h.size()) <= k) h.resize(k + 1, false);
      h[k] = true;
    }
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

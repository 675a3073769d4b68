#include "core/untangle.hpp"

#include "core/error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>

namespace beatfield {
namespace {

double straight_volume(const Eigen::Matrix3Xd& x, const IndexMatrix& cells, int c) {
  const Eigen::Vector3d p0 = x.col(cells(0, c));
  return (x.col(cells(1, c)) - p0).dot((x.col(cells(2, c)) - p0).cross(x.col(cells(3, c)) - p0)) /
         6.0;
}

// Node neighbourhoods through a set of cells, and least-squares affine fits of a displacement
// over them.
class NeighbourFits {
public:
  NeighbourFits(const TetMesh& mesh, const std::vector<int>& cells, const Eigen::Matrix3Xd& u)
      : mesh_(mesh), cells_(cells), u_(u), start_(mesh.num_points() + 1, 0),
        cells_of_(4 * cells.size()) {
    for (int c : cells)
      for (int v = 0; v < 4; ++v) ++start_[mesh.cells(v, c) + 1];
    for (int i = 0; i < mesh.num_points(); ++i) start_[i + 1] += start_[i];
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < cells.size(); ++k)
      for (int v = 0; v < 4; ++v) cells_of_[fill[mesh.cells(v, cells[k])]++] = static_cast<int>(k);
  }
  // Indices into `cells` of the cells of node i.
  const int* cells_begin(int i) const { return cells_of_.data() + start_[i]; }
  const int* cells_end(int i) const { return cells_of_.data() + start_[i + 1]; }
  // Node i's neighbours (i included) added to `around`.
  void add_neighbours(int i, std::set<int>& around) const {
    for (const int* k = cells_begin(i); k != cells_end(i); ++k)
      for (int v = 0; v < 4; ++v) around.insert(mesh_.cells(v, cells_[*k]));
  }
  // Least-squares affine fit u_j ~ b + A (x_j - o) over the nodes `around`, evaluated at the
  // reference points `at`; their mean displacement where the nodes span no volume.
  Eigen::Matrix3Xd fit(const std::set<int>& around, const Eigen::Vector3d& o,
                       const std::vector<int>& at) const {
    Eigen::MatrixXd design(static_cast<Eigen::Index>(around.size()), 4);
    Eigen::MatrixXd values(design.rows(), 3);
    Eigen::Index r = 0;
    for (int j : around) {
      design(r, 0) = 1;
      design.row(r).tail<3>() = (mesh_.points.col(j) - o).transpose();
      values.row(r++) = u_.col(j).transpose();
    }
    Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(at.size()));
    const auto qr = design.colPivHouseholderQr();
    if (qr.rank() < 4) {
      out.colwise() = Eigen::Vector3d(values.colwise().mean());
      return out;
    }
    const Eigen::MatrixXd c = qr.solve(values); // 4 x 3: b, then A^T
    for (size_t v = 0; v < at.size(); ++v)
      out.col(static_cast<Eigen::Index>(v)) =
          (c.row(0) + (mesh_.points.col(at[v]) - o).transpose() * c.bottomRows(3)).transpose();
    return out;
  }
  // The fit of node i's neighbours (i excluded) evaluated at i.
  Eigen::Vector3d fitted(int i) const {
    std::set<int> around;
    add_neighbours(i, around);
    around.erase(i);
    return fit(around, mesh_.points.col(i), {i}).col(0);
  }

private:
  const TetMesh& mesh_;
  const std::vector<int>& cells_;
  const Eigen::Matrix3Xd& u_;
  std::vector<int> start_, cells_of_;
};

// untangle_displacement's sweeps; the checked cells (indices into `checked`) left inverted go
// to `inverted` with their volume over the reference.
UntangleReport untangle_sweeps(const TetMesh& mesh, const std::vector<int>& checked,
                               const std::vector<char>& movable, Eigen::Matrix3Xd& u,
                               double min_volume_ratio, int max_sweeps,
                               std::vector<std::pair<int, double>>& inverted) {
  UntangleReport rep;
  const int n = static_cast<int>(checked.size());
  std::vector<double> reference(n);
  std::vector<char> flat(n, 0);
  const Eigen::Matrix3Xd& x0 = mesh.points;
  Eigen::Matrix3Xd x = x0 + u;
#pragma omp parallel for schedule(static)
  for (int k = 0; k < n; ++k) {
    reference[k] = straight_volume(x0, mesh.cells, checked[k]);
    flat[k] = straight_volume(x, mesh.cells, checked[k]) < min_volume_ratio * reference[k];
  }
  std::vector<int> bad;
  for (int k = 0; k < n; ++k)
    if (flat[k]) bad.push_back(k);
  if (bad.empty()) return rep;

  const NeighbourFits fits(mesh, checked, u); // only now: most moves flip nothing
  // One fit of the displacements around cell k (its vertices' neighbours, not the vertices)
  // at all its vertices: one affine map for the whole cell, which keeps it oriented when the fit
  // has det(I + A) > 0. For a cell still flat after three sweeps of single-vertex fits (a flat
  // cell straddling a kink of the motion, where the fits disagree).
  auto fitted_cell = [&](int k) {
    std::vector<int> corners(4);
    std::set<int> around;
    for (int v = 0; v < 4; ++v)
      fits.add_neighbours(corners[size_t(v)] = mesh.cells(v, checked[k]), around);
    for (int i : corners) around.erase(i);
    return fits.fit(around, x0.col(corners[0]), corners);
  };
  std::set<int> changed_ever;
  std::map<int, int> bad_sweeps; // per checked cell: sweeps it has been flat in
  for (; !bad.empty() && rep.sweeps < max_sweeps; ++rep.sweeps) {
    // Per flat cell, the movable vertex farthest from its neighbours' fit: the outlier, not the
    // vertices whose fits it spoils.
    std::map<int, Eigen::Vector3d> fit;
    std::map<int, Eigen::Vector3d> updates;
    for (int k : bad) {
      int worst = -1;
      double deviation = -1;
      for (int v = 0; v < 4; ++v) {
        const int i = mesh.cells(v, checked[k]);
        if (!movable[i]) continue;
        if (!fit.count(i)) fit[i] = fits.fitted(i);
        if ((fit[i] - u.col(i)).norm() > deviation)
          deviation = (fit[i] - u.col(i)).norm(), worst = i;
      }
      if (worst < 0) continue;
      if (++bad_sweeps[k] <= 3) {
        updates[worst] = fit[worst];
        continue;
      }
      const Eigen::Matrix3Xd cell_fit = fitted_cell(k);
      for (int v = 0; v < 4; ++v)
        if (const int i = mesh.cells(v, checked[k]); movable[i]) updates[i] = cell_fit.col(v);
    }
    if (updates.empty()) break;
    std::set<int> touched(bad.begin(), bad.end());
    for (const auto& [i, b] : updates) {
      rep.max_change_mm = std::max(rep.max_change_mm, (b - u.col(i)).norm());
      u.col(i) = b, x.col(i) = x0.col(i) + b;
      changed_ever.insert(i);
      touched.insert(fits.cells_begin(i), fits.cells_end(i));
    }
    bad.clear();
    for (int k : touched)
      if (straight_volume(x, mesh.cells, checked[k]) < min_volume_ratio * reference[k])
        bad.push_back(k);
  }
  rep.nodes_changed = static_cast<int>(changed_ever.size());
  for (int k : bad) {
    const double v = straight_volume(x, mesh.cells, checked[k]);
    if (v > 0)
      ++rep.flat_cells_left; // flat but oriented: a valid, if ill-shaped, cell
    else
      inverted.emplace_back(k, v / reference[k]);
  }
  return rep;
}

Error inverted_error(const TetMesh& mesh, const std::vector<int>& checked,
                     const std::pair<int, double>& cell, const std::string& after) {
  const int c = checked[static_cast<size_t>(cell.first)];
  return Error("untangling: cell " + std::to_string(c) + " (label " +
               std::to_string(mesh.labels[c]) + ") keeps " + std::to_string(100 * cell.second) +
               "% of its volume after " + after);
}

} // namespace

UntangleReport untangle_displacement(const TetMesh& mesh, const std::vector<int>& checked,
                                     const std::vector<char>& movable, Eigen::Matrix3Xd& u,
                                     double min_volume_ratio, int max_sweeps) {
  std::vector<std::pair<int, double>> inverted;
  const UntangleReport rep =
      untangle_sweeps(mesh, checked, movable, u, min_volume_ratio, max_sweeps, inverted);
  if (!inverted.empty())
    throw inverted_error(mesh, checked, inverted.front(),
                         std::to_string(rep.sweeps) + " sweeps of locally affine smoothing");
  return rep;
}

UntangleReport untangle_or_smooth(const TetMesh& mesh, const std::vector<int>& checked,
                                  const std::vector<char>& movable, Eigen::Matrix3Xd& u,
                                  int smoothings, int max_sweeps) {
  UntangleReport rep;
  for (;; ++rep.smoothings) {
    std::vector<std::pair<int, double>> inverted;
    const UntangleReport t =
        untangle_sweeps(mesh, checked, movable, u, kFlatVolumeRatio, max_sweeps, inverted);
    rep.sweeps += t.sweeps;
    rep.max_change_mm = std::max(rep.max_change_mm, t.max_change_mm);
    rep.nodes_changed = std::max(rep.nodes_changed, t.nodes_changed);
    rep.flat_cells_left = t.flat_cells_left;
    if (inverted.empty()) return rep;
    if (rep.smoothings == smoothings)
      throw inverted_error(mesh, checked, inverted.front(),
                           std::to_string(smoothings) + " smoothings of its neighbourhood");
    std::vector<int> seeds;
    for (const auto& cell : inverted)
      for (int v = 0; v < 4; ++v) seeds.push_back(mesh.cells(v, checked[size_t(cell.first)]));
    const UntangleReport s =
        smooth_displacement(mesh, checked, movable, seeds, 2 << rep.smoothings, u);
    rep.max_change_mm = std::max(rep.max_change_mm, s.max_change_mm);
    rep.nodes_changed = std::max(rep.nodes_changed, s.nodes_changed);
  }
}

UntangleReport smooth_displacement(const TetMesh& mesh, const std::vector<int>& cells,
                                   const std::vector<char>& movable, const std::vector<int>& seeds,
                                   int rings, Eigen::Matrix3Xd& u, int sweeps) {
  UntangleReport rep;
  const NeighbourFits fits(mesh, cells, u);
  std::set<int> region(seeds.begin(), seeds.end());
  for (int r = 0; r < rings; ++r) {
    std::set<int> grown = region;
    for (int i : region) fits.add_neighbours(i, grown);
    region.swap(grown);
  }
  std::vector<int> nodes;
  for (int i : region)
    if (movable[i]) nodes.push_back(i);
  const Eigen::Matrix3Xd before = u;
  for (; rep.sweeps < sweeps; ++rep.sweeps) // Gauss-Seidel: each fit sees its updated neighbours
    for (int i : nodes) u.col(i) = fits.fitted(i);
  for (int i : nodes) {
    const double change = (u.col(i) - before.col(i)).norm();
    rep.max_change_mm = std::max(rep.max_change_mm, change);
    rep.nodes_changed += change > 0;
  }
  return rep;
}

} // namespace beatfield

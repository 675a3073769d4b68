#include "ep/stimulus.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace beatfield::ep {

std::vector<int> Stimulus::select(const TetMesh& mesh) const {
  std::vector<int> out;
  constexpr double tol = 1e-9;
  switch (region) {
  case Region::Box:
    for (int i = 0; i < mesh.num_points(); ++i)
      if (((mesh.points.col(i) - lo_mm).array() >= -tol).all() &&
          ((hi_mm - mesh.points.col(i)).array() >= -tol).all())
        out.push_back(i);
    break;
  case Region::Sphere:
    for (int i = 0; i < mesh.num_points(); ++i)
      if ((mesh.points.col(i) - centre_mm).norm() <= radius_mm + tol) out.push_back(i);
    break;
  case Region::Label: {
    std::vector<char> in(mesh.num_points(), 0);
    for (int c = 0; c < mesh.num_cells(); ++c)
      if (mesh.labels[c] == label)
        for (int k = 0; k < mesh.nodes_per_cell(); ++k) in[mesh.cells(k, c)] = 1;
    for (int i = 0; i < mesh.num_points(); ++i)
      if (in[i]) out.push_back(i);
    break;
  }
  case Region::Nodes:
    for (int i : nodes) {
      if (i < 0 || i >= mesh.num_points())
        throw Error("stimulus node " + std::to_string(i) + " is not in the mesh");
      out.push_back(i);
    }
    break;
  }
  if (out.empty()) throw Error("the stimulus region contains no mesh node");
  return out;
}

bool Stimulus::active(double t) const {
  const double local = t - start_ms;
  if (local < 0) return false;
  const int k = cycle_length_ms > 0 ? static_cast<int>(std::floor(local / cycle_length_ms)) : 0;
  if (k >= count) return false;
  return local - k * cycle_length_ms < duration_ms;
}

bool Stimulus::acts_within(double t0, double t1) const {
  for (int k = 0; k < count; ++k) {
    const double on = start_ms + k * cycle_length_ms;
    if (on <= t1 && on + duration_ms >= t0) return true;
    if (cycle_length_ms <= 0 || on > t1) break;
  }
  return false;
}

} // namespace beatfield::ep

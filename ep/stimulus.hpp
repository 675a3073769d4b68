#pragma once
#include "core/tet_mesh.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace beatfield::ep {

// An extracellular stimulus current applied to the nodes of a region, repeated `count` times every
// cycle_length_ms. Strength as a volume current density (uA/cm^3, as in Niederer et al. 2011).
struct Stimulus {
  enum class Region { Box, Sphere, Label, Nodes };
  Region region = Region::Box;
  Eigen::Vector3d lo_mm = Eigen::Vector3d::Zero(), hi_mm = Eigen::Vector3d::Zero(); // Box
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();                              // Sphere
  double radius_mm = 0;
  int label = 0;          // Label: nodes of cells with this label
  std::vector<int> nodes; // Nodes
  double start_ms = 0, duration_ms = 2, strength_uA_per_cm3 = 50000, cycle_length_ms = 0;
  int count = 1;

  // Nodes of `mesh` in the region (tolerance 1e-9 mm on boxes and spheres).
  std::vector<int> select(const TetMesh& mesh) const;
  bool active(double t_ms) const;
  // Whether it acts at some time of [t0_ms, t1_ms].
  bool acts_within(double t0_ms, double t1_ms) const;
};

} // namespace beatfield::ep

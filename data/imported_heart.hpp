#pragma once
#include "core/surface.hpp"
#include "core/tet_mesh.hpp"
#include "data/body_geometry.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace beatfield::data {

// Closed surfaces of an imported heart by model label: myocardial walls (1-4) and blood pools
// (11-14), with the file each came from (for error messages).
struct HeartSurfaces {
  std::map<int, SurfaceMesh> by_label;
  std::map<int, std::string> source;
  // Drop stray fragments and fill the holes of open surfaces (a wall given as an open epicardium
  // and endocardium, as in the Strocchi 2020 cohort) instead of rejecting them.
  bool close_holes = false;
};

// Reads closed chamber surfaces (STL, PLY, VTK, VTP) given as model-label name -> file, e.g.
// lv_myocardium=..., lv_blood=.... Throws FileError naming the file for a surface that is open,
// non-manifold or self-intersecting (when it is used).
HeartSurfaces read_heart_surfaces(const std::map<std::string, std::filesystem::path>& files);
// The boundary of each model label of a labelled volume mesh (labels already in model numbering).
HeartSurfaces heart_surfaces_from_mesh(const TetMesh& mesh, const std::string& source);

// An imported heart placed in the parametric torso: its long axis (principal axis of the LV wall,
// pointing toward the atria) and septal direction (LV to RV) are turned to the built-in heart's
// orientation and its apex put where the built-in apex sits. Atrial tissue within `annulus_mm`
// of a ventricular wall becomes passive annulus, so atria and ventricles stay insulated; the
// pericardial layer and shell follow the distance to the heart's surfaces.
class ImportedGeometry : public ModelGeometry {
public:
  ImportedGeometry(const HeartSurfaces& heart, const TorsoShape& torso,
                   const HeartPlacement& placement, double layer_mm, double shell_mm,
                   double annulus_mm);
  ~ImportedGeometry() override;

  int label(const Eigen::Vector3d& body_point) const override;
  int heart_label(const Eigen::Vector3d& body_point) const override;
  double envelope_distance(const Eigen::Vector3d& body_point) const override;
  bool on_vessel_end(const Eigen::Vector3d&, double) const override { return false; }
  Eigen::AlignedBox3d torso_bounds() const override;
  Eigen::AlignedBox3d heart_bounds() const override;
  Eigen::Vector3d apex_mm() const override { return apex_body_; }
  Eigen::Vector3d long_axis() const override { return rotation_.col(2); }
  const TorsoShape& torso_shape() const override { return torso_; }
  double layer_thickness_mm() const override { return layer_mm_; }
  double shell_thickness_mm() const override { return shell_mm_; }

private:
  Eigen::Vector3d to_source(const Eigen::Vector3d& body_point) const;
  int heart_region(const Eigen::Vector3d& source_point, double* distance) const;

  struct Index;
  std::unique_ptr<Index> index_;
  TorsoShape torso_;
  double layer_mm_, shell_mm_, annulus_mm_;
  Eigen::Matrix3d rotation_;     // body frame of the heart axes (columns x, y, z as built-in)
  Eigen::Matrix3d source_frame_; // the same axes in the source coordinates
  Eigen::Vector3d apex_source_, apex_body_;
  Eigen::AlignedBox3d source_box_; // heart bounding box in source coordinates
};

} // namespace beatfield::data

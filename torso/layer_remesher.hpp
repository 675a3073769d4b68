#pragma once
#include "core/tet_mesh.hpp"
#include "core/tetgen_mesher.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace beatfield::torso {

struct LayerRemeshOptions {
  TetrahedraliseOptions tetgen{2.0, 0, true}; // surfaces are always preserved
  double min_dihedral_deg = 1.0;              // a remesh or carried layer below this is rejected
  // A carried layer's inverted or flat tets are first mended by up to this many flips (0: none).
  int max_flips = 1000;
};

// What one remesh made and the checks it passed.
struct LayerRemeshReport {
  int cells = 0, steiner_points = 0; // new layer tets; new nodes inside the layer
  int flips = 0;                     // a carried layer: flips that mended it (its cells changed)
  double volume_mm3 = 0;             // sum of the new tets
  double enclosed_mm3 = 0;           // volume bounded by the layer's boundary triangles
  double min_dihedral_deg = 0;
  // On a remesh rejected for its dihedral angles: reference nodes of the flat new tets whose four
  // vertices all lie on the surfaces (where the surfaces nearly meet), sorted.
  std::vector<int> flat_boundary_nodes;
  double seconds = 0;
};

// The layer of one label between bodies that move (the heart) and bodies that do not (the wall
// of the torso's heart cavity), tetrahedralised anew for new node positions by TetGen with both
// sides' triangulations preserved: no Steiner point on them, new points only inside the layer.
// Every other cell keeps its nodes. Each remesh is checked: the new tets fill the layer exactly
// (their volume equals the volume bounded by its boundary to round-off), none is inverted, the
// minimum dihedral angle is above the option's threshold, and the layer's boundary is exactly the
// input triangulation; Error otherwise, also when the surfaces intersect (a body crossed the
// wall).
class LayerRemesher {
public:
  LayerRemesher(const TetMesh& reference, int layer_label, const LayerRemeshOptions& options = {});

  // Node i < kept_nodes().size() of every remeshed mesh is reference node kept_nodes()[i]; the
  // layer's new interior nodes follow. node_index() is the inverse (-1: a node of the layer's
  // interior, replaced).
  const std::vector<int>& kept_nodes() const { return kept_nodes_; }
  const std::vector<int>& node_index() const { return node_index_; }
  // Cells of every remeshed mesh: first the reference's non-layer cells in order (these), then
  // the layer.
  const std::vector<int>& kept_cells() const { return kept_cells_; }

  // The mesh with the reference's nodes at `points_mm` (3 x reference points; the layer's
  // interior nodes are ignored). Point and cell fields of kept entities are carried, new ones are
  // zero.
  // `crossings_checked`: crossing_nodes() has just found none at these positions, so TetGen's own
  // intersection check (as long as a remesh) is skipped.
  TetMesh remesh(const Eigen::Matrix3Xd& points_mm, LayerRemeshReport* report = nullptr,
                 bool crossings_checked = false) const;
  // Reference nodes of the layer's boundary triangles that intersect others at `points_mm` (a
  // fold of a moving body's surface across the layer, or a body through the wall); sorted,
  // empty when the layer can be meshed.
  std::vector<int> crossing_nodes(const Eigen::Matrix3Xd& points_mm) const;
  // A mesh made by remesh() carried to new positions without TetGen: the kept nodes at
  // `points_mm`, the layer's interior nodes by the discrete harmonic extension (over the layer's
  // edges) of the boundary's motion since `remeshed`, the layer's cells unchanged unless a tet
  // inverted or fell below the options' dihedral bound: then flips of the layer's interior faces
  // and edges mend it where they can (report.flips; the layer's boundary stays). Empty when a
  // layer tet is still inverted or flat (a remesh is due); the report holds what was found either
  // way. The caller checks for crossings first.
  std::optional<TetMesh> moved(const TetMesh& remeshed, const Eigen::Matrix3Xd& points_mm,
                               LayerRemeshReport* report = nullptr) const;

private:
  SurfaceMesh boundary_at(const Eigen::Matrix3Xd& points_mm) const;

  const TetMesh& reference_;
  int layer_label_;
  LayerRemeshOptions options_;
  std::vector<int> kept_nodes_, node_index_, kept_cells_;
  IndexMatrix boundary_; // layer boundary, surface point ids, oriented out of the layer
  std::vector<std::array<int, 3>> boundary_keys_; // its triangles as sorted triples, sorted
  std::vector<int> boundary_nodes_;               // surface point -> reference node
  std::vector<int> hole_cells_; // one non-layer cell per connected non-layer region
};

} // namespace beatfield::torso

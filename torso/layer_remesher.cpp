#include "torso/layer_remesher.hpp"

#include "torso/layer_flips.hpp"

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/stopwatch.hpp"
#include "core/surface.hpp"
#include "torso/surface_intersections.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace beatfield::torso {
namespace {

constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}; // outward, positive cell

using FaceKey = std::array<int, 3>;
FaceKey sorted_key(int a, int b, int c) {
  FaceKey k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

} // namespace

LayerRemesher::LayerRemesher(const TetMesh& reference, int layer_label,
                             const LayerRemeshOptions& options)
    : reference_(reference), layer_label_(layer_label), options_(options) {
  if (reference.order() != 1) throw Error("layer remesh: the conductor must be a P1 mesh");
  options_.tetgen.preserve_surfaces = true;
  const int nc = reference.num_cells();
  auto in_layer = [&](int c) { return reference.labels[c] == layer_label; };
  // Every cell face with its cell and local face, sorted so that the two sides of a face meet.
  struct Side {
    FaceKey key;
    int cell, local;
  };
  std::vector<Side> sides;
  sides.reserve(4 * static_cast<size_t>(nc));
  for (int c = 0; c < nc; ++c)
    for (int f = 0; f < 4; ++f)
      sides.push_back({sorted_key(reference.cells(kFace[f][0], c), reference.cells(kFace[f][1], c),
                                  reference.cells(kFace[f][2], c)),
                       c, f});
  std::sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.key < b.key; });
  // Non-layer regions (cells joined through non-layer faces), for the holes of the tetgen input.
  std::vector<int> parent(nc);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  std::vector<char> on_outer_boundary(nc, 0);
  std::vector<std::array<int, 3>> boundary;
  std::vector<int> beside_layer; // non-layer cells that share a face with the layer
  int layer_cells = 0;
  for (int c = 0; c < nc; ++c) layer_cells += in_layer(c);
  if (layer_cells == 0)
    throw Error("layer remesh: the conductor has no cell of label " + std::to_string(layer_label));
  for (size_t i = 0; i < sides.size();) {
    const bool pair = i + 1 < sides.size() && sides[i + 1].key == sides[i].key;
    const Side& a = sides[i];
    auto outward = [&](const Side& s) {
      return std::array<int, 3>{reference.cells(kFace[s.local][0], s.cell),
                                reference.cells(kFace[s.local][1], s.cell),
                                reference.cells(kFace[s.local][2], s.cell)};
    };
    if (!pair) {
      on_outer_boundary[a.cell] = 1;
      if (in_layer(a.cell)) boundary.push_back(outward(a));
    } else {
      const Side& b = sides[i + 1];
      if (in_layer(a.cell) != in_layer(b.cell)) {
        const Side& layer_side = in_layer(a.cell) ? a : b;
        boundary.push_back(outward(layer_side));
        beside_layer.push_back(in_layer(a.cell) ? b.cell : a.cell);
      } else if (!in_layer(a.cell)) {
        parent[root(a.cell)] = root(b.cell);
      }
    }
    i += pair ? 2 : 1;
  }
  // One hole per enclosed non-layer region (the heart); regions on the mesh's outer boundary lie
  // outside the layer and TetGen removes them by itself.
  std::vector<char> outer_region(nc, 0);
  for (int c = 0; c < nc; ++c)
    if (on_outer_boundary[c] && !in_layer(c)) outer_region[root(c)] = 1;
  std::vector<int> best(nc, -1);
  for (int c : beside_layer) {
    const int r = root(c);
    if (outer_region[r]) continue;
    if (best[r] < 0 || cell_volume(reference, c) > cell_volume(reference, best[r])) best[r] = c;
  }
  for (int c : best)
    if (c >= 0) hole_cells_.push_back(c);

  // Kept nodes: those of non-layer cells and of the layer's boundary.
  std::vector<char> keep(reference.num_points(), 0);
  for (int c = 0; c < nc; ++c)
    if (!in_layer(c)) {
      kept_cells_.push_back(c);
      for (int k = 0; k < 4; ++k) keep[reference.cells(k, c)] = 1;
    }
  for (const auto& t : boundary)
    for (int v : t) keep[v] = 1;
  node_index_.assign(reference.num_points(), -1);
  for (int i = 0; i < reference.num_points(); ++i)
    if (keep[i]) node_index_[i] = static_cast<int>(kept_nodes_.size()), kept_nodes_.push_back(i);
  // The boundary as a surface of its own (surface point ids).
  std::vector<int> local(reference.num_points(), -1);
  boundary_.resize(3, static_cast<int>(boundary.size()));
  for (size_t f = 0; f < boundary.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      int& l = local[boundary[f][k]];
      if (l < 0)
        l = static_cast<int>(boundary_nodes_.size()), boundary_nodes_.push_back(boundary[f][k]);
      boundary_(k, static_cast<int>(f)) = l;
    }
  for (int f = 0; f < boundary_.cols(); ++f)
    boundary_keys_.push_back(sorted_key(boundary_(0, f), boundary_(1, f), boundary_(2, f)));
  std::sort(boundary_keys_.begin(), boundary_keys_.end());
}

SurfaceMesh LayerRemesher::boundary_at(const Eigen::Matrix3Xd& points) const {
  if (points.cols() != reference_.num_points())
    throw Error("layer remesh: " + std::to_string(points.cols()) + " positions given for " +
                std::to_string(reference_.num_points()) + " nodes");
  SurfaceMesh surface;
  const int n = static_cast<int>(boundary_nodes_.size());
  surface.points.resize(3, n);
  for (int i = 0; i < n; ++i) surface.points.col(i) = points.col(boundary_nodes_[i]);
  surface.triangles = boundary_;
  surface.labels.assign(boundary_.cols(), 0);
  return surface;
}

std::vector<int> LayerRemesher::crossing_nodes(const Eigen::Matrix3Xd& points) const {
  std::vector<int> nodes;
  for (int f : intersecting_triangles({boundary_at(points)}))
    for (int v = 0; v < 3; ++v) nodes.push_back(boundary_nodes_[boundary_(v, f)]);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

TetMesh LayerRemesher::remesh(const Eigen::Matrix3Xd& points, LayerRemeshReport* report,
                              bool crossings_checked) const {
  const auto start = std::chrono::steady_clock::now();
  const SurfaceMesh surface = boundary_at(points);
  const int n = surface.num_points();
  std::vector<Eigen::Vector3d> holes;
  for (int c : hole_cells_) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) x += 0.25 * points.col(reference_.cells(k, c));
    holes.push_back(x);
  }
  TetrahedraliseOptions tetgen = options_.tetgen;
  tetgen.check_intersections = !crossings_checked;
  const TetMesh layer = tetrahedralise({surface}, {}, tetgen, holes);

  // Checks: input points first and unchanged, the boundary exactly the input, exact filling,
  // no inverted or flat tet.
  if (layer.num_points() < n || layer.points.leftCols(n) != surface.points)
    throw Error("layer remesh: TetGen moved or dropped points of the layer's surfaces");
  const LabelledFaces faces = extract_labelled_faces(layer);
  std::vector<FaceKey> out_faces;
  for (int f = 0; f < faces.size(); ++f)
    out_faces.push_back(
        sorted_key(faces.triangles(0, f), faces.triangles(1, f), faces.triangles(2, f)));
  std::sort(out_faces.begin(), out_faces.end());
  if (out_faces != boundary_keys_)
    throw Error("layer remesh: the new layer's boundary is not the input triangulation (" +
                std::to_string(out_faces.size()) + " faces for " +
                std::to_string(boundary_keys_.size()) + "): TetGen split a surface triangle");
  LayerRemeshReport r;
  r.cells = layer.num_cells();
  r.steiner_points = layer.num_points() - n;
  for (int c = 0; c < layer.num_cells(); ++c) r.volume_mm3 += cell_volume(layer, c);
  r.enclosed_mm3 = enclosed_volume(surface);
  if (std::abs(r.volume_mm3 - r.enclosed_mm3) > 1e-9 * std::abs(r.enclosed_mm3))
    throw Error("layer remesh: the new tets fill " + std::to_string(r.volume_mm3) + " mm^3 of a " +
                std::to_string(r.enclosed_mm3) + " mm^3 layer");
  const MeshQuality q = mesh_quality(layer);
  r.min_dihedral_deg = q.min_dihedral_deg;
  if (!q.inverted_cells.empty() || q.min_dihedral_deg < options_.min_dihedral_deg) {
    // Flat tets with all four vertices on the surfaces: TetGen cannot lift them without points
    // on the surfaces; their nodes tell the caller where the surfaces nearly meet.
    for (int c = 0; c < layer.num_cells(); ++c) {
      bool on_surfaces = true;
      for (int k = 0; k < 4; ++k) on_surfaces &= layer.cells(k, c) < n;
      if (on_surfaces && cell_quality(layer, c).min_dihedral_deg < options_.min_dihedral_deg)
        for (int k = 0; k < 4; ++k)
          r.flat_boundary_nodes.push_back(boundary_nodes_[layer.cells(k, c)]);
    }
    std::sort(r.flat_boundary_nodes.begin(), r.flat_boundary_nodes.end());
    r.flat_boundary_nodes.erase(
        std::unique(r.flat_boundary_nodes.begin(), r.flat_boundary_nodes.end()),
        r.flat_boundary_nodes.end());
    if (report) *report = r;
    throw Error("layer remesh: " + std::to_string(q.inverted_cells.size()) +
                " inverted tets, minimum dihedral angle " + std::to_string(q.min_dihedral_deg) +
                " deg (threshold " + std::to_string(options_.min_dihedral_deg) + ")");
  }

  // The conductor: kept nodes and cells, then the new layer.
  const int kept = static_cast<int>(kept_nodes_.size()), total = kept + r.steiner_points;
  const int kept_cells = static_cast<int>(kept_cells_.size());
  TetMesh m;
  m.points.resize(3, total);
  for (int i = 0; i < kept; ++i) m.points.col(i) = points.col(kept_nodes_[i]);
  m.points.rightCols(r.steiner_points) = layer.points.rightCols(r.steiner_points);
  m.cells.resize(4, kept_cells + layer.num_cells());
  m.labels.resize(m.cells.cols());
  for (int c = 0; c < kept_cells; ++c) {
    for (int k = 0; k < 4; ++k) m.cells(k, c) = node_index_[reference_.cells(k, kept_cells_[c])];
    m.labels[c] = reference_.labels[kept_cells_[c]];
  }
  for (int c = 0; c < layer.num_cells(); ++c) {
    for (int k = 0; k < 4; ++k) {
      const int v = layer.cells(k, c);
      m.cells(k, kept_cells + c) = v < n ? node_index_[boundary_nodes_[v]] : kept + v - n;
    }
    m.labels[kept_cells + c] = layer_label_;
  }
  for (const auto& [name, field] : reference_.point_data) {
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(field.rows(), total);
    for (int i = 0; i < kept; ++i) f.col(i) = field.col(kept_nodes_[i]);
    m.point_data[name] = std::move(f);
  }
  for (const auto& [name, field] : reference_.cell_data) {
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(field.rows(), m.num_cells());
    for (int c = 0; c < kept_cells; ++c) f.col(c) = field.col(kept_cells_[c]);
    m.cell_data[name] = std::move(f);
  }
  r.seconds = seconds_since(start);
  if (report) *report = r;
  return m;
}

std::optional<TetMesh> LayerRemesher::moved(const TetMesh& remeshed, const Eigen::Matrix3Xd& points,
                                            LayerRemeshReport* report) const {
  const auto start = std::chrono::steady_clock::now();
  const int kept = static_cast<int>(kept_nodes_.size());
  const int kept_cells = static_cast<int>(kept_cells_.size());
  if (remeshed.num_points() < kept || remeshed.num_cells() <= kept_cells)
    throw Error("layer move: the mesh (" + std::to_string(remeshed.num_points()) +
                " nodes) is not a remeshed layer of this conductor");
  const SurfaceMesh surface = boundary_at(points);
  TetMesh m = remeshed;
  for (int i = 0; i < kept; ++i) m.points.col(i) = points.col(kept_nodes_[i]);
  // Interior nodes: each at the mean displacement of its edge neighbours (Gauss-Seidel; the layer
  // is a few cells thick, so a few sweeps settle it).
  const int interior = m.num_points() - kept;
  std::vector<std::vector<int>> neighbours(interior);
  for (int c = kept_cells; c < m.num_cells(); ++c)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (a != b && m.cells(a, c) >= kept)
          neighbours[m.cells(a, c) - kept].push_back(m.cells(b, c));
  Eigen::Matrix3Xd d = m.points - remeshed.points;
  d.rightCols(interior).setZero();
  for (int sweep = 0; sweep < 100; ++sweep) {
    double change = 0;
    for (int s = 0; s < interior; ++s) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : neighbours[s]) mean += d.col(j);
      mean /= static_cast<double>(neighbours[s].size());
      change = std::max(change, (mean - d.col(kept + s)).norm());
      d.col(kept + s) = mean;
    }
    if (change < 1e-6) break; // mm
  }
  m.points.rightCols(interior) += d.rightCols(interior);

  LayerRemeshReport r;
  r.steiner_points = interior;
  r.enclosed_mm3 = enclosed_volume(surface);
  auto layer_valid = [&] {
    r.cells = m.num_cells() - kept_cells;
    r.volume_mm3 = 0, r.min_dihedral_deg = 180;
    bool valid = true;
    for (int c = kept_cells; c < m.num_cells(); ++c) {
      const double v = cell_volume(m, c);
      valid &= v > 0;
      r.volume_mm3 += v;
      r.min_dihedral_deg = std::min(r.min_dihedral_deg, cell_quality(m, c).min_dihedral_deg);
    }
    return valid && r.min_dihedral_deg >= options_.min_dihedral_deg;
  };
  bool valid = layer_valid();
  if (!valid && options_.max_flips > 0) {
    std::vector<Tet> layer(static_cast<size_t>(r.cells));
    for (int c = kept_cells; c < m.num_cells(); ++c)
      for (int k = 0; k < 4; ++k) layer[static_cast<size_t>(c - kept_cells)][k] = m.cells(k, c);
    r.flips = repair_by_flips(m.points, layer, options_.min_dihedral_deg, options_.max_flips).flips;
    if (r.flips > 0) {
      const int cells = kept_cells + static_cast<int>(layer.size());
      m.cells.conservativeResize(4, cells);
      for (size_t t = 0; t < layer.size(); ++t)
        for (int k = 0; k < 4; ++k) m.cells(k, kept_cells + static_cast<int>(t)) = layer[t][k];
      m.labels.resize(static_cast<size_t>(kept_cells));
      m.labels.resize(static_cast<size_t>(cells), layer_label_);
      for (auto& [name, field] : m.cell_data) {
        field.conservativeResize(Eigen::NoChange, cells);
        field.rightCols(cells - kept_cells).setZero(); // as for a remesh's new cells
      }
      valid = layer_valid();
    }
  }
  r.seconds = seconds_since(start);
  if (report) *report = r;
  if (!valid) return std::nullopt;
  return m;
}

} // namespace beatfield::torso

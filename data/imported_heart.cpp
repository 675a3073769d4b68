#include "data/imported_heart.hpp"

#include "core/error.hpp"
#include "core/io/mesh_files.hpp"
#include "data/model_labels.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>

namespace beatfield::data {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using Inside = CGAL::Side_of_triangle_mesh<Mesh, K>;

// A CGAL surface from ours, holes filled when asked; throws FileError when it is non-manifold,
// open or self-intersecting.
Mesh checked_mesh(const SurfaceMesh& s, const std::string& source, bool close_holes) {
  Mesh m;
  std::vector<Mesh::Vertex_index> v;
  for (int i = 0; i < s.num_points(); ++i)
    v.push_back(m.add_vertex({s.points(0, i), s.points(1, i), s.points(2, i)}));
  for (int t = 0; t < s.num_triangles(); ++t)
    if (m.add_face(v[s.triangles(0, t)], v[s.triangles(1, t)], v[s.triangles(2, t)]) ==
        Mesh::null_face())
      throw FileError(source, "triangle " + std::to_string(t) +
                                  " makes the surface non-manifold or inconsistently oriented");
  if (CGAL::Polygon_mesh_processing::does_self_intersect(m))
    throw FileError(source, "the surface intersects itself");
  if (close_holes) {
    namespace PMP = CGAL::Polygon_mesh_processing;
    // Stray fragments (under 1% of the faces) go; every remaining border cycle is filled.
    PMP::keep_large_connected_components(m, std::max<std::size_t>(1, m.number_of_faces() / 100));
    m.collect_garbage();
    std::vector<Mesh::Halfedge_index> borders;
    PMP::extract_boundary_cycles(m, std::back_inserter(borders));
    for (auto h : borders) PMP::triangulate_hole(m, h, CGAL::Emptyset_iterator());
  }
  if (!CGAL::is_closed(m))
    throw FileError(source, "the surface is open (it has boundary edges); give closed chamber "
                            "surfaces or use --close-holes");

  return m;
}

} // namespace

struct ImportedGeometry::Index {
  struct Region {
    int label;
    Mesh mesh;
    std::unique_ptr<Tree> tree;
    std::unique_ptr<Inside> inside;
    Eigen::AlignedBox3d box;
  };
  std::vector<Region> regions; // walls first (LV, RV, LA, RA), then blood pools
  // One per label of the model at most (data/model_labels.hpp): a query sorts them on the stack.
  static constexpr std::size_t kMaxRegions = 16;
};

HeartSurfaces read_heart_surfaces(const std::map<std::string, std::filesystem::path>& files) {
  HeartSurfaces h;
  for (const auto& [name, file] : files) {
    const int label = label_from_name(name);
    if (!is_myocardium(label) && !(label >= kLvBlood && label <= kRaBlood))
      throw Error("model import: '" + name +
                  "' is not one of lv|rv|la|ra_myocardium, lv|rv|la|ra_blood");
    h.by_label[label] = io::read_surface(file);
    h.source[label] = file.string();
  }
  if (!h.by_label.count(kLvMyocardium) || !h.by_label.count(kRvMyocardium))
    throw Error("model import: the LV and RV myocardium surfaces are required");
  return h;
}

HeartSurfaces heart_surfaces_from_mesh(const TetMesh& mesh, const std::string& source) {
  const LabelledFaces faces = extract_labelled_faces(mesh);
  HeartSurfaces h;
  for (int label : {kLvMyocardium, kRvMyocardium, kLaMyocardium, kRaMyocardium, kLvBlood, kRvBlood,
                    kLaBlood, kRaBlood}) {
    std::vector<int> which;
    for (int f = 0; f < faces.size(); ++f)
      if ((faces.owner_label[f] == label) != (faces.neighbour_label[f] == label))
        which.push_back(f);
    if (which.empty()) continue;
    SurfaceMesh surface = make_surface(mesh, faces, which);
    // Faces point out of their owner; turn those owned by the other side outward from `label`.
    for (size_t j = 0; j < which.size(); ++j)
      if (faces.owner_label[which[j]] != label)
        std::swap(surface.triangles(1, static_cast<Eigen::Index>(j)),
                  surface.triangles(2, static_cast<Eigen::Index>(j)));
    h.by_label[label] = std::move(surface);
    h.source[label] = source + " (boundary of label " + std::to_string(label) + ")";
  }
  if (!h.by_label.count(kLvMyocardium) || !h.by_label.count(kRvMyocardium))
    throw FileError(source, "no cells with the LV (1) and RV (2) myocardium labels");
  return h;
}

ImportedGeometry::ImportedGeometry(const HeartSurfaces& heart, const TorsoShape& torso,
                                   const HeartPlacement& placement, double layer_mm,
                                   double shell_mm, double annulus_mm)
    : index_(std::make_unique<Index>()), torso_(torso), layer_mm_(layer_mm), shell_mm_(shell_mm),
      annulus_mm_(annulus_mm) {
  for (const auto& [label, surface] : heart.by_label) {
    Index::Region r;
    r.label = label;
    r.mesh = checked_mesh(surface, heart.source.at(label), heart.close_holes);
    for (auto v : r.mesh.vertices()) {
      const auto& q = r.mesh.point(v);
      r.box.extend(Eigen::Vector3d(q.x(), q.y(), q.z()));
    }
    index_->regions.push_back(std::move(r));
  }
  // A wall given as epicardium and endocardium (two closed components) without its own blood
  // surface: the inner components enclose the blood pool.
  for (size_t k = 0, n = index_->regions.size(); k < n; ++k) {
    auto& wall = index_->regions[k];
    if (!is_myocardium(wall.label) || heart.by_label.count(wall.label + 10)) continue;
    auto component = wall.mesh.add_property_map<Mesh::Face_index, std::size_t>("f:component").first;
    const std::size_t count =
        CGAL::Polygon_mesh_processing::connected_components(wall.mesh, component);
    if (count < 2) continue;
    std::vector<Eigen::AlignedBox3d> boxes(count);
    for (auto f : wall.mesh.faces())
      for (auto v : vertices_around_face(wall.mesh.halfedge(f), wall.mesh)) {
        const auto& q = wall.mesh.point(v);
        boxes[component[f]].extend(Eigen::Vector3d(q.x(), q.y(), q.z()));
      }
    std::size_t outer = 0;
    for (std::size_t c = 1; c < count; ++c)
      if (boxes[c].volume() > boxes[outer].volume()) outer = c;
    Index::Region blood;
    blood.label = wall.label + 10;
    blood.mesh = wall.mesh;
    auto copy = blood.mesh.property_map<Mesh::Face_index, std::size_t>("f:component").first;
    for (auto f : blood.mesh.faces())
      if (copy[f] == outer) CGAL::Euler::remove_face(blood.mesh.halfedge(f), blood.mesh);
    blood.mesh.collect_garbage();
    for (std::size_t c = 0; c < count; ++c)
      if (c != outer) blood.box.extend(boxes[c]);
    index_->regions.push_back(std::move(blood));
  }
  if (index_->regions.size() > Index::kMaxRegions)
    throw Error("model import: " + std::to_string(index_->regions.size()) +
                " heart regions, more than the labels of a model");
  for (auto& r : index_->regions) { // after the moves: the trees point into the meshes
    r.tree = std::make_unique<Tree>(faces(r.mesh).first, faces(r.mesh).second, r.mesh);
    r.tree->accelerate_distance_queries();
    r.inside = std::make_unique<Inside>(*r.tree);
    source_box_.extend(r.box);
  }
  // Heart axes in the source frame: principal axis of the LV wall toward the atria (or away
  // from the apex region when no atria are given), septal direction LV -> RV.
  auto centroid = [&](int label) {
    const auto& p = heart.by_label.at(label).points;
    return Eigen::Vector3d(p.rowwise().mean());
  };
  const auto& lv = heart.by_label.at(kLvMyocardium).points;
  const Eigen::Vector3d c_lv = centroid(kLvMyocardium);
  const Eigen::Matrix3d cov = (lv.colwise() - c_lv) * (lv.colwise() - c_lv).transpose();
  Eigen::Vector3d z = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  Eigen::Vector3d toward_base = Eigen::Vector3d::Zero();
  for (int a : {kLaMyocardium, kRaMyocardium})
    if (heart.by_label.count(a)) toward_base += centroid(a) - c_lv;
  if (toward_base.norm() == 0) toward_base = c_lv - lv.col(0); // no atria: any orientation
  if (z.dot(toward_base) < 0) z = -z;
  Eigen::Vector3d x = centroid(kRvMyocardium) - c_lv;
  x = (x - x.dot(z) * z).normalized();
  source_frame_.col(0) = x;
  source_frame_.col(1) = z.cross(x);
  source_frame_.col(2) = z;
  Eigen::Index apex = 0;
  ((lv.colwise() - c_lv).transpose() * z).minCoeff(&apex);
  apex_source_ = lv.col(apex);
  // Same orientation and apex position as the built-in heart.
  const HeartShape builtin;
  const HeartPose pose = place_heart(builtin, torso, placement);
  rotation_ = pose.rotation;
  apex_body_ = pose.to_body(builtin.apex());
}

ImportedGeometry::~ImportedGeometry() = default;

Eigen::Vector3d ImportedGeometry::to_source(const Eigen::Vector3d& b) const {
  return apex_source_ + source_frame_ * (rotation_.transpose() * (b - apex_body_));
}

int ImportedGeometry::heart_region(const Eigen::Vector3d& p, double* distance) const {
  const K::Point_3 q(p.x(), p.y(), p.z());
  const double far = layer_mm_ + shell_mm_ + 1;
  *distance = 1e300;
  if (source_box_.exteriorDistance(p) > far) return kOutside;
  for (const auto& r : index_->regions) {
    if (r.box.contains(p) && (*r.inside)(q) == CGAL::ON_BOUNDED_SIDE) {
      if (is_atrial(r.label)) // atrial tissue next to a ventricular wall: the passive annulus
        for (const auto& v : index_->regions)
          if (is_ventricular(v.label) && v.box.exteriorDistance(p) < annulus_mm_ &&
              std::sqrt(CGAL::to_double(v.tree->squared_distance(q))) < annulus_mm_)
            return kValvePlane;
      return r.label;
    }
  }
  // Outside them all: the nearest surface, nearest boxes first, so that a box no nearer than the
  // distance found (a surface's distance is never below its box's) costs no closest-point query
  // (they were two thirds of a model import).
  std::array<std::pair<double, const Index::Region*>, Index::kMaxRegions> near;
  std::size_t count = 0;
  for (const auto& r : index_->regions)
    if (const double box = r.box.exteriorDistance(p); box <= far) near[count++] = {box, &r};
  std::sort(near.begin(), near.begin() + count,
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t k = 0; k < count && near[k].first < *distance; ++k)
    *distance =
        std::min(*distance, std::sqrt(CGAL::to_double(near[k].second->tree->squared_distance(q))));
  return kOutside;
}

int ImportedGeometry::label(const Eigen::Vector3d& b) const {
  if (!torso_.inside(b)) return kOutside;
  double d;
  const int region = heart_region(to_source(b), &d);
  if (region != kOutside) return region;
  if (d < layer_mm_) return kPericardialLayer;
  if (d < layer_mm_ + shell_mm_) return kSurroundingTissue;
  return torso_.label(b);
}

int ImportedGeometry::heart_label(const Eigen::Vector3d& b) const {
  double d;
  const int region = heart_region(to_source(b), &d);
  if (region != kOutside) return region;
  return d >= layer_mm_ && d < layer_mm_ + shell_mm_ ? kSurroundingTissue : kOutside;
}

double ImportedGeometry::envelope_distance(const Eigen::Vector3d& b) const {
  double d;
  return heart_region(to_source(b), &d) != kOutside ? -1 : d;
}

Eigen::AlignedBox3d ImportedGeometry::torso_bounds() const {
  return torso_.bounds();
}

Eigen::AlignedBox3d ImportedGeometry::heart_bounds() const {
  Eigen::AlignedBox3d body;
  const double m = layer_mm_ + shell_mm_ + 5;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c = source_box_.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
    const Eigen::Vector3d local = source_frame_.transpose() * (c - apex_source_);
    body.extend(apex_body_ + rotation_ * local);
  }
  body.min().array() -= m;
  body.max().array() += m;
  return body;
}

} // namespace beatfield::data

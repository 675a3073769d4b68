#include "mechanics/cavity_volume.hpp"

#include "core/error.hpp"
#include "mechanics/surface_integrals.hpp"

#include <algorithm>
#include <map>

namespace beatfield {

IndexMatrix reversed_triangles(const IndexMatrix& t) {
  IndexMatrix r(6, t.cols());
  const int order[6] = {0, 2, 1, 5, 4, 3}; // vertices 0 2 1, midpoints (0,2) (2,1) (1,0)
  for (int k = 0; k < t.cols(); ++k)
    for (int a = 0; a < 6; ++a) r(a, k) = t(order[a], k);
  return r;
}

namespace {

struct LidEdge {
  int from, to, mid; // in the lid's orientation
};

// The lid edges as closed simple loops. A rim that touches itself at a vertex (two openings
// sharing a node: the default preset's LA has one) is split there, one loop per opening; keyed by
// vertex, one of its two edges was lost and the fan covered neither opening (+26 mL on that LA).
std::vector<std::vector<LidEdge>> simple_loops(const std::vector<LidEdge>& edges) {
  std::multimap<int, size_t> leaving;
  for (size_t e = 0; e < edges.size(); ++e) leaving.emplace(edges[e].from, e);
  std::vector<char> used(edges.size(), 0);
  std::vector<std::vector<LidEdge>> loops;
  for (size_t first = 0; first < edges.size(); ++first) {
    if (used[first]) continue;
    std::vector<LidEdge> path;
    std::map<int, size_t> position; // vertex -> the path's edge leaving it
    for (size_t e = first;;) {
      used[e] = 1;
      position[edges[e].from] = path.size();
      path.push_back(edges[e]);
      const int v = edges[e].to;
      if (const auto at = position.find(v); at != position.end()) { // a loop closes at v
        const size_t k = at->second;
        for (size_t j = k; j < path.size(); ++j) position.erase(path[j].from);
        loops.emplace_back(path.begin() + static_cast<std::ptrdiff_t>(k), path.end());
        path.resize(k);
        if (path.empty()) break;
      }
      const auto [begin, end] = leaving.equal_range(v);
      const auto next = std::find_if(begin, end, [&](const auto& l) { return !used[l.second]; });
      if (next == end) throw Error("cavity: the wall's boundary is not a set of closed loops");
      e = next->second;
    }
  }
  return loops;
}

// One flat fan lid per closed loop of the lid edges, centred at the mean of the loop's vertices,
// appended to the cavity.
void add_fan_lids(const std::vector<LidEdge>& edges, CavitySurface& cavity,
                  std::vector<Eigen::Matrix<int, 6, 1>>& tris) {
  const int num_mesh_points = cavity.num_mesh_points;
  for (const std::vector<LidEdge>& loop : simple_loops(edges)) {
    const int centre = num_mesh_points + static_cast<int>(cavity.virtual_nodes.size());
    std::vector<std::pair<int, double>> mean;
    for (const LidEdge& e : loop) mean.push_back({e.from, 1.0 / loop.size()});
    cavity.virtual_nodes.push_back(mean);
    std::map<int, int> spoke; // rim vertex -> virtual midpoint of its spoke to the centre
    for (const LidEdge& e : loop) {
      spoke[e.from] = num_mesh_points + static_cast<int>(cavity.virtual_nodes.size());
      auto half = mean;
      for (auto& [m, w] : half) w *= 0.5;
      half.push_back({e.from, 0.5});
      cavity.virtual_nodes.push_back(half);
    }
    for (const LidEdge& e : loop) {
      Eigen::Matrix<int, 6, 1> t;
      t << e.from, e.to, centre, e.mid, spoke[e.to], spoke[e.from];
      tris.push_back(t);
    }
  }
}

CavitySurface with_wall(const IndexMatrix& wall, int num_mesh_points,
                        std::vector<Eigen::Matrix<int, 6, 1>>& tris) {
  if (wall.rows() != 6) throw Error("cavity: the wall must have 6-node triangles");
  CavitySurface cavity;
  cavity.num_mesh_points = num_mesh_points;
  for (int t = 0; t < wall.cols(); ++t) tris.push_back(wall.col(t));
  return cavity;
}

void finish(CavitySurface& cavity, const std::vector<Eigen::Matrix<int, 6, 1>>& tris) {
  cavity.triangles.resize(6, tris.size());
  for (size_t t = 0; t < tris.size(); ++t) cavity.triangles.col(t) = tris[t];
}

} // namespace

CavitySurface close_cavity(const IndexMatrix& wall, int num_mesh_points) {
  std::vector<Eigen::Matrix<int, 6, 1>> tris;
  CavitySurface cavity = with_wall(wall, num_mesh_points, tris);
  // Directed boundary edges: used once; the lid runs them the other way.
  const int edge[3][3] = {{0, 1, 3}, {1, 2, 4}, {2, 0, 5}};
  std::map<std::pair<int, int>, int> directed; // (from, to) -> midpoint
  for (int t = 0; t < wall.cols(); ++t)
    for (const auto& e : edge) directed[{wall(e[0], t), wall(e[1], t)}] = wall(e[2], t);
  std::vector<LidEdge> lid;
  for (const auto& [e, mid] : directed)
    if (!directed.count({e.second, e.first})) lid.push_back({e.second, e.first, mid});
  add_fan_lids(lid, cavity, tris);
  finish(cavity, tris);
  return cavity;
}

CavitySurface close_cavity(const IndexMatrix& wall, int num_mesh_points,
                           const std::vector<IndexMatrix>& rims) {
  std::vector<Eigen::Matrix<int, 6, 1>> tris;
  CavitySurface cavity = with_wall(wall, num_mesh_points, tris);
  for (const IndexMatrix& rim : rims) {
    if (rim.rows() != 3) throw Error("cavity: a lid rim must list (from, to, midpoint) edges");
    std::vector<LidEdge> lid;
    for (Eigen::Index j = 0; j < rim.cols(); ++j) lid.push_back({rim(1, j), rim(0, j), rim(2, j)});
    add_fan_lids(lid, cavity, tris);
  }
  finish(cavity, tris);
  return cavity;
}

Eigen::Matrix3Xd cavity_points(const CavitySurface& c, const Eigen::Matrix3Xd& x) {
  if (x.cols() != c.num_mesh_points) throw Error("cavity: positions of the wrong size");
  Eigen::Matrix3Xd all(3, c.num_mesh_points + c.virtual_nodes.size());
  all.leftCols(c.num_mesh_points) = x;
  for (size_t v = 0; v < c.virtual_nodes.size(); ++v) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const auto& [n, w] : c.virtual_nodes[v]) p += w * x.col(n);
    all.col(c.num_mesh_points + v) = p;
  }
  return all;
}

double cavity_volume_mm3(const CavitySurface& c, const Eigen::Matrix3Xd& x, Eigen::VectorXd* dV) {
  const Eigen::Matrix3Xd all = cavity_points(c, x);
  Eigen::Matrix3Xd grad = Eigen::Matrix3Xd::Zero(3, all.cols());
  double volume = 0;
  for (int t = 0; t < c.triangles.cols(); ++t) {
    Eigen::Matrix<double, 3, 6> xt;
    for (int a = 0; a < 6; ++a) xt.col(a) = all.col(c.triangles(a, t));
    for (const SurfacePointData& q : surface_points(xt)) {
      volume += (xt * q.N).dot(q.normal_area) / 3.0;
      for (int a = 0; a < 6; ++a) grad.col(c.triangles(a, t)) += q.N[a] * q.normal_area;
    }
  }
  if (dV) {
    for (size_t v = 0; v < c.virtual_nodes.size(); ++v)
      for (const auto& [n, w] : c.virtual_nodes[v])
        grad.col(n) += w * grad.col(c.num_mesh_points + v);
    *dV = Eigen::Map<const Eigen::VectorXd>(grad.data(), 3 * c.num_mesh_points);
  }
  return volume;
}

} // namespace beatfield

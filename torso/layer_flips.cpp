#include "torso/layer_flips.hpp"

#include "core/mesh_measures.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace beatfield::torso {
namespace {

// True when (p[0], p[1], p[2], p[3]) is an even permutation of (0, 1, 2, 3).
bool even(const std::array<int, 4>& p) {
  int inversions = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) inversions += p[a] > p[b];
  return inversions % 2 == 0;
}

// A flip: the tets it removes and the ones that fill the same polyhedron.
struct Candidate {
  std::vector<int> removed;
  std::vector<Tet> added;
  double worst_added = -std::numeric_limits<double>::infinity();
};

class Flipper {
public:
  Flipper(const Eigen::Matrix3Xd& x, std::vector<Tet>& tets, double min_dihedral_deg)
      : x_(x), tets_(tets), min_dihedral_deg_(min_dihedral_deg), alive_(tets.size(), 1),
        incident_(static_cast<size_t>(x.cols())) {
    for (int t = 0; t < static_cast<int>(tets_.size()); ++t)
      for (int v : tets_[static_cast<size_t>(t)]) incident_[static_cast<size_t>(v)].push_back(t);
  }

  int size() const { return static_cast<int>(tets_.size()); }

  bool bad(int t) const {
    if (!alive_[static_cast<size_t>(t)]) return false;
    const Tet& k = tets_[static_cast<size_t>(t)];
    if (quality(k) <= 0) return true;
    const Eigen::Vector3d p[4] = {x_.col(k[0]), x_.col(k[1]), x_.col(k[2]), x_.col(k[3])};
    return tet_quality(p).min_dihedral_deg < min_dihedral_deg_;
  }

  // Applies the flip of t (a face or one of its edges) that best raises the worst quality of the
  // tets it touches; false when none raises it. The new tets go to `created`.
  bool flip(int t, std::vector<int>& created) {
    Candidate best;
    const Tet& k = tets_[static_cast<size_t>(t)];
    for (int f = 0; f < 4; ++f) face_flip(t, f, best);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edge_removal(k[i], k[j], best);
    if (best.removed.empty()) return false;
    for (int r : best.removed) {
      alive_[static_cast<size_t>(r)] = 0;
      for (int v : tets_[static_cast<size_t>(r)]) {
        std::vector<int>& in = incident_[static_cast<size_t>(v)];
        in.erase(std::find(in.begin(), in.end(), r));
      }
    }
    for (const Tet& n : best.added) {
      const int id = size();
      tets_.push_back(n), alive_.push_back(1), created.push_back(id);
      for (int v : n) incident_[static_cast<size_t>(v)].push_back(id);
    }
    return true;
  }

  void compact() {
    size_t kept = 0;
    for (size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t]) tets_[kept++] = tets_[t];
    tets_.resize(kept);
  }

private:
  // Signed volume over the cube of the rms edge, scaled to 1 for the regular tet.
  double quality(const Tet& t) const {
    const Eigen::Vector3d o = x_.col(t[0]), a = x_.col(t[1]) - o, b = x_.col(t[2]) - o,
                          c = x_.col(t[3]) - o;
    const double squares = a.squaredNorm() + b.squaredNorm() + c.squaredNorm() +
                           (b - a).squaredNorm() + (c - a).squaredNorm() + (c - b).squaredNorm();
    const double rms = std::sqrt(squares / 6.0);
    return std::sqrt(2.0) * a.dot(b.cross(c)) / (rms * rms * rms);
  }
  bool contains(int t, int v) const {
    const Tet& k = tets_[static_cast<size_t>(t)];
    return k[0] == v || k[1] == v || k[2] == v || k[3] == v;
  }
  bool has_edge(int a, int b) const {
    for (int t : incident_[static_cast<size_t>(a)])
      if (contains(t, b)) return true;
    return false;
  }
  bool has_face(int a, int b, int c) const {
    for (int t : incident_[static_cast<size_t>(a)])
      if (contains(t, b) && contains(t, c)) return true;
    return false;
  }

  void consider(Candidate& best, std::vector<int> removed, std::vector<Tet> added) const {
    double worst_removed = std::numeric_limits<double>::infinity(), worst_added = worst_removed;
    for (int r : removed) worst_removed = std::min(worst_removed, quality(tets_[r]));
    for (const Tet& n : added) worst_added = std::min(worst_added, quality(n));
    if (worst_added <= worst_removed + 1e-12 || worst_added <= best.worst_added) return;
    best = {std::move(removed), std::move(added), worst_added};
  }

  // 2-3 flip of the face opposite local vertex f: tets (a, b, c, d) and (a, c, b, e) become three
  // around the new edge d-e.
  void face_flip(int t, int f, Candidate& best) const {
    const Tet& k = tets_[static_cast<size_t>(t)];
    std::array<int, 3> o{};
    for (int i = 0, n = 0; i < 4; ++i)
      if (i != f) o[static_cast<size_t>(n++)] = i;
    if (!even({o[0], o[1], o[2], f})) std::swap(o[0], o[1]);
    const int a = k[o[0]], b = k[o[1]], c = k[o[2]], d = k[f];
    int u = -1;
    for (int s : incident_[static_cast<size_t>(a)])
      if (s != t && contains(s, b) && contains(s, c)) u = s;
    if (u < 0) return; // a boundary face
    int e = -1;
    for (int v : tets_[static_cast<size_t>(u)])
      if (v != a && v != b && v != c) e = v;
    if (has_edge(d, e)) return;
    consider(best, {t, u}, {Tet{a, b, e, d}, Tet{b, c, e, d}, Tet{c, a, e, d}});
  }

  // Removal of edge a-b when its ring of tets closes (an interior edge): the ring's polygon r is
  // triangulated as a fan and each triangle (p, q, s) gives tets (p, q, s, a) and (p, s, q, b).
  void edge_removal(int a, int b, Candidate& best) const {
    std::vector<int> ring_tets;
    std::vector<std::pair<int, int>> next; // (y, x): x follows y in the ring
    for (int s : incident_[static_cast<size_t>(a)]) {
      if (!contains(s, b)) continue;
      const Tet& k = tets_[static_cast<size_t>(s)];
      std::array<int, 4> p{};
      int n = 2;
      for (int i = 0; i < 4; ++i) {
        if (k[i] == a)
          p[0] = i;
        else if (k[i] == b)
          p[1] = i;
        else
          p[static_cast<size_t>(n++)] = i;
      }
      // (a, b, x, y) positive: seen from a the ring runs from y to x.
      if (!even(p)) std::swap(p[2], p[3]);
      ring_tets.push_back(s);
      next.emplace_back(k[p[3]], k[p[2]]);
    }
    const int n = static_cast<int>(ring_tets.size());
    if (n < 3 || n > 7) return;
    std::vector<int> ring{next[0].first};
    for (int step = 0; step < n; ++step) {
      const auto it = std::find_if(next.begin(), next.end(),
                                   [&](const auto& e) { return e.first == ring.back(); });
      if (it == next.end()) return; // open: a boundary edge
      ring.push_back(it->second);
    }
    if (ring.back() != ring.front()) return;
    ring.pop_back();
    std::vector<int> sorted = ring;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return;
    if (n == 3 && has_face(ring[0], ring[1], ring[2])) return;
    for (int apex = 0; apex < (n == 3 ? 1 : n); ++apex) {
      auto r = [&](int i) { return ring[static_cast<size_t>((apex + i) % n)]; };
      bool fresh = true;
      for (int m = 2; m <= n - 2; ++m) fresh &= !has_edge(r(0), r(m));
      if (!fresh) continue;
      std::vector<Tet> added;
      for (int m = 1; m <= n - 2; ++m) {
        added.push_back({r(0), r(m), r(m + 1), a});
        added.push_back({r(0), r(m + 1), r(m), b});
      }
      consider(best, ring_tets, std::move(added));
    }
  }

  const Eigen::Matrix3Xd& x_;
  std::vector<Tet>& tets_;
  double min_dihedral_deg_;
  std::vector<char> alive_;
  std::vector<std::vector<int>> incident_;
};

} // namespace

FlipReport repair_by_flips(const Eigen::Matrix3Xd& points_mm, std::vector<Tet>& tets,
                           double min_dihedral_deg, int max_flips) {
  Flipper flipper(points_mm, tets, min_dihedral_deg);
  FlipReport report;
  // Passes over the bad tets until one flips nothing: a flip nearby can make a tet flippable.
  for (bool progress = true; progress && report.flips < max_flips;) {
    progress = false;
    std::deque<int> queue;
    for (int t = 0; t < flipper.size(); ++t)
      if (flipper.bad(t)) queue.push_back(t);
    while (!queue.empty() && report.flips < max_flips) {
      const int t = queue.front();
      queue.pop_front();
      std::vector<int> created;
      if (!flipper.bad(t) || !flipper.flip(t, created)) continue;
      ++report.flips, progress = true;
      for (int s : created)
        if (flipper.bad(s)) queue.push_back(s);
    }
  }
  for (int t = 0; t < flipper.size(); ++t) report.bad_left += flipper.bad(t);
  flipper.compact();
  return report;
}

} // namespace beatfield::torso

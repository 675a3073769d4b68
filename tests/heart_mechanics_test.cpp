// The built-in heart's solid: materials everywhere, the four cavities closed by lids agreeing
// with the model's own cavity volumes, and pressure surfaces facing the blood.
#include "core/surface.hpp"
#include "data/model_labels.hpp"
#include "mechanics/cavity_volume.hpp"
#include "studies/heart_mechanics.hpp"

#include "test_helpers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <map>
#include <set>

namespace beatfield {
namespace {

TEST(HeartMechanics, CoarseModelSolidHasClosedCavitiesAndInwardLoads) {
  const data::HeartModel& model = test::coarse_model();
  const HeartSolid h = heart_solid(model);
  ASSERT_EQ(h.chambers.size(), 4u);
  ASSERT_EQ(h.problem.pressure_surfaces.size(), 4u);
  EXPECT_FALSE(h.problem.dirichlet.at(0).nodes.empty());
  // Solved: cardiac tissue without vessel walls and shell; every solid node maps to a model node
  // at the same place.
  for (int label : h.problem.mesh.labels) {
    EXPECT_TRUE(data::is_heart_solid(label) && label != data::kVesselWall) << label;
    if (!(data::is_heart_solid(label) && label != data::kVesselWall)) break;
  }
  ASSERT_EQ(h.model_node.size(), size_t(h.problem.mesh.num_points()));
  for (size_t i = 0; i < h.model_node.size(); i += 97)
    EXPECT_EQ(
        (model.mechanics.points.col(h.model_node[i]) - h.problem.mesh.points.col(int(i))).norm(),
        0.0);
  const Eigen::Matrix3Xd& X = h.problem.mesh.points;
  for (size_t k = 0; k < h.chambers.size(); ++k) {
    const std::string& name = h.problem.pressure_surfaces[k].name;
    // Quadratic cavity with fan lids against the model's flat-triangle closure: the same blood.
    const double v = cavity_volume_mm3(h.chambers[k].cavity, X);
    const double v_model = model.cavity(name).volume_mm3(model.mechanics.points);
    std::printf("%s: fan-lid cavity %.1f mL, model closure %.1f mL\n", name.c_str(), 1e-3 * v,
                1e-3 * v_model);
    // (The LA once gave 38.7 mL against 66.3: vein-wall faces in its wall opened the closure.)
    EXPECT_NEAR(v / v_model, 1, 0.02) << name;
    // The load surface faces the blood: a closed surface's 1/3 int x.n da is minus the volume
    // over the wall part when the normals point into the cavity, so the wall integral of the
    // reversed triangles is negative relative to the cavity's centroid.
    const IndexMatrix& t = h.problem.pressure_surfaces[k].triangles;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (Eigen::Index j = 0; j < t.cols(); ++j) centre += X.col(t(0, j));
    centre /= static_cast<double>(t.cols());
    double flux = 0;
    for (Eigen::Index j = 0; j < t.cols(); ++j) {
      const Eigen::Vector3d a = X.col(t(0, j)), b = X.col(t(1, j)), c = X.col(t(2, j));
      flux += ((a + b + c) / 3 - centre).dot((b - a).cross(c - a));
    }
    EXPECT_LT(flux, 0) << name << ": the pressure surface must face into the cavity";
  }
  // The sac faces the heart: from every sac triangle the normal points to the epicardium, so the
  // nearest epicardial node lies on the normal's side.
  ASSERT_GT(h.sac_triangles.cols(), 100);
  ASSERT_GT(h.epicardium.cols(), 100);
  int facing = 0;
  for (Eigen::Index j = 0; j < h.sac_triangles.cols(); ++j) {
    const Eigen::Vector3d a = h.sac_points_mm.col(h.sac_triangles(0, j)),
                          b = h.sac_points_mm.col(h.sac_triangles(1, j)),
                          c = h.sac_points_mm.col(h.sac_triangles(2, j));
    const Eigen::Vector3d centre = (a + b + c) / 3, normal = (b - a).cross(c - a);
    double best = 1e300;
    Eigen::Vector3d nearest;
    for (Eigen::Index e = 0; e < h.epicardium.cols(); ++e) {
      const Eigen::Vector3d y = X.col(h.epicardium(0, e));
      if ((y - centre).squaredNorm() < best) best = (y - centre).squaredNorm(), nearest = y;
    }
    facing += (nearest - centre).dot(normal) > 0;
  }
  EXPECT_GT(facing, 0.95 * h.sac_triangles.cols());
  // The vessel joins: faces of solved cells whose every node is held, pointing out of the tissue
  // (away from their cell), and on them all but a few held vertices (the rest join a vessel by an
  // edge or a vertex only).
  const IndexMatrix& joins = h.vessel_joins;
  ASSERT_GT(joins.cols(), 100);
  std::set<int> held(h.problem.dirichlet[0].nodes.begin(), h.problem.dirichlet[0].nodes.end());
  std::map<std::array<int, 3>, int> cell_of_face;
  const TetMesh& mesh = h.problem.mesh;
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f;
      for (int k = 0, j = 0; k < 4; ++k)
        if (k != skip) f[j++] = mesh.cells(k, c);
      std::sort(f.begin(), f.end());
      cell_of_face[f] = c;
    }
  std::set<int> on_joins;
  int outward = 0;
  for (Eigen::Index j = 0; j < joins.cols(); ++j) {
    for (int k = 0; k < 6; ++k) ASSERT_TRUE(held.count(joins(k, j))) << "join face " << j;
    std::array<int, 3> f = {joins(0, j), joins(1, j), joins(2, j)};
    on_joins.insert(f.begin(), f.end());
    std::sort(f.begin(), f.end());
    const auto it = cell_of_face.find(f);
    ASSERT_NE(it, cell_of_face.end()) << "join face " << j << " is not a face of a solved cell";
    Eigen::Vector3d cell_centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) cell_centre += X.col(mesh.cells(k, it->second)) / 4;
    const Eigen::Vector3d a = X.col(joins(0, j)), b = X.col(joins(1, j)), c = X.col(joins(2, j));
    outward += ((a + b + c) / 3 - cell_centre).dot((b - a).cross(c - a)) > 0;
  }
  EXPECT_EQ(outward, joins.cols());
  std::set<int> held_vertices;
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < 4; ++k)
      if (held.count(mesh.cells(k, c))) held_vertices.insert(mesh.cells(k, c));
  EXPECT_GT(on_joins.size(), 0.9 * held_vertices.size()) << held_vertices.size();
  // A solver builds on it (surfaces are faces of the mesh, every label has a material).
  const SolidSolver solver(h.problem);
  EXPECT_EQ(solver.num_dofs(), 4 * h.problem.mesh.num_points());
}

// The arterial joins are the two rings where the built-in aorta and pulmonary trunk leave the
// valve slab: their roots (data/heart_shape.cpp) lie 33 mm apart on the slab's top, so each ring
// is centred within 10 mm of the valve plane's height and the two about 33 mm apart; the six
// veins join the atria.
TEST(HeartMechanics, ArterialJoinsAreTheAortaAndPulmonaryTrunk) {
  const data::HeartModel& model = test::coarse_model();
  const HeartSolid h = heart_solid(model);
  const IndexMatrix& joins = h.vessel_joins;
  ASSERT_EQ(h.arterial_join.size(), size_t(joins.cols()));
  const Eigen::Matrix3Xd& X = h.problem.mesh.points;
  // Rings of arterial faces: connected through shared nodes (union-find).
  std::map<int, int> parent;
  std::function<int(int)> root = [&](int a) {
    if (!parent.count(a)) parent[a] = a;
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  int arterial = 0;
  for (Eigen::Index j = 0; j < joins.cols(); ++j) {
    if (!h.arterial_join[j]) continue;
    ++arterial;
    for (int k = 1; k < 6; ++k) parent[root(joins(k, j))] = root(joins(0, j));
  }
  std::map<int, Eigen::Vector3d> sum;
  std::map<int, int> count;
  for (Eigen::Index j = 0; j < joins.cols(); ++j)
    if (h.arterial_join[j]) {
      const int r = root(joins(0, j));
      if (!sum.count(r)) sum[r] = Eigen::Vector3d::Zero();
      sum[r] += (X.col(joins(0, j)) + X.col(joins(1, j)) + X.col(joins(2, j))) / 3, ++count[r];
    }
  ASSERT_EQ(sum.size(), 2u) << arterial << " arterial join faces";
  EXPECT_LT(arterial, joins.cols() / 2); // six veins against two arteries
  std::vector<Eigen::Vector3d> centres;
  const double valve = valve_plane_height_mm(h, model);
  for (const auto& [r, s] : sum) {
    centres.push_back(s / count[r]);
    EXPECT_NEAR(model.height_above_apex_mm(centres.back()), valve, 10.0);
  }
  std::printf("%d arterial join faces of %d; rings %.1f and %.1f mm above the apex (valve plane "
              "%.1f), %.1f mm apart\n",
              arterial, int(joins.cols()), model.height_above_apex_mm(centres[0]),
              model.height_above_apex_mm(centres[1]), valve, (centres[0] - centres[1]).norm());
  EXPECT_NEAR((centres[0] - centres[1]).norm(), 33, 8);
}

TEST(HeartMechanics, TissuesTakeTheChosenPassiveLawsAndModuli) {
  // Fibre stretch 1.1 in the cell's own frame: Guccione et al. 1991 with the canine fit gives
  // W = C/2 (exp(bf E_ff^2) - 1), E_ff = (1.1^2 - 1) / 2 = 0.105; Usyk with Gurev's parameters
  // C/2 (exp(bff E_ff^2) - 1).
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d C = Eigen::Vector3d(1.21, 1, 1).asDiagonal();
  const double e = 0.105;
  for (const auto& [law, expected] :
       {std::pair{"guccione", 0.876 / 2 * (std::exp(18.48 * e * e) - 1)},
        std::pair{"usyk", 0.88 / 2 * (std::exp(8.0 * e * e) - 1)}}) {
    HeartTissue tissue;
    tissue.myocardium_law = law;
    const HeartSolid h = heart_solid(test::coarse_model(), tissue);
    for (int label :
         {data::kLvMyocardium, data::kRvMyocardium, data::kLaMyocardium, data::kRaMyocardium})
      EXPECT_NEAR(h.problem.materials.at(label).law->evaluate(C, R, true).energy_kPa, expected,
                  1e-12)
          << law << ", label " << label;
    // The passive tissue keeps its neo-Hookean law: W = mu/2 (tr C - 3) = 50/2 * 0.21.
    EXPECT_NEAR(h.problem.materials.at(data::kValvePlane).law->evaluate(C, R, true).energy_kPa,
                50.0 / 2 * 0.21, 1e-9);
    // The stiffness scale multiplies the energy (every term carries C) and leaves the valves.
    tissue.myocardium_stiffness_scale = 0.3;
    const HeartSolid soft = heart_solid(test::coarse_model(), tissue);
    EXPECT_NEAR(soft.problem.materials.at(data::kLvMyocardium).law->evaluate(C, R, true).energy_kPa,
                0.3 * expected, 1e-12)
        << law;
    EXPECT_NEAR(soft.problem.materials.at(data::kValvePlane).law->evaluate(C, R, true).energy_kPa,
                50.0 / 2 * 0.21, 1e-9);
  }
  // The fat's shear and bulk moduli as set; the tissues keep their 1000 kPa.
  HeartTissue tissue;
  tissue.fat_mu_kPa = 4, tissue.fat_bulk_kPa = 20;
  const HeartSolid h = heart_solid(test::coarse_model(), tissue);
  const RegionMaterial& fat = h.problem.materials.at(data::kEpicardialFat);
  EXPECT_NEAR(fat.law->evaluate(C, R, true).energy_kPa, 4.0 / 2 * 0.21, 1e-9);
  EXPECT_EQ(fat.bulk_modulus_kPa, 20);
  EXPECT_EQ(h.problem.materials.at(data::kLvMyocardium).bulk_modulus_kPa, 1000);
}

// Without the fat: the solid keeps every myocardium and valve-plane cell of the model (no piece
// of it hangs on the fat alone), and its boundary is loaded everywhere as with the fat: each face
// the tissue shared with the fat is epicardium, facing out of its cell, and the boundary area
// that is neither a pressure surface, epicardium nor a vessel join stays as small as with fat.
TEST(HeartMechanics, WithoutTheFatTheEpicardiumIsTheTissueBeneathIt) {
  const data::HeartModel& model = test::coarse_model();
  HeartTissue tissue;
  tissue.fat_in_solid = false;
  const HeartSolid lean = heart_solid(model, tissue), full = heart_solid(model);
  const TetMesh& all = model.mechanics;
  std::map<int, int> model_cells, solid_cells;
  for (int l : all.labels) ++model_cells[l];
  for (int l : lean.problem.mesh.labels) ++solid_cells[l];
  EXPECT_EQ(solid_cells.count(data::kEpicardialFat), 0u);
  EXPECT_FALSE(lean.problem.materials.count(data::kEpicardialFat));
  for (int l = data::kLvMyocardium; l <= data::kValvePlane; ++l)
    EXPECT_EQ(solid_cells[l], model_cells[l]) << "label " << l;

  using Face = std::array<int, 3>;
  auto key = [](int a, int b, int c) {
    Face f = {a, b, c};
    std::sort(f.begin(), f.end());
    return f;
  };
  // Model faces between the tissue (1-5) and the fat, in the lean solid's numbering.
  std::map<Face, std::pair<int, int>> labels_of_face; // labels of the cells either side
  for (int c = 0; c < all.num_cells(); ++c)
    for (int skip = 0; skip < 4; ++skip) {
      int v[3], j = 0;
      for (int k = 0; k < 4; ++k)
        if (k != skip) v[j++] = all.cells(k, c);
      auto [it, inserted] = labels_of_face.try_emplace(key(v[0], v[1], v[2]), all.labels[c], -1);
      if (!inserted) it->second.second = all.labels[c];
    }
  std::vector<int> lean_of_model(all.num_points(), -1);
  for (size_t i = 0; i < lean.model_node.size(); ++i) lean_of_model[lean.model_node[i]] = int(i);
  std::set<Face> under_fat;
  for (const auto& [f, l] : labels_of_face) {
    const auto [a, b] = std::minmax(l.first, l.second);
    if (a >= data::kLvMyocardium && a <= data::kValvePlane && b == data::kEpicardialFat)
      under_fat.insert(key(lean_of_model[f[0]], lean_of_model[f[1]], lean_of_model[f[2]]));
  }
  ASSERT_GT(under_fat.size(), 500u);
  std::set<Face> epi;
  for (Eigen::Index j = 0; j < lean.epicardium.cols(); ++j)
    epi.insert(key(lean.epicardium(0, j), lean.epicardium(1, j), lean.epicardium(2, j)));
  int covered = 0;
  for (const Face& f : under_fat) covered += epi.count(f);
  EXPECT_EQ(covered, int(under_fat.size()));
  const TetMesh& m = lean.problem.mesh;
  std::map<Face, int> cell_of_face;
  for (int c = 0; c < m.num_cells(); ++c)
    for (int skip = 0; skip < 4; ++skip) {
      int v[3], j = 0;
      for (int k = 0; k < 4; ++k)
        if (k != skip) v[j++] = m.cells(k, c);
      cell_of_face[key(v[0], v[1], v[2])] = c;
    }
  int outward = 0;
  for (Eigen::Index j = 0; j < lean.epicardium.cols(); ++j) {
    const Eigen::Vector3d a = m.points.col(lean.epicardium(0, j)),
                          b = m.points.col(lean.epicardium(1, j)),
                          c = m.points.col(lean.epicardium(2, j));
    const int cell =
        cell_of_face.at(key(lean.epicardium(0, j), lean.epicardium(1, j), lean.epicardium(2, j)));
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) centre += m.points.col(m.cells(k, cell)) / 4;
    outward += ((a + b + c) / 3 - centre).dot((b - a).cross(c - a)) > 0;
  }
  EXPECT_EQ(outward, lean.epicardium.cols());

  // Boundary area by condition, flat triangles through the vertices.
  auto uncovered_fraction = [&](const HeartSolid& h) {
    const Eigen::Matrix3Xd& X = h.problem.mesh.points;
    auto area = [&](int a, int b, int c) {
      return 0.5 * (X.col(b) - X.col(a)).cross(X.col(c) - X.col(a)).norm();
    };
    std::set<Face> loaded;
    auto add = [&](const IndexMatrix& t) {
      for (Eigen::Index j = 0; j < t.cols(); ++j) loaded.insert(key(t(0, j), t(1, j), t(2, j)));
    };
    for (const auto& s : h.problem.pressure_surfaces) add(s.triangles);
    add(h.epicardium), add(h.vessel_joins);
    const LabelledFaces faces = extract_labelled_faces(h.problem.mesh);
    double total = 0, bare = 0;
    for (int f = 0; f < faces.size(); ++f) {
      if (faces.neighbour_label[f] != -1) continue;
      const auto& t = faces.triangles;
      const double a = area(t(0, f), t(1, f), t(2, f));
      total += a;
      if (!loaded.count(key(t(0, f), t(1, f), t(2, f)))) bare += a;
    }
    return bare / total;
  };
  const double bare_lean = uncovered_fraction(lean), bare_full = uncovered_fraction(full);
  std::printf("boundary area under no condition: %.4f without the fat, %.4f with it\n", bare_lean,
              bare_full);
  EXPECT_LT(bare_lean, bare_full + 0.01);
  const SolidSolver solver(lean.problem);
  EXPECT_LT(solver.num_dofs(), 4 * full.problem.mesh.num_points());
}

// The tapered pericardial springs: each band's faces lie at their band's height between the
// apex and the valve plane, with the scale falling linearly from the apex; no face is in two
// bands; the ventricles' epicardium is covered and the atria's is not, unless asked for (the beat's
// profile), as a last band at scale 0.
TEST(HeartMechanics, PericardialBandsTaperFromApexToValvePlane) {
  const data::HeartModel& model = test::coarse_model();
  const HeartSolid h = heart_solid(model);
  const int n = 10;
  const std::vector<EpicardialBand> bands = apex_to_base_bands(h, model, n);
  ASSERT_GE(bands.size(), 8u);
  const TetMesh& m = h.problem.mesh;
  auto height = [&](int v) { return model.height_above_apex_mm(m.points.col(v)); };
  // The valve plane lies between the apex and the top of the solid (the atria above it).
  const double base = valve_plane_height_mm(h, model);
  double top = 0;
  for (int v = 0; v < m.num_points(); ++v) top = std::max(top, height(v));
  EXPECT_GT(base, 0.4 * top);
  EXPECT_LT(base, 0.9 * top);
  std::set<std::array<int, 3>> seen;
  double last_scale = 2;
  for (const EpicardialBand& b : bands) {
    EXPECT_LT(b.scale, last_scale);
    last_scale = b.scale;
    const double lo = (1 - b.scale - 0.5 / n) * base, hi = (1 - b.scale + 0.5 / n) * base;
    for (Eigen::Index f = 0; f < b.faces.cols(); ++f) {
      const double z = (height(b.faces(0, f)) + height(b.faces(1, f)) + height(b.faces(2, f))) / 3;
      EXPECT_GE(z, lo - 1e-9);
      EXPECT_LT(z, hi + 1e-9);
      EXPECT_TRUE(seen.insert({b.faces(0, f), b.faces(1, f), b.faces(2, f)}).second);
    }
  }
  // Which chambers' tissue the banded faces belong to: ventricles (and fat over them), no atria.
  std::map<int, int> label_of_node;
  for (int c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) label_of_node[m.cells(k, c)] = m.labels[c];
  int atrial = 0;
  for (const auto& f : seen)
    atrial += label_of_node[f[0]] == data::kLaMyocardium &&
              label_of_node[f[1]] == data::kLaMyocardium &&
              label_of_node[f[2]] == data::kLaMyocardium;
  EXPECT_EQ(atrial, 0);
  EXPECT_GT(seen.size(), 0.3 * h.epicardium.cols());
  EXPECT_LT(seen.size(), h.epicardium.cols());
  // With the atria (the beat's profile): the same bands, then every other epicardial face once,
  // all at or above the valve plane, at scale 0.
  const std::vector<EpicardialBand> all = apex_to_base_bands(h, model, n, true);
  ASSERT_EQ(all.size(), bands.size() + 1);
  EXPECT_EQ(all.back().scale, 0.0);
  for (size_t b = 0; b < bands.size(); ++b) EXPECT_EQ(all[b].faces, bands[b].faces);
  const IndexMatrix& rest = all.back().faces;
  EXPECT_EQ(static_cast<Eigen::Index>(seen.size()) + rest.cols(), h.epicardium.cols());
  for (Eigen::Index f = 0; f < rest.cols(); ++f) {
    const double z = (height(rest(0, f)) + height(rest(1, f)) + height(rest(2, f))) / 3;
    EXPECT_GE(z, base - 1e-9);
    EXPECT_TRUE(seen.insert({rest(0, f), rest(1, f), rest(2, f)}).second);
  }
}

} // namespace
} // namespace beatfield

// The forward problem on the built-in model with the heart moved and the pericardial layer
// remeshed. Unmoved, the remeshed conductor is the same geometry meshed anew: its leads must agree
// with the model's own conductor within the discretisation error of the layer. Moved rigidly by
// 2 mm, the leads change, and they change back when the heart returns; the layer carried along
// (not remeshed) gives the leads of a remesh.
#include "core/error.hpp"
#include "data/model_labels.hpp"
#include "studies/moving_torso_forward.hpp"
#include "studies/static_variants.hpp"
#include "studies/study_schema.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <gtest/gtest.h>

namespace beatfield {
namespace {

TEST(MovingTorsoForward, RemeshedUnmovedConductorGivesTheModelsLeads) {
  const data::HeartModel& model = test::coarse_model();
  const Config cfg = Config::resolve(study_schema(), "", {});
  const BidomainConductivity sigma = bidomain_from_monodomain(0.5, 0.3);
  const TorsoForward fixed(model, cfg, sigma);
  // Rigid motions: the passive tissue is not held off the sac, which would bend them.
  const Config rigid = Config::resolve(study_schema(), "", {"forward.sac_clearance_mm=0"});
  MovingTorsoForward moving(model, rigid, sigma);
  // A source with a clear dipole: depolarised base, resting apex.
  Eigen::VectorXd vm(model.ep.num_points());
  for (int i = 0; i < vm.size(); ++i)
    vm[i] = model.ep.points(2, i) > model.apex_mm.z() + 40 ? 20 : -85;
  const auto reference = fixed.solve(vm).electrodes_mV;
  const double scale = reference.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.1);

  moving.move(Eigen::Matrix3Xd::Zero(3, model.conductor.num_points()));
  const auto remeshed = moving.solve(vm).electrodes_mV;
  const torso::LayerRemeshReport& layer = moving.last_cost().layer;
  std::printf("layer: %d tets, %d Steiner points, min dihedral %.2f deg; electrodes differ by "
              "%.4f of the largest\n",
              layer.cells, layer.steiner_points, layer.min_dihedral_deg,
              (remeshed - reference).cwiseAbs().maxCoeff() / scale);
  // The layer is passive tissue a few mm thick at the torso's conductivity: a new mesh of it
  // moves the electrode potentials by well under 1% of their range.
  EXPECT_LT((remeshed - reference).cwiseAbs().maxCoeff(), 0.01 * scale);

  Eigen::Matrix3Xd shift = Eigen::Matrix3Xd::Zero(3, model.conductor.num_points());
  shift.row(0).setConstant(2.0); // mm, left
  moving.move(shift);
  EXPECT_GT((moving.solve(vm).electrodes_mV - reference).cwiseAbs().maxCoeff(), 0.01 * scale);
  // 0.3 mm further (a frame's motion in ejection): the layer is carried along, not remeshed.
  shift.row(0).setConstant(2.3);
  moving.move(shift);
  std::printf("carried layer: min dihedral %.2f deg\n", moving.last_cost().layer.min_dihedral_deg);
  ASSERT_TRUE(moving.last_cost().layer_kept);
  const auto shifted = moving.solve(vm).electrodes_mV;
  // The carried layer and a new mesh of the same geometry agree within the layer's
  // discretisation error (as above), and the factorization updated in place equals a new one.
  const Config remeshing = Config::resolve(
      study_schema(), "", {"forward.layer_update=remesh", "forward.sac_clearance_mm=0"});
  MovingTorsoForward fresh(model, remeshing, sigma);
  fresh.move(shift);
  EXPECT_FALSE(fresh.last_cost().layer_kept);
  EXPECT_LT((fresh.solve(vm).electrodes_mV - shifted).cwiseAbs().maxCoeff(), 0.01 * scale);
  const TorsoForward rebuilt(model, moving.conductor(), moving.ep_to_conductor(), rigid, sigma);
  EXPECT_LT((rebuilt.solve(vm).electrodes_mV - shifted).cwiseAbs().maxCoeff(), 1e-9 * scale);
  moving.move(Eigen::Matrix3Xd::Zero(3, model.conductor.num_points()));
  EXPECT_LT((moving.solve(vm).electrodes_mV - reference).cwiseAbs().maxCoeff(), 0.01 * scale);
}

// Per node on the heart's side of the pericardial layer and not in the myocardium: its gap (mm)
// to the cavity wall across the layer (the closest wall point along that triangle's normal into
// the layer), on conductor m.
std::vector<double> passive_gaps_mm(const TetMesh& m) {
  const LayerSides sides = layer_sides(m);
  std::vector<char> myocardium(m.num_points(), 0);
  for (int c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) myocardium[m.cells(k, c)] |= data::is_myocardium(m.labels[c]);
  std::vector<double> gaps;
  for (int i = 0; i < m.num_points(); ++i) {
    if (!sides.heart_side[i] || myocardium[i]) continue;
    Eigen::Vector3d at, normal;
    sides.wall->closest(m.points.col(i), at, normal);
    gaps.push_back((m.points.col(i) - at).dot(normal));
  }
  return gaps;
}

// The heart shortens towards its apex, the base descending 4 mm (the apex still): the plain
// harmonic extension carries the fat and vessel stubs with it, through the cavity wall where
// the layer is thinner; held off
// it at the clearance (1 mm, or a node's own imaged gap where smaller), they slide on it and
// the layer remeshes. No passive node then lies nearer the wall than half the clearance except
// those that did so in the image (where the vessels leave the cavity).
TEST(MovingTorsoForward, PassiveTissueSlidesOnTheSacInsteadOfCrossingIt) {
  const data::HeartModel& model = test::coarse_model();
  const BidomainConductivity sigma = bidomain_from_monodomain(0.5, 0.3);
  Eigen::Matrix3Xd shift = Eigen::Matrix3Xd::Zero(3, model.conductor.num_points());
  double base = 0;
  for (int i : model.ep_to_conductor)
    base = std::max(base, model.height_above_apex_mm(model.conductor.points.col(i)));
  for (int i = 0; i < shift.cols(); ++i)
    shift.col(i) =
        -4.0 *
        std::clamp(model.height_above_apex_mm(model.conductor.points.col(i)) / base, 0.0, 1.0) *
        model.long_axis; // mm
  MovingTorsoForward plain(
      model, Config::resolve(study_schema(), "", {"forward.sac_clearance_mm=0"}), sigma);
  EXPECT_THROW(plain.move(shift), Error);
  MovingTorsoForward sliding(model, Config::resolve(study_schema(), "", {}), sigma);
  sliding.move(shift);
  const std::vector<double> before = passive_gaps_mm(model.conductor),
                            after = passive_gaps_mm(sliding.conductor());
  ASSERT_EQ(before.size(), after.size());
  auto nearer = [](const std::vector<double>& g, double limit) {
    return std::count_if(g.begin(), g.end(), [limit](double x) { return x < limit; });
  };
  std::printf("%d passive nodes held; nearer than 0.5 mm: %d in the image, %d moved; smallest "
              "gap %.3f mm in the image, %.3f moved\n",
              sliding.last_cost().sac_held_nodes, int(nearer(before, 0.5)), int(nearer(after, 0.5)),
              *std::min_element(before.begin(), before.end()),
              *std::min_element(after.begin(), after.end()));
  EXPECT_GT(sliding.last_cost().sac_held_nodes, 10);
  EXPECT_LE(nearer(after, 0.5 - 1e-6), nearer(before, 0.5));
}

// Motions of the coarse model's conductor: the heart shifted 1 mm (a valid frame) and the base
// descending 4 mm, which with nothing holding the fat off the sac (forward.sac_clearance_mm = 0)
// crosses the cavity wall, so that its conductor cannot be built.
struct ValidAndFailingMotion {
  explicit ValidAndFailingMotion(const data::HeartModel& model) : m(model.conductor) {
    shift = Eigen::Matrix3Xd::Zero(3, m.num_points()), descent = shift;
    shift.row(0).setConstant(1.0); // mm
    double base = 0;
    for (int i : model.ep_to_conductor)
      base = std::max(base, model.height_above_apex_mm(m.points.col(i)));
    for (int i = 0; i < m.num_points(); ++i)
      descent.col(i) = -4.0 *
                       std::clamp(model.height_above_apex_mm(m.points.col(i)) / base, 0.0, 1.0) *
                       model.long_axis;
  }
  ConductorMotion motion(const Eigen::Matrix3Xd& u) const {
    ConductorMotion c{u, std::vector<char>(m.num_points(), 0), {}};
    for (int cell = 0; cell < m.num_cells(); ++cell)
      for (int k = 0; k < 4; ++k)
        c.from_solid[m.cells(k, cell)] |= data::is_myocardium(m.labels[cell]);
    for (const char* name : {"fibre", "sheet"}) c.fibre_frame[name] = m.point_data.at(name);
    return c;
  }
  const TetMesh& m;
  Eigen::Matrix3Xd shift, descent;
};

MovingTorsoForward holding_one_frame(const data::HeartModel& model) {
  return MovingTorsoForward(
      model,
      Config::resolve(study_schema(), "",
                      {"forward.sac_clearance_mm=0", "forward.max_held_frames=1"}),
      bidomain_from_monodomain(0.5, 0.3));
}

// A frame whose conductor cannot be built is solved on the last frame's conductor, its leads
// exactly the last frame's; one frame more than forward.max_held_frames in a row stops with the
// error, and a frame that moves again resets the count.
TEST(MovingTorsoForward, AFrameWhoseConductorCannotBeBuiltIsSolvedOnTheLastOne) {
  const data::HeartModel& model = test::coarse_model();
  const ValidAndFailingMotion frames(model);
  MovingTorsoForward moving = holding_one_frame(model);
  Eigen::VectorXd vm(model.ep.num_points());
  for (int i = 0; i < vm.size(); ++i)
    vm[i] = model.ep.points(2, i) > model.apex_mm.z() + 40 ? 20 : -85;

  ASSERT_TRUE(moving.move_or_hold(frames.motion(frames.shift)));
  const TetMesh moved = moving.conductor();
  const Eigen::VectorXd last = moving.solve(vm).electrodes_mV;
  EXPECT_FALSE(moving.move_or_hold(frames.motion(frames.descent)));
  std::printf("held: %s\n", moving.held_because().c_str());
  EXPECT_FALSE(moving.held_because().empty());
  EXPECT_EQ((moving.conductor().points - moved.points).norm(), 0.0);
  EXPECT_EQ((moving.solve(vm).electrodes_mV - last).norm(), 0.0);
  EXPECT_THROW(moving.move_or_hold(frames.motion(frames.descent)), Error);
  ASSERT_TRUE(moving.move_or_hold(frames.motion(frames.shift)));
  EXPECT_FALSE(moving.move_or_hold(frames.motion(frames.descent)));
}

// A static variant whose own heart frame cannot be built takes the nearest one that can, within
// forward.max_held_frames (1 here) frames, the earlier at equal distance; the conductor is then
// that frame's own. Error naming every frame tried when none can be built.
TEST(MovingTorsoForward, AStaticVariantWhoseFrameCannotBeBuiltTakesTheNearestThatCan) {
  const data::HeartModel& model = test::coarse_model();
  const ValidAndFailingMotion frames(model);
  const std::vector<double> times = {0, 4, 8, 12};
  auto motion_of = [&](const std::vector<int>& failing) {
    return [&, failing](int k) {
      const bool fails = std::find(failing.begin(), failing.end(), k) != failing.end();
      return frames.motion(fails ? frames.descent : (0.5 * k) * frames.shift);
    };
  };
  MovingTorsoForward moving = holding_one_frame(model);
  std::vector<std::string> failed;
  const VariantFrame f =
      move_to_variant_frame(moving, {"endsystolic", 4, 1}, times, motion_of({1}), failed);
  EXPECT_EQ(f.name, "endsystolic");
  EXPECT_EQ(f.heart_frame, 0);
  EXPECT_EQ(f.t_ms, 0);
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_NE(failed[0].find("frame at 4.0"), std::string::npos) << failed[0];
  MovingTorsoForward direct = holding_one_frame(model);
  direct.move(frames.motion(0 * frames.shift));
  EXPECT_EQ((moving.conductor().points - direct.conductor().points).norm(), 0.0);
  // The earlier neighbour fails too: the later one.
  failed.clear();
  EXPECT_EQ(move_to_variant_frame(moving, {"endsystolic", 4, 1}, times, motion_of({0, 1}), failed)
                .heart_frame,
            2);
  EXPECT_EQ(failed.size(), 2u);
  failed.clear();
  try {
    move_to_variant_frame(moving, {"endsystolic", 4, 1}, times, motion_of({0, 1, 2}), failed);
    ADD_FAILURE() << "no frame could be built, and no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    for (const char* t : {"frame at 0.0", "frame at 4.0", "frame at 8.0", "max_held_frames"})
      EXPECT_NE(what.find(t), std::string::npos) << what;
  }
}

} // namespace
} // namespace beatfield

// The forward problem on the built-in model with the heart moved and the pericardial layer
// remeshed. Unmoved, the remeshed conductor is the same geometry meshed anew: its leads must agree
// with the model's own conductor within the discretisation error of the layer. Moved rigidly by
// 2 mm, the leads change, and they change back when the heart returns; the layer carried along
// (not remeshed) gives the leads of a remesh.
#include "studies/moving_torso_forward.hpp"
#include "studies/study_schema.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

namespace beatfield {
namespace {

TEST(MovingTorsoForward, RemeshedUnmovedConductorGivesTheModelsLeads) {
  const data::HeartModel& model = test::coarse_model();
  const Config cfg = Config::resolve(study_schema(), "", {});
  const BidomainConductivity sigma = bidomain_from_monodomain(0.5, 0.3);
  const TorsoForward fixed(model, cfg, sigma);
  MovingTorsoForward moving(model, cfg, sigma);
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
  const Config remeshing = Config::resolve(study_schema(), "", {"forward.layer_update=remesh"});
  MovingTorsoForward fresh(model, remeshing, sigma);
  fresh.move(shift);
  EXPECT_FALSE(fresh.last_cost().layer_kept);
  EXPECT_LT((fresh.solve(vm).electrodes_mV - shifted).cwiseAbs().maxCoeff(), 0.01 * scale);
  const TorsoForward rebuilt(model, moving.conductor(), moving.ep_to_conductor(), cfg, sigma);
  EXPECT_LT((rebuilt.solve(vm).electrodes_mV - shifted).cwiseAbs().maxCoeff(), 1e-9 * scale);
  moving.move(Eigen::Matrix3Xd::Zero(3, model.conductor.num_points()));
  EXPECT_LT((moving.solve(vm).electrodes_mV - reference).cwiseAbs().maxCoeff(), 0.01 * scale);
}

} // namespace
} // namespace beatfield

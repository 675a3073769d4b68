#pragma once
#include "core/harmonic_extension.hpp"
#include "core/untangle.hpp"
#include "mechanics/pericardial_contact.hpp"
#include "studies/conductor_motion.hpp"
#include "studies/torso_forward.hpp"
#include "torso/layer_remesher.hpp"
#include "torso/layer_unfold.hpp"

#include <array>
#include <memory>

namespace beatfield {

// The forward problem with the heart moved inside the fixed torso: the myocardium's nodes (and
// those of the passive tissue the solid solves) take a given displacement, the rest of the heart
// (blood pools, vessel stubs, and any valves and fat not given) follows by harmonic extension, the
// pericardial layer is remeshed between the moved epicardium and the fixed cavity wall
// (torso::LayerRemesher), and the conductor is assembled and factorized anew. With
// `forward.layer_update = keep` the last remeshed layer is carried along while its tets stay
// valid (above `forward.layer_min_dihedral_deg`, none inverted, no crossing): no TetGen, and
// the sparsity and symbolic factorization are kept. Passive heart tissue that the extension would
// bring nearer the cavity wall than `forward.sac_clearance_mm` slides on it at that distance
// instead (frictionless: the pericardium holds the fat in while the base descends).
// The two sides of conductor m's pericardial layer: the fixed wall around it as a contact
// obstacle whose normals point into the layer (null when there is none), and per node whether
// it lies on the heart's side.
struct LayerSides {
  std::unique_ptr<ContactObstacle> wall;
  std::vector<char> heart_side;
};
LayerSides layer_sides(const TetMesh& m);

class MovingTorsoForward {
public:
  MovingTorsoForward(const data::HeartModel& model, const Config& config,
                     const BidomainConductivity& ventricles,
                     const std::optional<BidomainConductivity>& atria = std::nullopt);

  struct Cost {
    double move_s = 0, remesh_s = 0, setup_s = 0; // extension; TetGen + checks; FE + CHOLMOD
    bool layer_kept = false;                      // the last layer carried along, not remeshed
    UntangleReport untangle;                      // flipped slivers repaired in the moved heart
    torso::UnfoldReport unfold;                   // folds of its surface across the layer
    int sac_held_nodes = 0;                       // passive surface nodes held off the sac
    torso::LayerRemeshReport layer;
  };
  // `displacement_mm` (3 x conductor nodes) is read at the nodes marked in `given` (by default
  // the myocardium's), the rest of the heart follows by harmonic extension; `fibre_frame`
  // (optional: "fibre" and "sheet", 3 x conductor nodes, pushed forward with F) replaces the
  // model's. Error (with the remesher's diagnosis) when the layer cannot be remeshed.
  void move(const Eigen::Matrix3Xd& displacement_mm, const FieldMap* fibre_frame = nullptr,
            const std::vector<char>* given = nullptr);
  // The conductor's heart moved with the solid (myocardium and the solid's passive tissue).
  void move(const ConductorMotion& m) { move(m.displacement_mm, &m.fibre_frame, &m.from_solid); }
  // move(m), and where the moved conductor cannot be built (the untangling or the layer fail)
  // the last one held for this frame: false then, the reason in held_because(). Error when more
  // than `forward.max_held_frames` frames in a row would be held (the heart would lag behind).
  bool move_or_hold(const ConductorMotion& m);
  const std::string& held_because() const { return held_because_; }
  int max_held_frames() const { return max_held_frames_; }
  // For many solves on the last move's geometry (a static variant): a new factorization if that
  // move carried the layer (its solves would be CG on an earlier frame's factor).
  void factorize_if_carried();
  // Vm (mV) on the EP nodes, on the conductor of the last move (the model's before any).
  TorsoForward::Frame solve(const Eigen::VectorXd& vm_ep_mV) const {
    return forward_->solve(vm_ep_mV);
  }

  const TetMesh& conductor() const { return *conductor_; }
  // EP node -> node of conductor().
  const std::vector<int>& ep_to_conductor() const {
    return remeshed_ ? ep_to_conductor_ : model_.ep_to_conductor;
  }
  const Cost& last_cost() const { return cost_; }
  const SurfaceMesh& body_surface() const { return forward_->body_surface(); }
  const BodySurface& body() const { return forward_->body(); }

private:
  void facing_sac(double clearance_mm); // sets sac_, facing_sac_ and held_gap_mm_
  std::unique_ptr<TorsoForward> new_forward(const TetMesh& conductor) const; // factorized afresh
  const data::HeartModel& model_;
  Config config_;
  BidomainConductivity ventricles_;
  std::optional<BidomainConductivity> atria_;
  torso::LayerRemesher remesher_;
  bool keep_layer_;                   // forward.layer_update = keep
  bool remeshed_ = false;             // conductor_ is a remesh (in the remesher's numbering)
  std::vector<int> ep_to_conductor_;  // into remeshed conductors
  std::vector<char> myocardium_node_; // conductor nodes of myocardium cells
  std::vector<char> heart_node_;      // of heart cells: the nodes that move
  TetMesh passive_;                   // the rest of the heart, with its conductor nodes
  std::vector<int> passive_node_;     // passive_ node -> conductor node
  // Extension passes that hold passive surface nodes off the sac; the last is kept as it is.
  static constexpr int kSacPasses = 3;
  // Over passive_, one per pass (the first: the given nodes alone), kept for the next frame.
  std::array<std::unique_ptr<HarmonicExtension>, kSacPasses + 1> extensions_;
  // The cavity wall (pointing into the layer) and the passive_ nodes across the layer from it,
  // each with the gap it is held to: the clearance, or its imaged gap where that is smaller.
  std::unique_ptr<ContactObstacle> sac_;
  std::vector<int> facing_sac_;
  std::vector<double> held_gap_mm_;
  std::unique_ptr<TetMesh> conductor_;
  std::unique_ptr<TorsoForward> forward_;
  BodySurface body_; // in the remeshed conductors' numbering: the torso does not move
  Cost cost_;
  int max_held_frames_;      // forward.max_held_frames
  int held_in_a_row_ = 0;    // frames held since the last one moved
  std::string held_because_; // the last held frame's failure
};

} // namespace beatfield

#include "studies/moving_torso_forward.hpp"

#include "core/error.hpp"
#include "core/harmonic_extension.hpp"
#include "core/stopwatch.hpp"
#include "core/surface.hpp"
#include "data/model_labels.hpp"

#include <optional>

namespace beatfield {
namespace {

torso::LayerRemeshOptions layer_options(const Config& cfg) {
  torso::LayerRemeshOptions o;
  o.min_dihedral_deg = cfg.get_double("forward.layer_min_dihedral_deg");
  o.max_flips = cfg.get_int("forward.layer_max_flips");
  return o;
}

} // namespace

MovingTorsoForward::MovingTorsoForward(const data::HeartModel& model, const Config& config,
                                       const BidomainConductivity& ventricles,
                                       const std::optional<BidomainConductivity>& atria)
    : model_(model), config_(config), ventricles_(ventricles), atria_(atria),
      remesher_(model.conductor, data::kPericardialLayer, layer_options(config)),
      keep_layer_(config.get_string("forward.layer_update") == "keep"),
      conductor_(std::make_unique<TetMesh>(model.conductor)),
      max_held_frames_(config.get_int("forward.max_held_frames")) {
  const TetMesh& m = model.conductor;
  for (int i : model.ep_to_conductor) {
    if (remesher_.node_index()[i] < 0)
      throw Error("moving conductor: EP node at conductor node " + std::to_string(i) +
                  " lies inside the pericardial layer");
    ep_to_conductor_.push_back(remesher_.node_index()[i]);
  }
  myocardium_node_.assign(m.num_points(), 0);
  heart_node_.assign(m.num_points(), 0);
  for (int c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) {
      myocardium_node_[m.cells(k, c)] |= data::is_myocardium(m.labels[c]);
      heart_node_[m.cells(k, c)] |= data::is_heart(m.labels[c]);
    }
  passive_ = submesh(
      m, [](int l) { return data::is_heart(l) && !data::is_myocardium(l); }, &passive_node_);
  facing_sac(config.get_double("forward.sac_clearance_mm"));
  forward_ = std::make_unique<TorsoForward>(model, *conductor_, model.ep_to_conductor, config,
                                            ventricles, atria);
  body_ = forward_->body().renumbered(remesher_.node_index());
}

LayerSides layer_sides(const TetMesh& m) {
  const LabelledFaces faces = extract_labelled_faces(m);
  LayerSides sides;
  sides.heart_side.assign(m.num_points(), 0);
  std::vector<Eigen::Index> wall; // the layer's faces against the fixed tissue around it
  for (int f = 0; f < faces.size(); ++f) {
    const int o = faces.owner_label[f], n = faces.neighbour_label[f];
    if (o == data::kPericardialLayer && n >= 0 && !data::is_heart(n)) wall.push_back(f);
    if (data::is_heart(o) && n == data::kPericardialLayer)
      for (int k = 0; k < 3; ++k) sides.heart_side[faces.triangles(k, f)] = 1;
  }
  if (wall.empty()) return sides;
  ContactCondition c;
  c.surface.triangles.resize(6, 0);
  c.obstacle_points_mm = m.points;
  // Faces point out of their owner, the layer: reversed, into it.
  c.obstacle_triangles = faces.triangles(Eigen::all, wall).colwise().reverse();
  sides.wall = std::make_unique<ContactObstacle>(c, m.points);
  return sides;
}

void MovingTorsoForward::facing_sac(double clearance_mm) {
  if (clearance_mm <= 0 || passive_.num_points() == 0) return;
  LayerSides sides = layer_sides(model_.conductor);
  if (!sides.wall) return;
  sac_ = std::move(sides.wall);
  for (int i = 0; i < passive_.num_points(); ++i) {
    if (!sides.heart_side[passive_node_[i]] || myocardium_node_[passive_node_[i]]) continue;
    Eigen::Vector3d at, normal;
    const Eigen::Vector3d x = passive_.points.col(i);
    sac_->closest(x, at, normal);
    const double gap = (x - at).dot(normal);
    // Nodes nearer than half the clearance are where vessels leave the cavity: not held.
    if (gap < 0.5 * clearance_mm) continue;
    facing_sac_.push_back(i);
    held_gap_mm_.push_back(std::min(clearance_mm, gap));
  }
}

void MovingTorsoForward::move(const Eigen::Matrix3Xd& u, const FieldMap* fibre_frame,
                              const std::vector<char>* given) {
  const TetMesh& m = model_.conductor;
  if (u.cols() != m.num_points() || (given && static_cast<int>(given->size()) != m.num_points()))
    throw Error("moving conductor: " + std::to_string(u.cols()) + " displacements for " +
                std::to_string(m.num_points()) + " conductor nodes");
  auto start = std::chrono::steady_clock::now();
  const std::vector<char>& known = given ? *given : myocardium_node_;
  Eigen::Matrix3Xd d = Eigen::Matrix3Xd::Zero(3, m.num_points());
  for (int i = 0; i < m.num_points(); ++i)
    if (known[i] && heart_node_[i]) d.col(i) = u.col(i);
  cost_ = {};
  if (passive_.num_points() > 0) {
    std::vector<int> fixed_nodes, held_nodes;
    std::vector<char> fixed(passive_.num_points(), 0);
    for (int i = 0; i < passive_.num_points(); ++i)
      if (known[passive_node_[i]]) fixed_nodes.push_back(i), fixed[i] = 1;
    Eigen::MatrixXd given(3, static_cast<Eigen::Index>(fixed_nodes.size()));
    for (size_t k = 0; k < fixed_nodes.size(); ++k)
      given.col(static_cast<Eigen::Index>(k)) = u.col(passive_node_[fixed_nodes[k]]);
    std::vector<Eigen::Vector3d> held_values;
    // Passes of the extension, each holding the surface nodes it brought too near the sac.
    for (int pass = 0;; ++pass) {
      // Each pass has its own extension, kept: a frame that holds the same nodes as the one
      // before reuses its factorization, and a new set costs a numeric factorization only.
      std::unique_ptr<HarmonicExtension>& extension = extensions_[static_cast<size_t>(pass)];
      if (!extension || extension->fixed_nodes() != fixed_nodes)
        extension = std::make_unique<HarmonicExtension>(passive_, fixed_nodes);
      extension->hold(held_nodes);
      Eigen::MatrixXd held(3, static_cast<Eigen::Index>(held_nodes.size()));
      for (size_t k = 0; k < held_values.size(); ++k)
        held.col(static_cast<Eigen::Index>(k)) = held_values[k];
      const Eigen::MatrixXd up = extension->apply(given, held);
      int newly_held = 0;
      for (size_t k = 0; k < facing_sac_.size() && pass < kSacPasses; ++k) {
        const int i = facing_sac_[k];
        if (fixed[i]) continue;
        const Eigen::Vector3d x = passive_.points.col(i) + up.col(i);
        Eigen::Vector3d at, normal;
        sac_->closest(x, at, normal);
        const double gap = (x - at).dot(normal);
        if (gap >= held_gap_mm_[k]) continue;
        // Pushed back along the wall's normal by the shortfall only: continuous in the motion
        // (placing it at the closest point plus the gap jumps where that point is on an edge).
        held_nodes.push_back(i), fixed[i] = 1, ++newly_held;
        held_values.push_back(up.col(i) + (held_gap_mm_[k] - gap) * normal);
      }
      cost_.sac_held_nodes += newly_held;
      if (newly_held > 0) continue;
      for (int i = 0; i < passive_.num_points(); ++i)
        if (!known[passive_node_[i]]) d.col(passive_node_[i]) = up.col(i);
      break;
    }
  }
  cost_.untangle = untangle_or_smooth(m, remesher_.kept_cells(), heart_node_, d);
  cost_.move_s = seconds_since(start);
  // The new conductor and its solver are built before the current ones are replaced: on failure
  // the last stays valid.
  start = std::chrono::steady_clock::now();
  std::unique_ptr<TetMesh> next;
  std::optional<std::vector<int>> crossings; // checked once for the carry and the remesh
  if (keep_layer_ && remeshed_) {
    const Eigen::Matrix3Xd x = m.points + d;
    crossings = remesher_.crossing_nodes(x);
    if (crossings->empty())
      if (auto carried = remesher_.moved(*conductor_, x, &cost_.layer))
        next = std::make_unique<TetMesh>(std::move(*carried));
  }
  cost_.layer_kept = next != nullptr;
  if (!next)
    next = std::make_unique<TetMesh>(torso::remesh_unfolded(m, remesher_, heart_node_, d,
                                                            cost_.layer, cost_.unfold, 3,
                                                            crossings ? &*crossings : nullptr));
  cost_.remesh_s = seconds_since(start); // with the crossing checks and any repair
  if (fibre_frame)
    for (const char* name : {"fibre", "sheet"}) {
      if (!fibre_frame->count(name) || fibre_frame->at(name).cols() != u.cols())
        throw Error(std::string("moving conductor: the fibre frame needs '") + name +
                    "' at every conductor node");
      const Eigen::MatrixXd& f = fibre_frame->at(name);
      Eigen::MatrixXd& g = next->point_data.at(name);
      for (size_t i = 0; i < remesher_.kept_nodes().size(); ++i)
        g.col(static_cast<Eigen::Index>(i)) = f.col(remesher_.kept_nodes()[i]);
    }
  start = std::chrono::steady_clock::now();
  if (cost_.layer_kept) try {
      forward_->update(*next, cost_.layer.flips > 0);
    } catch (const Error&) {
      forward_ = new_forward(*conductor_); // the update may have stopped half-way
      throw;
    }
  else
    forward_ = new_forward(*next);
  conductor_ = std::move(next);
  remeshed_ = true;
  cost_.setup_s = seconds_since(start);
}

bool MovingTorsoForward::move_or_hold(const ConductorMotion& m) {
  try {
    move(m);
    held_in_a_row_ = 0;
    return true;
  } catch (const Error& e) { // move() replaces nothing before it succeeds
    if (++held_in_a_row_ > max_held_frames_)
      throw Error(std::string(e.what()) + " (" + std::to_string(held_in_a_row_) +
                  " frames in a row on the last conductor; forward.max_held_frames = " +
                  std::to_string(max_held_frames_) + ")");
    held_because_ = e.what();
    return false;
  }
}

std::unique_ptr<TorsoForward> MovingTorsoForward::new_forward(const TetMesh& conductor) const {
  return std::make_unique<TorsoForward>(model_, conductor, ep_to_conductor_, config_, ventricles_,
                                        atria_, &body_);
}

void MovingTorsoForward::factorize_if_carried() {
  if (remeshed_ && cost_.layer_kept) forward_ = new_forward(*conductor_);
}

} // namespace beatfield

#include "studies/torso_forward.hpp"

#include "core/error.hpp"
#include "data/model_labels.hpp"
#include "ecg/leads.hpp"
#include "studies/model_cache.hpp"

#include <algorithm>
#include <chrono>
#include <exception>

namespace beatfield {
namespace {

// Orthonormal fibre frame of a conductor cell from the mean of its vertices' fibre and sheet.
Eigen::Matrix3d cell_frame(const TetMesh& m, const Eigen::MatrixXd& fibre,
                           const Eigen::MatrixXd& sheet, int c) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), s = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    f += fibre.col(m.cells(k, c));
    s += sheet.col(m.cells(k, c));
  }
  if (f.norm() < 1e-12)
    throw Error("forward: myocardium cell " + std::to_string(c) + " has no fibre");
  f.normalize();
  s -= s.dot(f) * f;
  if (s.norm() < 1e-12) s = f.unitOrthogonal();
  s.normalize();
  Eigen::Matrix3d q;
  q << f, s, f.cross(s);
  return q;
}

Eigen::Matrix3d tensor(const Eigen::Matrix3d& frame, double along, double across) {
  return frame * Eigen::Vector3d(along, across, across).asDiagonal() * frame.transpose();
}

} // namespace

BidomainConductivity bidomain_from_monodomain(double m_along, double m_across) {
  const double ratio_along = 0.17 / 0.62, ratio_across = 0.019 / 0.24; // sigma_i / sigma_e
  BidomainConductivity b;
  b.intra_along = m_along * (1 + ratio_along);
  b.intra_across = m_across * (1 + ratio_across);
  b.extra_along = b.intra_along / ratio_along;
  b.extra_across = b.intra_across / ratio_across;
  return b;
}

BodySurface body_surface(const data::HeartModel& model, const TetMesh& m,
                         const LabelledFaces& faces) {
  BodySurface b;
  std::vector<int> outer;
  for (int f = 0; f < faces.size(); ++f)
    if (faces.neighbour_label[f] == -1) outer.push_back(f);
  b.surface = make_surface(m, faces, outer, &b.nodes);
  b.outer = ecg::outer_surface(m, faces);
  for (const std::string& name : ecg::kLeadElectrodes) {
    auto e = std::find_if(model.electrodes.begin(), model.electrodes.end(),
                          [&](const data::NamedPoint& p) { return p.name == name; });
    if (e == model.electrodes.end()) throw Error("forward: the model has no electrode " + name);
    b.electrode_nodes.push_back(b.nodes[nearest_point(b.surface.points, e->position_mm)]);
  }
  return b;
}

BodySurface BodySurface::renumbered(const std::vector<int>& new_of_old) const {
  BodySurface b = *this;
  auto map = [&](std::vector<int>& ids) {
    for (int& i : ids) {
      if (new_of_old[i] < 0)
        throw Error("forward: body-surface node " + std::to_string(i) + " has no new number");
      i = new_of_old[i];
    }
  };
  map(b.nodes), map(b.outer.nodes), map(b.electrode_nodes);
  return b;
}

TorsoForward::TorsoForward(const data::HeartModel& model, const Config& config,
                           const BidomainConductivity& ventricles,
                           const std::optional<BidomainConductivity>& atria)
    : TorsoForward(model, model.conductor, model.ep_to_conductor, config, ventricles, atria) {}

TorsoForward::TorsoForward(const data::HeartModel& model, const TetMesh& m,
                           std::vector<int> ep_to_conductor, const Config& config,
                           const BidomainConductivity& ventricles,
                           const std::optional<BidomainConductivity>& atria,
                           const BodySurface* body)
    : conductor_(&m), passive_(label_conductivities(config, 0)), ventricles_(ventricles),
      atria_(atria), pattern_(m.cells, m.num_points()),
      ep_to_conductor_(std::move(ep_to_conductor)) {
  const auto start = std::chrono::steady_clock::now();
  const CellConductivities sigma = conductivities(m);
  body_ = body ? *body : beatfield::body_surface(model, m, extract_labelled_faces(m));
  solver_ = std::make_unique<ecg::ForwardSolver>(
      m, [&sigma](int c) { return sigma.bulk[c]; }, pattern_, body_.outer,
      config.get_int("forward.kept_factor_iterations"));
  source_ = std::make_unique<ecg::VmSource>(
      m, [&sigma](int c) { return sigma.intra[c]; }, pattern_);
  setup_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void TorsoForward::update(const TetMesh& m, bool cells_changed) {
  const auto start = std::chrono::steady_clock::now();
  const CellConductivities sigma = conductivities(m);
  if (cells_changed) pattern_ = SparsityPattern(m.cells, m.num_points());
  solver_->update(
      m, [&sigma](int c) { return sigma.bulk[c]; }, pattern_, cells_changed);
  source_ = std::make_unique<ecg::VmSource>(
      m, [&sigma](int c) { return sigma.intra[c]; }, pattern_);
  conductor_ = &m;
  setup_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TorsoForward::CellConductivities TorsoForward::conductivities(const TetMesh& m) const {
  CellConductivities s{std::vector<Eigen::Matrix3d>(m.num_cells()),
                       std::vector<Eigen::Matrix3d>(m.num_cells())};
  const auto fibre = m.point_data.find("fibre"), sheet = m.point_data.find("sheet");
  const bool has_frame = fibre != m.point_data.end() && sheet != m.point_data.end();
  std::exception_ptr error; // rethrown after the parallel loop
#pragma omp parallel for schedule(static)
  for (int c = 0; c < m.num_cells(); ++c) try {
      const int label = m.labels[c];
      if (data::is_myocardium(label)) {
        if (!has_frame) throw Error("forward: the conductor has no fibre and sheet fields");
        const bool atrial = label == data::kLaMyocardium || label == data::kRaMyocardium;
        const BidomainConductivity& sigma = atrial && atria_ ? *atria_ : ventricles_;
        const Eigen::Matrix3d q = cell_frame(m, fibre->second, sheet->second, c);
        s.intra[c] = tensor(q, sigma.intra_along, sigma.intra_across);
        s.bulk[c] = s.intra[c] + tensor(q, sigma.extra_along, sigma.extra_across);
      } else {
        auto it = passive_.find(label);
        if (it == passive_.end())
          throw Error("forward: no conductivity for conductor label " + std::to_string(label));
        s.intra[c].setZero();
        s.bulk[c] = it->second * Eigen::Matrix3d::Identity();
      }
    } catch (...) {
#pragma omp critical(beatfield_conductivity_error)
      if (!error) error = std::current_exception();
    }
  if (error) std::rethrow_exception(error);
  return s;
}

TorsoForward::Frame TorsoForward::solve(const Eigen::VectorXd& vm_ep) const {
  Eigen::VectorXd vm = Eigen::VectorXd::Zero(conductor_->num_points());
  for (size_t i = 0; i < ep_to_conductor_.size(); ++i)
    vm[ep_to_conductor_[i]] = vm_ep[static_cast<Eigen::Index>(i)];
  const Eigen::VectorXd phi = solver_->currents_mV(source_->currents_A(vm));
  Frame f;
  f.solve_iterations = solver_->last_solve_iterations();
  for (int k = 0; k < 9; ++k) f.electrodes_mV[k] = phi[body_.electrode_nodes[k]];
  const double wct = ecg::wilson_central_terminal(f.electrodes_mV);
  f.bspm_mV.resize(static_cast<Eigen::Index>(body_.nodes.size()));
  for (size_t i = 0; i < body_.nodes.size(); ++i)
    f.bspm_mV[static_cast<Eigen::Index>(i)] = phi[body_.nodes[i]] - wct;
  return f;
}

} // namespace beatfield

#include "core/error.hpp"
#include "mechanics/material.hpp"

#include <cmath>

namespace beatfield {
namespace {

using voigt::Matrix6;
using voigt::Vector6;

// W = mu/2 (I1 - 3).
class NeoHookean final : public HyperelasticLaw {
public:
  explicit NeoHookean(double mu_kPa) : mu_(mu_kPa) {}
  MaterialResponse evaluate(const Eigen::Matrix3d& C, const Eigen::Matrix3d&, bool) const override {
    MaterialResponse r;
    r.energy_kPa = 0.5 * mu_ * (C.trace() - 3.0);
    r.S.head<3>().setConstant(mu_);
    return r;
  }

private:
  double mu_;
};

// Fung-type exponential W = C/2 (exp(Q) - 1), Q = sum_IJ b_IJ E_IJ^2 over the local components of
// E = (C - I)/2. Usyk et al. 2000 (eq. 3) with six coefficients; Guccione et al. 1991 is the
// transversely isotropic case bss = bnn = bsn = bt, bfs = bfn.
class FungExponential final : public HyperelasticLaw {
public:
  FungExponential(double C_kPa, double bff, double bss, double bnn, double bfs, double bfn,
                  double bsn)
      : c_(C_kPa) {
    b_ << bff, bss, bnn, bfs, bsn, bfn; // Voigt order ff, ss, nn, fs, sn, fn
  }
  MaterialResponse evaluate(const Eigen::Matrix3d& C, const Eigen::Matrix3d& R,
                            bool with_tangent) const override {
    const Eigen::Matrix3d E = 0.5 * (R.transpose() * C * R - Eigen::Matrix3d::Identity());
    const Vector6 e = voigt::from_tensor(E);
    // Shear components appear twice in the sum over IJ.
    Vector6 mult;
    mult << 1, 1, 1, 2, 2, 2;
    const double Q = (mult.cwiseProduct(b_).cwiseProduct(e.cwiseProduct(e))).sum();
    const double eQ = std::exp(Q);
    // dQ/dE_IJ (tensor component) = 2 b_IJ E_IJ, so S_IJ = C exp(Q) b_IJ E_IJ.
    const Vector6 s = c_ * eQ * b_.cwiseProduct(e);
    MaterialResponse r;
    r.energy_kPa = 0.5 * c_ * (eQ - 1.0);
    const Matrix6 T = voigt::rotation(R);
    r.S = T * s;
    if (!with_tangent) return r;
    // dS_IJ/dE_KL: C exp(Q) (b_IJ d_(IJ)(KL) + 2 b_IJ E_IJ b_KL E_KL); with engineering shears a
    // unit dE_eng in a shear slot is a 1/2 change of the tensor component.
    Matrix6 D = 2.0 * s * s.transpose() / (c_ * eQ);
    for (int a = 0; a < 6; ++a) D(a, a) += c_ * eQ * b_[a] * (a < 3 ? 1.0 : 0.5);
    r.D = T * D * T.transpose();
    return r;
  }

private:
  double c_;
  Vector6 b_;
};

// Holzapfel & Ogden 2009 (eq. 5.38): isotropic exponential plus fibre and sheet terms (active in
// extension only, I4 > 1) and the fibre-sheet coupling.
class HolzapfelOgden final : public HyperelasticLaw {
public:
  HolzapfelOgden(double a, double b, double af, double bf, double as, double bs, double afs,
                 double bfs)
      : a_(a), b_(b), af_(af), bf_(bf), as_(as), bs_(bs), afs_(afs), bfs_(bfs) {}
  MaterialResponse evaluate(const Eigen::Matrix3d& C, const Eigen::Matrix3d& R,
                            bool with_tangent) const override {
    const Eigen::Vector3d f = R.col(0), s = R.col(1);
    MaterialResponse r;
    // Each term is psi(I) with dI/dC = G, adding S += 2 psi' G and D += 4 psi'' G G^T.
    auto add = [&r, with_tangent](double psi, double dpsi, double d2psi, const Vector6& G) {
      r.energy_kPa += psi;
      r.S += 2.0 * dpsi * G;
      if (with_tangent) r.D += 4.0 * d2psi * G * G.transpose();
    };
    const double I1 = C.trace();
    Vector6 G1 = Vector6::Zero();
    G1.head<3>().setOnes();
    const double e1 = std::exp(b_ * (I1 - 3.0));
    add(a_ / (2 * b_) * (e1 - 1.0), 0.5 * a_ * e1, 0.5 * a_ * b_ * e1, G1);
    auto fibre_term = [&](double ai, double bi, const Eigen::Vector3d& v) {
      const double I4 = v.dot(C * v);
      if (I4 <= 1.0) return;
      const double x = I4 - 1.0, ex = std::exp(bi * x * x);
      add(ai / (2 * bi) * (ex - 1.0), ai * x * ex, ai * ex * (1.0 + 2.0 * bi * x * x),
          voigt::from_tensor(v * v.transpose()));
    };
    fibre_term(af_, bf_, f);
    fibre_term(as_, bs_, s);
    const double I8 = f.dot(C * s), e8 = std::exp(bfs_ * I8 * I8);
    add(afs_ / (2 * bfs_) * (e8 - 1.0), afs_ * I8 * e8, afs_ * e8 * (1.0 + 2.0 * bfs_ * I8 * I8),
        voigt::from_tensor(0.5 * (f * s.transpose() + s * f.transpose())));
    return r;
  }

private:
  double a_, b_, af_, bf_, as_, bs_, afs_, bfs_;
};

} // namespace

std::vector<std::string> law_names() {
  return {"neo-hookean", "guccione", "usyk", "holzapfel-ogden"};
}

std::map<std::string, double> default_law_parameters(const std::string& law) {
  if (law == "neo-hookean") return {{"mu_kPa", 10.0}};
  // Guccione et al. 1991 canine fit.
  if (law == "guccione") return {{"C_kPa", 0.876}, {"bf", 18.48}, {"bt", 3.58}, {"bfs", 1.627}};
  // Gurev et al. 2015, as used by Moss et al. 2021.
  if (law == "usyk")
    return {{"C_kPa", 0.88}, {"bff", 8}, {"bss", 6}, {"bnn", 3},
            {"bfs", 12},     {"bfn", 3}, {"bsn", 3}};
  // Holzapfel & Ogden 2009, Table 1.
  if (law == "holzapfel-ogden")
    return {{"a_kPa", 0.059},  {"b", 8.023},   {"af_kPa", 18.472}, {"bf", 16.026},
            {"as_kPa", 2.481}, {"bs", 11.120}, {"afs_kPa", 0.216}, {"bfs", 11.436}};
  std::string known;
  for (const auto& n : law_names()) known += " " + n;
  throw Error("unknown material law '" + law + "' (known:" + known + ")");
}

std::unique_ptr<HyperelasticLaw> make_law(const std::string& law,
                                          const std::map<std::string, double>& parameters,
                                          const std::string& where) {
  auto p = default_law_parameters(law);
  for (const auto& [name, value] : parameters) {
    if (!p.count(name)) {
      std::string known;
      for (const auto& [n, v] : p) known += " " + n;
      throw Error(where + ": material '" + law + "' has no parameter '" + name +
                  "' (known:" + known + ")");
    }
    p[name] = value;
  }
  if (law == "neo-hookean") return std::make_unique<NeoHookean>(p["mu_kPa"]);
  if (law == "guccione")
    return std::make_unique<FungExponential>(p["C_kPa"], p["bf"], p["bt"], p["bt"], p["bfs"],
                                             p["bfs"], p["bt"]);
  if (law == "usyk")
    return std::make_unique<FungExponential>(p["C_kPa"], p["bff"], p["bss"], p["bnn"], p["bfs"],
                                             p["bfn"], p["bsn"]);
  return std::make_unique<HolzapfelOgden>(p["a_kPa"], p["b"], p["af_kPa"], p["bf"], p["as_kPa"],
                                          p["bs"], p["afs_kPa"], p["bfs"]);
}

} // namespace beatfield

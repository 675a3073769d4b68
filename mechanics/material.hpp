#pragma once
#include "mechanics/voigt.hpp"

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace beatfield {

// Strain energy (kPa), second Piola-Kirchhoff stress S = 2 dW/dC (kPa, stress-like Voigt) and
// material tangent D = 4 d2W/dC2 = dS/dE (kPa; left zero when not asked for).
struct MaterialResponse {
  double energy_kPa = 0;
  voigt::Vector6 S = voigt::Vector6::Zero();
  voigt::Matrix6 D = voigt::Matrix6::Zero();
};

// A hyperelastic law W(C) in the local frame R = [f s n] (fibre, sheet, sheet-normal as columns).
class HyperelasticLaw {
public:
  virtual ~HyperelasticLaw() = default;
  // Without the tangent (a residual only) D is skipped, most of the law's arithmetic.
  virtual MaterialResponse evaluate(const Eigen::Matrix3d& C, const Eigen::Matrix3d& frame,
                                    bool with_tangent) const = 0;
};

// The isochoric part W(J^(-2/3) C) of a law, with S and D from the projections of Holzapfel,
// Nonlinear Solid Mechanics (2000), eqs. 6.89 and 6.168. The volumetric part is the solver's
// (a pressure field, see solid_solver.hpp).
MaterialResponse isochoric_response(const HyperelasticLaw& law, const Eigen::Matrix3d& C,
                                    const Eigen::Matrix3d& frame, bool with_tangent = true);

// A law by name with its parameters (unknown names or parameters are errors naming `where`):
//   neo-hookean: mu_kPa
//   guccione (Guccione et al. 1991): C_kPa, bf, bt, bfs
//   usyk (Usyk et al. 2000, Gurev et al. 2015 parameters): C_kPa, bff, bss, bnn, bfs, bfn, bsn
//   holzapfel-ogden (Holzapfel & Ogden 2009): a_kPa, b, af_kPa, bf, as_kPa, bs, afs_kPa, bfs
// Missing parameters take the defaults of default_law_parameters(law).
std::unique_ptr<HyperelasticLaw> make_law(const std::string& law,
                                          const std::map<std::string, double>& parameters,
                                          const std::string& where);
std::map<std::string, double> default_law_parameters(const std::string& law);
std::vector<std::string> law_names();

} // namespace beatfield

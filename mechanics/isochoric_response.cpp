#include "mechanics/material.hpp"

#include <Eigen/LU>
#include <cmath>

namespace beatfield {

MaterialResponse isochoric_response(const HyperelasticLaw& law, const Eigen::Matrix3d& C,
                                    const Eigen::Matrix3d& frame, bool with_tangent) {
  using namespace voigt;
  const double J23 = std::cbrt(C.determinant()); // J^(2/3)
  const MaterialResponse bar = law.evaluate(C / J23, frame, with_tangent);
  const Eigen::Matrix3d Cinv_t = C.inverse();
  const Vector6 Cv = from_tensor(C), Ci = from_tensor(Cinv_t);
  // Projection P = I - C^-1 (x) C / 3 acting on stress-like vectors: P : A = A - (A:C) C^-1 / 3.
  MaterialResponse r;
  r.energy_kPa = bar.energy_kPa;
  const double trace = double_dot(bar.S, Cv) / J23; // J^(-2/3) Sbar : C
  r.S = bar.S / J23 - trace / 3.0 * Ci;             // J^(-2/3) P : Sbar
  if (!with_tangent) return r;
  Vector6 w;
  w << 1, 1, 1, 2, 2, 2;
  const Matrix6 P = Matrix6::Identity() - Ci * Cv.cwiseProduct(w).transpose() / 3.0;
  const Matrix6 Ptilde = symmetric_product(Cinv_t) - Ci * Ci.transpose() / 3.0;
  r.D = P * (bar.D / (J23 * J23)) * P.transpose() + 2.0 / 3.0 * trace * Ptilde -
        2.0 / 3.0 * (Ci * r.S.transpose() + r.S * Ci.transpose());
  return r;
}

} // namespace beatfield

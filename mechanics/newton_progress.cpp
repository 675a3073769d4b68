#include "mechanics/newton_progress.hpp"

#include <algorithm>

namespace beatfield {

std::string NewtonProgress::update(int it, double residual) {
  // The start may be lower than the first step: a coupled step starts at the last equilibrium
  // and its first pressure step loads it.
  if (it < 1) return {};
  if (residual < 0.5 * mark_) mark_ = residual, mark_iteration_ = it;
  diverging_ = residual > divergence_factor_ * lowest_ ? diverging_ + 1 : 0;
  lowest_ = std::min(lowest_, residual);
  if (it - mark_iteration_ >= max_stalled_)
    return "Newton stalled: " + std::to_string(it - mark_iteration_) +
           " iterations without halving the residual from " + std::to_string(mark_) +
           " times the tolerance";
  if (diverging_ >= max_diverging_)
    return "Newton diverging: " + std::to_string(diverging_) + " iterations above " +
           std::to_string(divergence_factor_) + " times the lowest residual, " +
           std::to_string(lowest_) + " times the tolerance";
  return {};
}

} // namespace beatfield

#pragma once
#include <string>

namespace beatfield {

// When a Newton solve should give up, from its residuals alone (scaled so that 1 is converged):
// stalled when `max_stalled` iterations do not halve the residual from its last mark (cycling
// near a nearly singular tangent), diverging when it stays above `divergence_factor` times the
// lowest residual since the first step for `max_diverging` iterations in a row (a load increment
// too large: on the coarse heart such attempts grew a hundredfold and never came back).
class NewtonProgress {
public:
  NewtonProgress(int max_stalled, double divergence_factor, int max_diverging)
      : max_stalled_(max_stalled), divergence_factor_(divergence_factor),
        max_diverging_(max_diverging) {}
  // The residual of iteration `it` (0: the start): empty to go on, else why to stop.
  std::string update(int it, double residual);

private:
  int max_stalled_;
  double divergence_factor_;
  int max_diverging_;
  double mark_ = 1e300, lowest_ = 1e300;
  int mark_iteration_ = 1, diverging_ = 0;
};

} // namespace beatfield

#pragma once
// The seeded states the dynamics benchmarks share (model_bench, mujoco_bench), so that the two
// programs time the same calls: q uniform in each joint's limits, q̇ in ±1.5 rad/s, τ in ±5 N·m.
#include <Eigen/Core>
#include <random>
#include <vector>

#include "model/chain.h"

namespace ecpd::bench {

struct RandomStates {
  std::vector<Eigen::VectorXd> qs, qds, taus;
};

inline RandomStates randomStates(const model::Chain& chain, int count, unsigned seed = 1) {
  std::mt19937 rng(seed);
  RandomStates out;
  const int n = chain.dof();
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd q(n), qd(n), tau(n);
    for (int i = 0; i < n; ++i) {
      const auto& lim = chain.joints[i].limits;
      q[i] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
      qd[i] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
      tau[i] = std::uniform_real_distribution<double>(-5, 5)(rng);
    }
    out.qs.push_back(q);
    out.qds.push_back(qd);
    out.taus.push_back(tau);
  }
  return out;
}

}  // namespace ecpd::bench

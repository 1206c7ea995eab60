#pragma once
// The seeded states the dynamics benchmarks share (model_bench, mujoco_bench), so that the two
// programs time the same calls: q uniform in each joint's limits, q̇ in ±1.5 rad/s, τ in ±5 N·m;
// and the loop that times a call at each of them in turn.
#include <benchmark/benchmark.h>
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

// One call of body(i) per benchmark iteration, i running through the count states in turn (0, 1,
// …, count − 1, 0, …): every call meets a new state, so no cache of the last one helps.
template <class Body>
void atEachStateInTurn(benchmark::State& st, int count, const Body& body) {
  int i = 0;
  for (auto _ : st) {
    body(i);
    i = (i + 1) % count;
  }
}

}  // namespace ecpd::bench

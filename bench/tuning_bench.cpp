// Tuning costs on the bundled example (scenarios/tune-thesis.yaml): one training evaluation
// (a simulation and its measures), a gradient batch of 2n + 1 points run on 1 and on 2
// threads (their ratio is the parallel speed-up), and — printed before the benchmarks — the
// central-difference derivative of the energy constraint against β for a range of steps, which
// is the measurement behind the step rule (TunerOptions::function_relative_error).
// Run: build/bench/tuning_bench [--no-step-study] [Google Benchmark's options]
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include "common/paths.h"
#include "tuning/black_box_tuner.h"
#include "tuning/scenario_problem.h"
#include "tuning/tuning_spec.h"

namespace {

using namespace ecpd;

const tuning::TuningSpec& spec() {
  static const tuning::TuningSpec s =
      tuning::loadTuningSpec(bundledFile("scenarios/tune-thesis.yaml"));
  return s;
}

double smoothPeak(const std::vector<double>& x) {
  const auto sc = tuning::withParameters(spec().training[0], spec(), x);
  // As the tuner runs it (tuning/scenario_problem.cpp): no budget, no located crossings.
  return tuning::measuresOf(sc, simulation::runScenario(sc, {}, false, false),
                            spec().smooth_max_sharpness)[tuning::kSmoothPeakEnergy];
}

void stepStudy() {
  const std::vector<double> x0 = tuning::startOf(spec());  // alpha, beta, kd_max
  fmt::print("d(smooth peak L of train-30N)/d(beta) at the start point, central differences:\n");
  fmt::print("  relative step   derivative (J/J)\n");
  for (double rel : {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
    std::vector<double> plus = x0, minus = x0;
    const double h = rel * x0[1];
    plus[1] += h;
    minus[1] -= h;
    fmt::print("  {:<13.0e} {:+.8e}\n", rel, (smoothPeak(plus) - smoothPeak(minus)) / (2 * h));
  }
  const tuning::Parameter beta{"beta", 0.05, 0.76, x0[1], 0.6};
  fmt::print("  the tuner's step (cbrt(3 rtol) * max(|x|, scale), rtol 1e-8): {:.3e} relative\n\n",
             tuning::centralDifferenceStep(beta, x0[1], 1e-8) / x0[1]);
}

void OneTrainingEvaluation(benchmark::State& st) {
  const std::vector<double> x0 = tuning::startOf(spec());
  for (auto _ : st) benchmark::DoNotOptimize(smoothPeak(x0));
}
BENCHMARK(OneTrainingEvaluation)->Unit(benchmark::kMillisecond)->Iterations(3);

// The gradient batch of one Ipopt iteration: 2n + 1 points × the training cases.
void GradientBatch(benchmark::State& st) {
  const unsigned threads = static_cast<unsigned>(st.range(0));
  const std::vector<double> x0 = tuning::startOf(spec());
  std::vector<std::pair<std::vector<double>, std::size_t>> jobs;
  for (int i = -1; i < static_cast<int>(x0.size()); ++i)
    for (double sign : {-1.0, 1.0}) {
      if (i < 0 && sign > 0) continue;
      std::vector<double> x = x0;
      if (i >= 0) x[i] *= 1 + sign * 0.01;
      for (std::size_t k = 0; k < spec().training.size(); ++k) jobs.emplace_back(x, k);
    }
  for (auto _ : st) {
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t j = next++; j < jobs.size(); j = next++) {
        const auto sc =
            tuning::withParameters(spec().training[jobs[j].second], spec(), jobs[j].first);
        benchmark::DoNotOptimize(simulation::runScenario(sc, {}, false, false));
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  st.counters["simulations"] = static_cast<double>(jobs.size());
}
BENCHMARK(GradientBatch)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  // --no-step-study: the benchmarks only (e.g. one evaluation under valgrind --tool=callgrind).
  bool step_study = true;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--no-step-study") {
      step_study = false;
      for (int k = i; k + 1 < argc; ++k) argv[k] = argv[k + 1];
      --argc;
      break;
    }
  if (step_study) stepStudy();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}

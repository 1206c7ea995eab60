// The thesis's adaptive 30 N scenario (8 s simulated, 1 kHz control) for each integrator:
// wall time, steps, right-hand-side evaluations (per tick), and the largest joint error against
// a tight-tolerance reference run of the same configuration. Also the continuous-time law, and
// one controller tick, and the power budget's cost. Figures go in the issue notes; nothing is
// asserted.
// Run: build/bench/closed_loop_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>

#include "common/paths.h"
#include "controller/controller.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"

namespace {

using namespace ecpd;

const char* kMethods[] = {"cvode-bdf",   "cvode-adams",    "arkode-erk",
                          "simbody-rkm", "simbody-cpodes", "rk4"};

simulation::Scenario scenario(const std::vector<std::string>& extra) {
  return simulation::loadScenario(bundledFile("scenarios/sim-adaptive-30N.yaml"), extra);
}

const simulation::RunResult& reference(bool continuous) {
  static std::map<bool, simulation::RunResult> cache;
  auto it = cache.find(continuous);
  if (it == cache.end()) {
    std::vector<std::string> o{"integrator.method=arkode-erk", "integrator.rtol=1e-12",
                               "integrator.atol=1e-14"};
    if (continuous) o.push_back("controller.rate_hz=0");
    it = cache.emplace(continuous, simulation::runScenario(scenario(o))).first;
  }
  return it->second;
}

void closedLoop(benchmark::State& st, const char* method, bool continuous, bool budget = false) {
  std::vector<std::string> o{std::string("integrator.method=") + method};
  if (continuous) o.push_back("controller.rate_hz=0");
  const simulation::Scenario sc = scenario(o);
  simulation::RunResult run;
  for (auto _ : st) run = simulation::runScenario(sc, {}, budget);
  const auto& ref = reference(continuous);
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(run.trace.size(), ref.trace.size()); ++i)
    worst = std::max(worst, (run.trace[i].q - ref.trace[i].q).cwiseAbs().maxCoeff());
  const double ticks = static_cast<double>(run.trace.size() - 1);
  st.counters["steps"] = static_cast<double>(run.summary.integrator.steps);
  st.counters["rhs"] = static_cast<double>(run.summary.integrator.rhs_evaluations);
  st.counters["rhs_per_tick"] = run.summary.integrator.rhs_evaluations / ticks;
  st.counters["max_err_rad"] = worst;
  st.counters["failed"] = run.summary.failure.empty() ? 0 : 1;
}

void registerAll() {
  for (const char* m : kMethods) {
    benchmark::RegisterBenchmark((std::string("Sampled1kHz/") + m).c_str(),
                                 [m](benchmark::State& st) { closedLoop(st, m, false); })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    if (std::string(m) != "rk4")
      benchmark::RegisterBenchmark((std::string("ContinuousLaw/") + m).c_str(),
                                   [m](benchmark::State& st) { closedLoop(st, m, true); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  }
  // The motion alone (above) against the motion with the power budget's quadratures (what
  // `ecpd verify` integrates): their ratio is the budget's cost, with each kind's default method.
  for (const bool continuous : {false, true})
    benchmark::RegisterBenchmark(
        continuous ? "ContinuousLawWithBudget/cvode-bdf" : "Sampled1kHzWithBudget/arkode-erk",
        [continuous](benchmark::State& st) {
          closedLoop(st, continuous ? "cvode-bdf" : "arkode-erk", continuous, true);
        })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
}

// Convergence: every method at three tolerances against a tight reference (arkode-erk at rtol
// 1e-12, atol 1e-14) on scenarios that are not chaotic — the sampled PD law with a small push,
// and the continuous-time law — over their first 3 s. The chaotic as-written adaptive runs are
// compared by their peak energies (Sampled1kHz/* above; ARCHITECTURE.md "Performance").
void convergence(benchmark::State& st, const std::string& file, const char* method, double rtol) {
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);  // std::to_string would print 1e-12 as 0.000000
    return std::string(text);
  };
  const auto load = [&](const std::string& m, double r, double a) {
    return simulation::loadScenario(
        bundledFile(file), {"duration=3.0", "integrator.method=" + m,
                            "integrator.rtol=" + number(r), "integrator.atol=" + number(a)});
  };
  static std::map<std::string, simulation::RunResult> references;
  auto ref = references.find(file);
  if (ref == references.end())
    ref = references
              .emplace(file, simulation::runScenario(load("arkode-erk", 1e-12, 1e-14), {}, false))
              .first;
  const simulation::Scenario sc = load(method, rtol, rtol * 1e-2);
  simulation::RunResult run;
  for (auto _ : st) run = simulation::runScenario(sc, {}, false);
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(run.trace.size(), ref->second.trace.size()); ++i)
    worst = std::max(worst, (run.trace[i].q - ref->second.trace[i].q).cwiseAbs().maxCoeff());
  st.counters["max_err_rad"] = worst;
  st.counters["rhs_per_tick"] =
      run.summary.integrator.rhs_evaluations / static_cast<double>(run.trace.size() - 1);
  st.counters["failed"] = run.summary.failure.empty() ? 0 : 1;
}

void registerConvergence() {
  for (const std::string file :
       {"scenarios/sim-pd-15N.yaml", "scenarios/ideal-elbow-adaptive-15N.yaml"}) {
    const bool sampled = file.find("sim-") != std::string::npos;
    for (const char* m : kMethods) {
      if (!sampled && std::string(m) == "rk4") continue;  // rk4 steps at the control rate
      for (const double rtol : {1e-6, 1e-8, 1e-10}) {
        if (std::string(m) == "rk4" && rtol != 1e-8) continue;  // no tolerance to vary
        const std::string name = "Convergence/" + file.substr(file.find('/') + 1) + "/" + m +
                                 "/rtol:" +
                                 (rtol == 1e-6   ? "1e-6"
                                  : rtol == 1e-8 ? "1e-8"
                                                 : "1e-10");
        benchmark::RegisterBenchmark(
            name.c_str(), [file, m, rtol](benchmark::State& st) { convergence(st, file, m, rtol); })
            ->Iterations(1)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
    }
  }
}

// The hardware-like runs with the URDF friction (stiff: its smoothed Coulomb term), as written
// (with the power budget, as `ecpd verify` runs them) with cvode-bdf — which takes the closed
// loop's analytic Jacobian of the friction and stops there — and with arkode-erk. The chaotic
// dead-band motion is compared by its peak energy, not tick by tick.
void friction(benchmark::State& st, const std::string& file, const char* method) {
  const simulation::Scenario sc = simulation::loadScenario(
      bundledFile("scenarios/" + file + ".yaml"), {std::string("integrator.method=") + method});
  simulation::RunResult run;
  for (auto _ : st) run = simulation::runScenario(sc);
  st.counters["steps"] = static_cast<double>(run.summary.integrator.steps);
  st.counters["rhs"] = static_cast<double>(run.summary.integrator.rhs_evaluations);
  st.counters["peak_L_J"] = run.summary.peak_energy_J;
  st.counters["failed"] = run.summary.failure.empty() ? 0 : 1;
}

void registerFriction() {
  for (const std::string file : {"hw-pd-gradual", "hw-adaptive-gradual", "hw-adaptive-sudden"})
    for (const char* m : {"cvode-bdf", "arkode-erk"})
      benchmark::RegisterBenchmark(("Friction/" + file + "/" + m).c_str(),
                                   [file, m](benchmark::State& st) { friction(st, file, m); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MeasureProcessCPUTime();
}

// One sampled controller tick on TALOS: energies, gains, enforcement, torque.
void BM_ControllerTick(benchmark::State& st) {
  const model::RobotModel model(model::loadUrdfChain(bundledFile(kBundledUrdf), {}));
  model::RobotWorkspace robot(model);
  controller::ControllerConfig c;
  c.law.kp0 = Eigen::VectorXd::Constant(7, 10);
  c.law.kd0 = Eigen::VectorXd::Constant(7, 6);
  c.law.kd_max = Eigen::VectorXd::Constant(7, 20);
  c.law.energy_limit = 0.8;
  c.law.alpha = 10;
  c.law.beta = 0.6;
  c.stability = static_cast<controller::Stability>(st.range(0));
  controller::Controller ctl(c, robot);
  Eigen::VectorXd q(7), qd(7), q_ref(7);
  q << 0.1, -0.9, 0.1, -0.3, 0.2, 0.1, 0.0;
  qd << 0.3, 0.5, -0.2, 0.1, 0.2, -0.1, 0.05;
  q_ref << 0, -1, 0, 0, 0, 0, 0;
  ctl.reset(q, q_ref);
  int i = 0;
  for (auto _ : st) {
    q[0] = 0.1 + 1e-6 * (i++ % 100);  // a new state every tick
    benchmark::DoNotOptimize(ctl.tick(q, qd, q_ref));
  }
  st.SetLabel(st.range(0) == 0 ? "thesis" : st.range(0) == 1 ? "ros" : "none");
}
BENCHMARK(BM_ControllerTick)->Arg(0)->Arg(1)->Arg(2);

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  registerConvergence();
  registerFriction();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

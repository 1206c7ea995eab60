#pragma once
// `ecpd falsify`: the sampled runs over the class (the coverage statement), then local
// derivative-free searches (NLopt) from the best samples for the smallest robustness.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "falsification/distributed.h"
#include "falsification/falsify_spec.h"
#include "falsification/run_store.h"
#include "simulation/closed_loop.h"

namespace ecpd::falsification {

struct FalsifyOptions {
  std::string out = "out/falsify";
  bool resume = false;
  bool quiet = false;
  unsigned threads = 0;  // 0 = one per core
};

// The robustness of a run (J, > 0 met, < 0 violated): the smallest over the requirements.
// energy: L_lim − max_t L.
double robustness(const FalsifySpec& spec, const simulation::Scenario& scenario,
                  const simulation::RunResult& run);

// One member run: built from u, simulated (power budget integrated, as `ecpd simulate` runs it,
// so the written scenario file reproduces it bit for bit), its robustness. A failure of the
// integrator, or a member the scenario validation refuses, is recorded as status "failed".
RunRecord evaluateMember(const FalsifySpec& spec, const std::vector<double>& u, std::size_t id,
                         const std::string& phase);

// The name of run `id`'s scenario ("<spec name>-run-0007", the spec's name reduced to letters,
// digits, - and _).
std::string runName(const FalsifySpec& spec, std::size_t id);
// The spec's name reduced so (at most 64 characters; "falsify" when nothing is left).
std::string safeName(const FalsifySpec& spec);

struct SearchStart {
  std::size_t from_id = 0;   // the sampled run it starts from
  std::size_t first_id = 0;  // ids first_id .. first_id + budget − 1 are its evaluations
  std::size_t budget = 0;
  std::size_t evaluations = 0;  // done (NLopt may stop before the budget)
  double best_robustness = 0.0;
  std::size_t best_id = 0;  // the evaluation (or from_id) with best_robustness
};

struct FalsifyOutcome {
  std::vector<RunRecord> samples;  // ids 0 .. runs − 1
  std::vector<RunRecord> search;   // the search's evaluations, by id
  std::vector<SearchStart> starts;
  std::size_t violations = 0, failed = 0;             // among the samples
  std::optional<double> violation_probability_upper;  // none when every sample failed
  std::optional<RunRecord> worst;  // the smallest robustness over samples and search
  std::size_t resumed = 0;         // rows found in runs.sqlite on --resume, not run again
  std::size_t ranks = 1;
  unsigned threads = 1;
  double wall_s = 0.0;
};

// Runs (or, with options.resume, completes) the campaign; each finished run goes into
// DIR/runs.sqlite as it completes, and the outcome is read back from it, so that the same spec
// and seed give the same outcome whatever the threads, ranks or interruptions.
FalsifyOutcome runFalsification(const FalsifySpec& spec, const FalsifyOptions& options,
                                const Distributed& world);

}  // namespace ecpd::falsification

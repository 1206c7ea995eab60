#include "falsification/falsify.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <nlopt.hpp>
#include <thread>

#include "common/errors.h"
#include "common/parallel.h"
#include "common/progress.h"
#include "falsification/design.h"
#include "simulation/closed_loop.h"
#include "verification/properties.h"

namespace ecpd::falsification {
namespace {

// What the search minimises for a run that failed: far above any robustness a run can have
// (|ρ| is a few joules), so a local method steps away from it.
constexpr double kFailedPenalty = 1e3;

nlopt::algorithm algorithmOf(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  return nlopt::LN_COBYLA;
}

// Runs every rank's share of `job`, then lets all ranks know whether one failed: a failure on
// any rank stops all of them (none waits at a barrier for a rank that threw).
template <class Job>
void together(const Distributed& world, Job job) {
  std::exception_ptr error;
  try {
    job();
  } catch (...) {
    error = std::current_exception();
  }
  if (world.any(static_cast<bool>(error))) {
    if (error) std::rethrow_exception(error);
    throw NumericalError("another process of the falsification failed (see its message)");
  }
}

bool better(const RunRecord& a, const RunRecord& b) {  // a is worse for the requirement than b
  return a.robustness < b.robustness || (a.robustness == b.robustness && a.id < b.id);
}

struct StartContext {
  const FalsifySpec* spec;
  const std::map<std::size_t, RunRecord>* cache;
  RunStore* store;
  Progress* progress;
  std::vector<double> u;          // the start's coordinates; the searched ones are overwritten
  std::vector<std::size_t> free;  // the coordinates the search moves (the continuous ones)
  SearchStart* start;
  const RunRecord* start_record;  // the sampled run the search starts from
};

double objective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto& c = *static_cast<StartContext*>(data);
  SearchStart& s = *c.start;
  if (s.evaluations >= s.budget) return kFailedPenalty;  // never: NLopt keeps to maxeval
  for (unsigned k = 0; k < n; ++k) c.u[c.free[k]] = std::clamp(x[k], 0.0, 1.0);
  const std::size_t id = s.first_id + s.evaluations++;
  RunRecord rec;
  if (const auto it = c.cache->find(id); it != c.cache->end()) {
    rec = it->second;
    if (rec.u != c.u)
      throw NumericalError(
          fmt::format("runs.sqlite: search run {} was drawn at another point than this search "
                      "reaches now; run without --resume",
                      id));
  } else if (c.u == c.start_record->u) {  // NLopt's first point is the start: its run is known
    rec = *c.start_record;
    rec.id = id;
    rec.phase = "search";
    c.store->insert(rec, memberAt(*c.spec, rec.u));
  } else {
    rec = evaluateMember(*c.spec, c.u, id, "search");
    c.store->insert(rec, memberAt(*c.spec, rec.u));
    c.progress->finished(
        fmt::format("search run {}: {}", id,
                    rec.status == "ok" ? fmt::format("rho {:.4f} J", rec.robustness) : "failed"));
  }
  if (rec.status != "ok") return kFailedPenalty;
  if (rec.robustness < s.best_robustness) {
    s.best_robustness = rec.robustness;
    s.best_id = id;
  }
  return rec.robustness;
}

}  // namespace

double robustness(const FalsifySpec& spec, const simulation::Scenario& scenario,
                  const simulation::RunResult& run) {
  double rho = INFINITY;
  for (const auto& r : spec.requirements)
    if (r == "energy")
      rho = std::min(rho, scenario.controller.law.energy_limit - run.summary.peak_energy_J);
    else if (r == "contact_energy")  // 1 − the largest ½ μ v² / L_max over ticks and contacts
      rho = std::min(rho, 1.0 - verification::contactEnergy(scenario, run).value);
  return rho;
}

std::string safeName(const FalsifySpec& spec) {
  std::string name;
  for (char c : spec.name.substr(0, 64))
    name += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return name.empty() ? "falsify" : name;
}

std::string runName(const FalsifySpec& spec, std::size_t id) {
  return fmt::format("{}-run-{:04d}", safeName(spec), id);
}

RunRecord evaluateMember(const FalsifySpec& spec, const std::vector<double>& u, std::size_t id,
                         const std::string& phase) {
  RunRecord rec;
  rec.id = id;
  rec.phase = phase;
  rec.u = u;
  try {
    const DrawnScenario drawn = buildScenario(spec, memberAt(spec, u), runName(spec, id));
    const simulation::RunResult run = simulation::runScenario(drawn.scenario);
    rec.peak_energy_J = run.summary.peak_energy_J;
    if (!run.summary.failure.empty()) {
      rec.status = "failed";
      rec.failure = run.summary.failure;
    } else {
      rec.status = "ok";
      rec.robustness = robustness(spec, drawn.scenario, run);
    }
  } catch (const ResourceError&) {  // a full disk is not this member's failure: the search stops
    throw;
  } catch (const std::exception& e) {  // a member the scenario's validation or the model refuses
    rec.status = "failed";
    rec.failure = e.what();
  }
  return rec;
}

FalsifyOutcome runFalsification(const FalsifySpec& spec, const FalsifyOptions& options,
                                const Distributed& world) {
  const auto t0 = std::chrono::steady_clock::now();
  FalsifyOutcome out;
  out.ranks = static_cast<std::size_t>(world.size());
  out.threads =
      options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  const std::string db = options.out + "/runs.sqlite";
  const std::size_t rank = static_cast<std::size_t>(world.rank()), ranks = out.ranks;

  // Rank 0 creates (or checks) the database; the others open it after.
  std::unique_ptr<RunStore> store;
  together(world, [&] {
    if (rank == 0) store = std::make_unique<RunStore>(db, spec, !options.resume);
  });
  together(world, [&] {
    if (rank != 0) store = std::make_unique<RunStore>(db, spec, false);
  });
  const std::map<std::size_t, RunRecord> before = store->finished();
  out.resumed = before.size();

  // --- sampling: this rank's share, the runs not finished before ---
  const auto points = designPoints(spec.design, spec.runs, spec.drawnDims().size(), spec.seed);
  std::vector<std::size_t> todo;
  for (std::size_t i = rank; i < spec.runs; i += ranks)
    if (!before.count(i)) todo.push_back(i);
  Progress progress("falsify " + spec.name, todo.size() + (spec.evaluations + ranks - 1) / ranks,
                    options.quiet || rank != 0);
  together(world, [&] {
    parallelFor(todo.size(), options.threads, [&](std::size_t k) {
      const RunRecord rec = evaluateMember(spec, points[todo[k]], todo[k], "sampling");
      store->insert(rec, memberAt(spec, rec.u));
      progress.finished(fmt::format("run {}: {}", rec.id,
                                    rec.status == "ok" ? fmt::format("rho {:.4f} J", rec.robustness)
                                                       : "failed: " + rec.failure));
    });
  });
  std::map<std::size_t, RunRecord> rows = store->finished();
  for (std::size_t i = 0; i < spec.runs; ++i) {
    if (!rows.count(i))
      throw NumericalError(fmt::format("{}: sampled run {} is missing after the sampling", db, i));
    out.samples.push_back(rows.at(i));
  }

  // --- search: local searches from the best samples over the continuous coordinates ---
  std::vector<std::size_t> free;
  const auto drawn = spec.drawnDims();
  for (std::size_t k = 0; k < drawn.size(); ++k)
    if (!spec.dims[drawn[k]].categorical()) free.push_back(k);
  std::vector<const RunRecord*> ok;
  for (const auto& r : out.samples)
    if (r.status == "ok") ok.push_back(&r);
  std::sort(ok.begin(), ok.end(),
            [](const RunRecord* a, const RunRecord* b) { return better(*a, *b); });
  const std::size_t n_starts = free.empty() || spec.evaluations == 0
                                   ? 0
                                   : std::min({spec.starts, ok.size(), spec.evaluations});
  std::size_t next_id = spec.runs;
  for (std::size_t s = 0; s < n_starts; ++s) {
    SearchStart st;
    st.from_id = ok[s]->id;
    st.budget = spec.evaluations / n_starts + (s < spec.evaluations % n_starts ? 1 : 0);
    st.first_id = next_id;
    next_id += st.budget;
    st.best_robustness = ok[s]->robustness;
    st.best_id = ok[s]->id;
    out.starts.push_back(st);
  }
  std::vector<std::size_t> mine;
  for (std::size_t s = rank; s < n_starts; s += ranks) mine.push_back(s);
  nlopt::srand(spec.seed);
  together(world, [&] {
    parallelFor(mine.size(), options.threads, [&](std::size_t k) {
      SearchStart& st = out.starts[mine[k]];
      StartContext ctx{&spec, &before, store.get(),         &progress, rows.at(st.from_id).u,
                       free,  &st,     &rows.at(st.from_id)};
      nlopt::opt opt(algorithmOf(spec.algorithm), static_cast<unsigned>(free.size()));
      opt.set_lower_bounds(std::vector<double>(free.size(), 0.0));
      opt.set_upper_bounds(std::vector<double>(free.size(), 1.0));
      opt.set_min_objective(objective, &ctx);
      opt.set_maxeval(static_cast<int>(st.budget));
      opt.set_xtol_abs(1e-6);  // a millionth of each range: finer than any push a person repeats
      std::vector<double> x(free.size()), step(free.size());
      for (std::size_t j = 0; j < free.size(); ++j) {
        x[j] = ctx.u[free[j]];
        step[j] = std::max(
            0.05, std::min(0.25, std::min(x[j], 1.0 - x[j])));  // a quarter of the range at most
      }
      opt.set_initial_step(step);
      double f = 0.0;
      try {
        opt.optimize(x, f);
      } catch (const nlopt::roundoff_limited&) {  // the best point so far stands
      } catch (const nlopt::forced_stop&) {
      }
    });
  });
  rows = store->finished();
  for (const auto& [id, r] : rows)
    if (id >= spec.runs) out.search.push_back(r);
  // The starts' counts and bests from the rows (a start run on another rank filled only its own).
  for (auto& st : out.starts) {
    st.evaluations = 0;
    st.best_robustness = rows.at(st.from_id).robustness;
    st.best_id = st.from_id;
    for (std::size_t id = st.first_id; id < st.first_id + st.budget; ++id) {
      const auto it = rows.find(id);
      if (it == rows.end()) continue;
      ++st.evaluations;
      if (it->second.status == "ok" && it->second.robustness < st.best_robustness) {
        st.best_robustness = it->second.robustness;
        st.best_id = id;
      }
    }
  }

  // --- the statement ---
  for (const auto& r : out.samples) {
    if (r.status != "ok")
      ++out.failed;
    else if (r.robustness < 0.0)
      ++out.violations;
  }
  const std::size_t valid = spec.runs - out.failed;
  if (valid > 0)
    out.violation_probability_upper = clopperPearsonUpper(out.violations, valid, spec.confidence);
  for (const auto& group : {&out.samples, &out.search})
    for (const auto& r : *group)
      if (r.status == "ok" && (!out.worst || better(r, *out.worst))) out.worst = r;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  world.barrier();
  return out;
}

}  // namespace ecpd::falsification

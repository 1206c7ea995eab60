// The cost of one falsification run of the bundled class (scenarios/falsify-thesis.yaml: the
// thesis's 1 kHz adaptive law, 8 s simulated, pushes of 5–50 N at links 3–7), and of the
// pieces around it: building and validating the drawn scenario (YAML tree → parseScenario) and
// recording it in runs.sqlite. The cost model of README's "ecpd falsify" section uses these.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "common/paths.h"
#include "falsification/design.h"
#include "falsification/falsify.h"
#include "falsification/run_store.h"

namespace {

using namespace ecpd::falsification;

const FalsifySpec& thesisSpec() {
  static const FalsifySpec spec =
      loadFalsifySpec(ecpd::bundledFile("scenarios/falsify-thesis.yaml"));
  return spec;
}

// Whole runs (build, simulate, robustness): members 0..7 of the bundled design in turn.
void BM_FalsifyRun8s(benchmark::State& state) {
  const FalsifySpec& spec = thesisSpec();
  const auto points = designPoints(spec.design, 8, spec.drawnDims().size(), spec.seed);
  std::size_t i = 0;
  for (auto _ : state) {
    const RunRecord r = evaluateMember(spec, points[i % points.size()], i, "sampling");
    benchmark::DoNotOptimize(r.robustness);
    ++i;
  }
}
BENCHMARK(BM_FalsifyRun8s)->Unit(benchmark::kSecond)->Iterations(8);

void BM_BuildDrawnScenario(benchmark::State& state) {
  const FalsifySpec& spec = thesisSpec();
  const auto points = designPoints(spec.design, 64, spec.drawnDims().size(), spec.seed);
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        buildScenario(spec, memberAt(spec, points[i++ % 64]), "b").yaml.size());
}
BENCHMARK(BM_BuildDrawnScenario)->Unit(benchmark::kMillisecond);

void BM_RecordRun(benchmark::State& state) {
  const FalsifySpec& spec = thesisSpec();
  const std::string path = std::filesystem::temp_directory_path() / "ecpd_falsify_bench.sqlite";
  RunStore store(path, spec, true);
  const auto u = designPoints(spec.design, 1, spec.drawnDims().size(), spec.seed)[0];
  RunRecord r{0, "sampling", u, 0.1, 0.7, "ok", ""};
  for (auto _ : state) {
    store.insert(r, memberAt(spec, u));
    ++r.id;
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

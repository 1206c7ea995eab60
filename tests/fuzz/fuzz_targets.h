#pragma once
// The parsers of everything ecpd reads from other people, as fuzzing targets: each takes the
// bytes of one input and must either accept it or refuse it with InputError (exit 2). Any
// other exception escapes (a failure), and a crash or hang is one for the fuzzer. Used by the
// libFuzzer programs (tests/fuzz/libfuzzer_main.cpp, a clang build with ECPD_FUZZ=ON) and by
// the corpus run in the test suite (tests/test_fuzz_corpus.cpp).
#include <functional>
#include <string>
#include <vector>

namespace ecpd::fuzz {

struct Target {
  std::string name;  // also the folder of its seeds: tests/fuzz/corpus/<name>/
  // True when the input is accepted, false when it is refused as bad input (InputError).
  std::function<bool(const std::string&)> parse;
};

// scenario, campaign, tuning, urdf, csv, verification_json.
const std::vector<Target>& targets();
const Target& target(const std::string& name);

}  // namespace ecpd::fuzz

// The fuzzing corpus, run on every submission: each parser of fuzz_targets.h on its seeds
// (tests/fuzz/corpus/<target>/) and on a fixed set of mutants of them (bytes flipped, cut,
// repeated, tokens of tests/fuzz/ecpd.dict inserted), the same mutants every run. Every input
// must be accepted or refused as bad input: a different exception fails the test, a crash or a
// hang fails it harder. A longer, coverage-guided run is libFuzzer's (README, "Fuzzing").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tests/cli_fixture.h"
#include "tests/fuzz/fuzz_targets.h"

namespace ecpd::fuzz {
namespace {

namespace fs = std::filesystem;

using testing::slurp;

// The dictionary's "..." entries, with \xNN and \\ \" escapes, as libFuzzer reads them.
std::vector<std::string> dictionary() {
  std::vector<std::string> tokens;
  std::ifstream in(std::string(ECPD_SOURCE_DIR) + "/tests/fuzz/ecpd.dict");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '"' || line.back() != '"') continue;
    std::string t;
    for (std::size_t i = 1; i + 1 < line.size(); ++i) {
      if (line[i] == '\\' && i + 2 < line.size() && line[i + 1] == 'x') {
        t += static_cast<char>(std::stoi(line.substr(i + 2, 2), nullptr, 16));
        i += 3;
      } else if (line[i] == '\\' && i + 2 < line.size()) {
        t += line[++i];
      } else {
        t += line[i];
      }
    }
    tokens.push_back(t);
  }
  return tokens;
}

std::string mutate(std::string s, std::mt19937_64& rng, const std::vector<std::string>& tokens) {
  auto pick = [&](std::size_t n) {
    return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n);
  };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(s.size() + 1);
    switch (rng() % 5) {
      case 0:  // a byte replaced
        if (!s.empty()) s[pick(s.size())] = static_cast<char>(rng() & 0xff);
        break;
      case 1:  // a run deleted
        s.erase(at, 1 + pick(16));
        break;
      case 2:  // a token inserted
        s.insert(at, tokens[pick(tokens.size())]);
        break;
      case 3: {  // a run repeated
        const std::size_t from = pick(s.size() + 1);
        s.insert(at, s.substr(from, 1 + pick(64)));
        break;
      }
      default:  // cut short
        s.resize(at);
        break;
    }
  }
  return s;
}

class FuzzCorpus : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(FuzzCorpus, EveryInputIsAcceptedOrRefusedAsBadInput) {
  const auto [name, mutants_per_seed] = GetParam();
  const Target& target = fuzz::target(name);
  const fs::path folder = fs::path(ECPD_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / name;
  std::vector<fs::path> seeds;
  for (const auto& e : fs::directory_iterator(folder)) seeds.push_back(e.path());
  std::sort(seeds.begin(), seeds.end());
  ASSERT_FALSE(seeds.empty()) << folder;
  const std::vector<std::string> tokens = dictionary();
  ASSERT_GT(tokens.size(), 20u);
  std::mt19937_64 rng(20261215);
  int inputs = 0, refused = 0;
  for (const auto& seed : seeds) {
    const std::string text = slurp(seed);
    EXPECT_TRUE(target.parse(text)) << "a seed must be a good input: " << seed;
    for (int m = 0; m < mutants_per_seed; ++m, ++inputs) {
      const std::string mutant = mutate(text, rng, tokens);
      try {
        refused += target.parse(mutant) ? 0 : 1;
      } catch (const std::exception& e) {
        ADD_FAILURE() << name << ": mutant " << m << " of " << seed.filename() << " threw "
                      << e.what() << "\n--- input ---\n"
                      << mutant.substr(0, 2000);
        return;
      }
    }
  }
  RecordProperty("inputs", inputs);
  EXPECT_GT(refused, 0) << "no mutant was refused: the mutator does not reach the checks";
}

INSTANTIATE_TEST_SUITE_P(Parsers, FuzzCorpus,
                         ::testing::Values(std::pair{"scenario", 1500}, std::pair{"campaign", 600},
                                           std::pair{"tuning", 400}, std::pair{"urdf", 3000},
                                           std::pair{"csv", 5000},
                                           std::pair{"verification_json", 5000}),
                         [](const auto& info) { return std::string(info.param.first); });

// The harness itself can fail: a parser that lets another exception through is caught.
TEST(FuzzHarness, ALeakedExceptionIsAFailure) {
  const Target leaky{"leaky", [](const std::string& s) {
                       if (s.find('!') != std::string::npos)
                         throw std::runtime_error("not an InputError");
                       return true;
                     }};
  EXPECT_TRUE(leaky.parse("fine"));
  EXPECT_THROW(leaky.parse("boom!"), std::runtime_error);
  std::mt19937_64 rng(1);
  const std::vector<std::string> tokens{"!"};
  bool leaked = false;
  for (int m = 0; m < 50 && !leaked; ++m) {
    try {
      leaky.parse(mutate("fine", rng, tokens));
    } catch (const std::runtime_error&) {
      leaked = true;
    }
  }
  EXPECT_TRUE(leaked) << "the mutator never inserted the dictionary's token";
}

}  // namespace
}  // namespace ecpd::fuzz

// ecpd falsify's pieces: the Clopper–Pearson bound against closed forms and its definition, the
// designs' structure (each with a design built to lack it), the spec's validation (every bad
// field named), and the drawn scenario's numbers (17 significant digits, read back exactly).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "common/errors.h"
#include "falsification/design.h"
#include "falsification/falsify_spec.h"

namespace ecpd::falsification {
namespace {

// P(X <= k) for X ~ Binomial(n, p), summed term by term in long double (the definition the
// bound must satisfy, computed without Boost).
long double binomialCdf(std::size_t k, std::size_t n, long double p) {
  long double sum = 0.0L, log_choose = 0.0L;
  for (std::size_t i = 0; i <= k; ++i) {
    if (i > 0)
      log_choose +=
          std::log(static_cast<long double>(n - i + 1)) - std::log(static_cast<long double>(i));
    sum += std::exp(log_choose + i * std::log(p) + (n - i) * std::log1p(-p));
  }
  return sum;
}

TEST(ClopperPearson, NoViolationMatchesTheClosedForm) {
  // k = 0: P(X = 0) = (1 − p)^n = 1 − c, so p = 1 − (1 − c)^(1/n) (for n = 100 at 95 %, 0.0295:
  // the "rule of three" 3/n is its approximation).
  for (std::size_t n : {1u, 10u, 100u, 1000u, 100000u})
    for (double c : {0.9, 0.95, 0.99})
      EXPECT_NEAR(clopperPearsonUpper(0, n, c), 1.0 - std::pow(1.0 - c, 1.0 / n), 1e-12)
          << n << " " << c;
  EXPECT_NEAR(clopperPearsonUpper(0, 100, 0.95), 0.0295, 5e-5);
}

TEST(ClopperPearson, SatisfiesItsDefinition) {
  // The bound p_u solves P(X <= k | p_u) = 1 − c; a slightly smaller p leaves more than 1 − c
  // (the bound is the smallest p that the data reject at level 1 − c).
  for (auto [k, n] : {std::pair<std::size_t, std::size_t>{1, 10}, {3, 100}, {17, 256}, {99, 100}}) {
    const double p = clopperPearsonUpper(k, n, 0.95);
    EXPECT_NEAR(static_cast<double>(binomialCdf(k, n, p)), 0.05, 1e-10) << k << "/" << n;
    EXPECT_GT(static_cast<double>(binomialCdf(k, n, p * 0.99)), 0.05 + 1e-6) << k << "/" << n;
    EXPECT_GT(p, static_cast<double>(k) / n);  // above the point estimate
  }
}

TEST(ClopperPearson, AllViolationsAndBadArguments) {
  EXPECT_EQ(clopperPearsonUpper(5, 5, 0.95), 1.0);
  EXPECT_LT(clopperPearsonUpper(4, 5, 0.95), 1.0);
  EXPECT_THROW(clopperPearsonUpper(6, 5, 0.95), std::invalid_argument);
  EXPECT_THROW(clopperPearsonUpper(0, 0, 0.95), std::invalid_argument);
  EXPECT_THROW(clopperPearsonUpper(0, 5, 1.0), std::invalid_argument);
}

// Whether every coordinate has exactly one point in each of the n strata [i/n, (i+1)/n).
bool latin(const std::vector<std::vector<double>>& pts) {
  const std::size_t n = pts.size();
  for (std::size_t k = 0; k < pts[0].size(); ++k) {
    std::set<std::size_t> strata;
    for (const auto& p : pts) strata.insert(static_cast<std::size_t>(p[k] * n));
    if (strata.size() != n) return false;
  }
  return true;
}

TEST(Design, PointsInTheUnitCubeAndSeeded) {
  for (const std::string d : {"sobol", "lhs", "uniform"}) {
    const auto a = designPoints(d, 64, 5, 7), b = designPoints(d, 64, 5, 7),
               c = designPoints(d, 64, 5, 8);
    EXPECT_EQ(a, b) << d;
    EXPECT_NE(a, c) << d;
    for (const auto& p : a)
      for (double x : p) {
        EXPECT_GE(x, 0.0);
        EXPECT_LT(x, 1.0);
      }
  }
  EXPECT_THROW(designPoints("halton", 4, 2, 1), InputError);
}

TEST(Design, LatinHypercubeHasOnePointPerStratum) {
  EXPECT_TRUE(latin(designPoints("lhs", 50, 6, 3)));
  EXPECT_FALSE(latin(designPoints("uniform", 50, 6, 3)));  // the twin: independent points do not
}

TEST(Design, SobolIsBalancedInEveryDyadicInterval) {
  // The first 2^m points of a digitally shifted Sobol sequence (from the origin) fill each
  // coordinate's 2^j dyadic intervals equally, j ≤ m; independent points do not.
  auto balanced = [](const std::vector<std::vector<double>>& pts, std::size_t parts) {
    for (std::size_t k = 0; k < pts[0].size(); ++k) {
      std::vector<std::size_t> count(parts, 0);
      for (const auto& p : pts) ++count[static_cast<std::size_t>(p[k] * parts)];
      for (auto c : count)
        if (c != pts.size() / parts) return false;
    }
    return true;
  };
  const auto pts = designPoints("sobol", 64, 8, 11);
  EXPECT_TRUE(balanced(pts, 64));
  EXPECT_TRUE(balanced(pts, 8));
  EXPECT_FALSE(balanced(designPoints("uniform", 64, 8, 11), 8));
}

class Spec : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ecpd_falsify_spec_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "base.yaml")
        << "controller: {type: adaptive, rate_hz: 0, energy_limit: 0.8, beta: 0.6}\n"
           "initial: {q: [0, -1, 0, -0.5, 0, 0, 0]}\n"
           "expect: {energy_bound: {status: pass, why: \"the test base holds the "
           "limit\"}}\nduration: 1.0\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // A valid spec with `line` replacing the line that starts with the same key (or appended).
  std::string spec(const std::string& replace_key = "", const std::string& line = "") const {
    std::vector<std::string> lines{"name: t",
                                   "base: base.yaml",
                                   "class:",
                                   "  magnitude: [5, 20]",
                                   "  onset: [0.1, 0.3]",
                                   "  duration: [0.1, 0.5]",
                                   "  link: [arm_right_4_link, arm_right_5_link]",
                                   "  direction: {tangent_of: [arm_right_2_joint]}",
                                   "requirements: [energy]",
                                   "sampling: {design: sobol, runs: 8, seed: 1}",
                                   "search: {evaluations: 4}",
                                   "confidence: 0.95"};
    bool replaced = false;
    for (auto& l : lines)
      if (!replace_key.empty() && l.rfind(replace_key, 0) == 0) {
        l = line;
        replaced = true;
      }
    if (!replaced && !line.empty()) lines.push_back(line);
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    return text;
  }
  FalsifySpec parse(const std::string& text) const {
    return parseFalsifySpec(text, (dir_ / "spec.yaml").string());
  }
  // The message of the InputError parsing `text` throws ("" if none).
  std::string error(const std::string& text) const {
    try {
      parse(text);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(Spec, AValidSpecDrawsItsRanges) {
  const FalsifySpec s = parse(spec());
  std::vector<std::string> drawn;
  for (auto i : s.drawnDims()) drawn.push_back(s.dims[i].name);
  EXPECT_EQ(drawn, (std::vector<std::string>{"magnitude", "onset", "duration", "link"}));
  EXPECT_EQ(s.runs, 8u);
  EXPECT_FALSE(s.base["expect"]);  // the base's expectations do not carry over to a member
}

TEST_F(Spec, EveryBadFieldIsNamed) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases{
      {"  magnitude", "  magnitude: [20, 5]", "class.magnitude: reversed range"},
      {"  magnitude", "  magnitude: []", "class.magnitude: empty range"},
      {"  duration", "  duration: [0, 1]", "class.duration"},
      {"  link", "  link: [arm_right_4_link, forearm]",
       "class.link[1]: 'forearm' is not a moving link"},
      {"  direction", "  direction: {tangent_of: [elbow]}",
       "class.direction.tangent_of[0]: 'elbow' is not a joint"},
      {"  direction", "  direction: {cone: {axis: [0, 0, 1], half_angle_deg: 0}}",
       "class.direction.cone.half_angle_deg"},
      {"  direction", "  direction: {cone: {axis: [0, 0, 1], half_angle_deg: 181}}",
       "class.direction.cone.half_angle_deg"},
      {"", "class.initial_q: x", "unknown key"},
      {"sampling", "sampling: {runs: 0}", "sampling.runs"},
      {"requirements", "requirements: [energy, contact_energy]",
       "requirements[1]: contact_energy needs contact points"},
      {"requirements", "requirements: [energy, contact_enrgy]", "requirements[1]: 'contact_enrgy'"},
      {"search", "search: {evaluations: 4, budget: 3}", "search.budget: unknown key"},
      {"confidence", "confidence: 1.5", "confidence"},
      {"  onset",
       "  onset: [0.1, 0.3]\n  initial_q: {min: [0, -1, 0, -0.5, 0, 0, 0], max: [0, -1, 0, 0.5, 0, "
       "0, 0]}",
       "class.initial_q.max[3]: 0.5 rad is above arm_right_4_joint's upper limit"},
      {"  onset", "  onset: [0.1, 0.3]\n  parameters: {controller.beta: [0.5, 0.9]}",
       "class.parameters.controller.beta"},
      {"  onset", "  onset: [0.1, 0.3]\n  rise: [0, 0.1]\n  profile: pulse",
       "class.rise: only a step"},
  };
  EXPECT_EQ(error(spec()), "");  // the spec they edit is valid
  for (const auto& [key, line, expected] : cases) {
    const std::string what = error(spec(key, line));
    EXPECT_NE(what.find(expected), std::string::npos) << line << "\n  gave: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST_F(Spec, TheDrawnScenarioHoldsTheDrawnNumbersExactly) {
  const FalsifySpec s = parse(
      spec("  onset",
           "  onset: [0.1, 0.3]\n  point: {min: [0, 0, 0], max: [0.05, 0.05, 0.05]}\n"
           "  initial_q: {min: [0, -1.1, 0, -0.6, 0, 0, 0], max: [0.1, -0.9, 0, -0.4, 0, 0, 0]}\n"
           "  parameters: {model.mass_scale: [0.9, 1.1]}"));
  const std::vector<double> u = designPoints("sobol", 3, s.drawnDims().size(), 5).back();
  const Member m = memberAt(s, u);
  const DrawnScenario d = buildScenario(s, m, "member");
  ASSERT_EQ(d.scenario.disturbances.size(), 1u);
  const auto& f = d.scenario.disturbances[0];
  EXPECT_EQ(f.magnitude, m.values[0]);
  EXPECT_EQ(f.start, m.values[1]);
  EXPECT_EQ(f.end, m.values[1] + m.values[2]);
  EXPECT_EQ(f.point.x(), m.values[6]);
  EXPECT_EQ(d.scenario.q0[1], m.values[11]);  // q0.arm_right_2_joint after tangent_of (index 9)
  EXPECT_EQ(d.scenario.mass_scale, m.values.back());
  EXPECT_NE(f.magnitude, std::round(f.magnitude * 1e6) / 1e6);  // the twin: 6 digits would not do
  // The text alone gives the same scenario (what `ecpd simulate` reads).
  const auto again = simulation::parseScenario(d.yaml, "again.yaml");
  EXPECT_EQ(again.disturbances[0].magnitude, f.magnitude);
  EXPECT_EQ(again.q0, d.scenario.q0);
}

TEST_F(Spec, ConeDirectionsStayInTheCone) {
  const FalsifySpec s =
      parse(spec("  direction", "  direction: {cone: {axis: [0, 1, 1], half_angle_deg: 30}}"));
  const Eigen::Vector3d axis = Eigen::Vector3d(0, 1, 1).normalized();
  double widest = 0.0;
  for (const auto& u : designPoints("sobol", 64, s.drawnDims().size(), 2)) {
    const DrawnScenario d = buildScenario(s, memberAt(s, u), "cone");
    widest = std::max(
        widest,
        std::acos(std::clamp(d.scenario.disturbances[0].world_direction.dot(axis), -1.0, 1.0)));
  }
  EXPECT_LE(widest * 180 / M_PI, 30.0 + 1e-9);
  EXPECT_GT(widest * 180 / M_PI, 25.0);  // and fill it
}

}  // namespace
}  // namespace ecpd::falsification

#include "falsification/design.h"

#include <fmt/format.h>

#include <boost/math/distributions/beta.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/sobol.hpp>
#include <stdexcept>
#include <utility>

#include "common/errors.h"

namespace ecpd::falsification {
namespace {

// 53 random bits as a double in [0, 1).
double unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1p-53; }

// An unbiased integer in [0, bound) by rejection (Lemire's bound without the multiply trick).
std::uint64_t below(boost::random::mt19937_64& rng, std::uint64_t bound) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % bound;
  for (;;) {
    const std::uint64_t x = rng();
    if (x < limit) return x % bound;
  }
}

}  // namespace

std::vector<std::vector<double>> designPoints(const std::string& design, std::size_t runs,
                                              std::size_t d, std::uint64_t seed) {
  std::vector<std::vector<double>> points(runs, std::vector<double>(d));
  if (d == 0) return points;
  boost::random::mt19937_64 rng(seed);
  if (design == "sobol") {
    // A copy: fmt takes its arguments by reference, and Boost's in-class constant has no
    // definition to refer to (an unoptimised or sanitizer build fails to link otherwise).
    constexpr unsigned max_dimension = boost::random::detail::qrng_tables::sobol::max_dimension;
    if (d > max_dimension)
      throw InputError(
          fmt::format("sampling.design: sobol holds at most {} dimensions, the class has {}",
                      max_dimension, d));
    std::vector<std::uint64_t> shift(d);
    for (auto& s : shift) s = rng();
    // Boost's engine starts at the sequence's second point (½, …, ½); the first, the origin, is
    // put back so that the first 2^m points form a net (Boost steps in Gray-code order).
    boost::random::sobol sobol(static_cast<unsigned>(d));
    for (std::size_t i = 0; i < runs; ++i)
      for (std::size_t k = 0; k < d; ++k)
        points[i][k] =
            unit((i == 0 ? std::uint64_t{0} : static_cast<std::uint64_t>(sobol())) ^ shift[k]);
  } else if (design == "lhs") {
    for (std::size_t k = 0; k < d; ++k) {
      std::vector<std::size_t> strata(runs);
      for (std::size_t i = 0; i < runs; ++i) strata[i] = i;
      for (std::size_t i = runs; i > 1; --i)
        std::swap(strata[i - 1], strata[below(rng, i)]);  // Fisher–Yates
      for (std::size_t i = 0; i < runs; ++i)
        points[i][k] = (static_cast<double>(strata[i]) + unit(rng())) / static_cast<double>(runs);
    }
  } else if (design == "uniform") {
    for (auto& p : points)
      for (auto& x : p) x = unit(rng());
  } else {
    throw InputError("sampling.design: '" + design + "', expected sobol | lhs | uniform");
  }
  return points;
}

double clopperPearsonUpper(std::size_t violations, std::size_t runs, double confidence) {
  if (runs == 0 || violations > runs || !(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument(
        fmt::format("clopperPearsonUpper({}, {}, {}): expected 0 <= violations <= runs, "
                    "runs >= 1, 0 < confidence < 1",
                    violations, runs, confidence));
  if (violations == runs) return 1.0;
  const boost::math::beta_distribution<double> beta(static_cast<double>(violations) + 1.0,
                                                    static_cast<double>(runs - violations));
  return boost::math::quantile(beta, confidence);
}

}  // namespace ecpd::falsification

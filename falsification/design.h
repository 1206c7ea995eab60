#pragma once
// The sampling designs over the unit cube [0, 1)^d and the coverage statement's bound.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ecpd::falsification {

// `runs` points in [0, 1)^d, the same for a given (design, runs, d, seed) on every platform
// (Boost.Random's mt19937_64 and Sobol engines, integer arithmetic only before the last scaling):
//  sobol   — the Sobol sequence from its first point, the origin (Boost's engine, Joe–Kuo
//            directions, gives the points after it), each
//            coordinate digitally shifted (XOR) by a 64-bit word drawn from the seed, which keeps
//            the (t, s)-net structure and makes the seed matter;
//  lhs     — Latin hypercube: each coordinate has one point in each of the `runs` strata, the
//            strata in a seeded random order, the point uniform within its stratum;
//  uniform — independent uniform points.
// Throws InputError for an unknown design, or more dimensions than the Sobol table holds.
std::vector<std::vector<double>> designPoints(const std::string& design, std::size_t runs,
                                              std::size_t d, std::uint64_t seed);

// The exact one-sided Clopper–Pearson upper bound at `confidence` on a binomial probability after
// `violations` of `runs` trials: the p at which P(X <= violations | p) = 1 − confidence, i.e. the
// `confidence` quantile of Beta(violations + 1, runs − violations) (Boost.Math); 1 when every
// trial was a violation. Throws std::invalid_argument for violations > runs, runs = 0 or a
// confidence outside (0, 1).
double clopperPearsonUpper(std::size_t violations, std::size_t runs, double confidence);

}  // namespace ecpd::falsification

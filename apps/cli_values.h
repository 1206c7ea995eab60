#pragma once
// Turning command-line text into numbers, with the message naming the flag on failure.
#include <Eigen/Core>
#include <string>

namespace ecpd::apps {

// "0,-1,0.5" -> a vector. Throws InputError naming `flag` when an entry is not a finite number.
Eigen::VectorXd parseCsvVector(const std::string& text, const std::string& flag);

}  // namespace ecpd::apps

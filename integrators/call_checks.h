#pragma once
// The argument checks every Integrator implementation makes, in one place.
#include <string>
#include <vector>

namespace ecpd::integrators::detail {

// reset(): y0 must have one value per state component. Throws std::invalid_argument.
void requireStateSize(const std::string& method, const std::vector<double>& y0, int size);
// advanceTo(): after a reset, to a finite time not before the current one. Throws
// std::logic_error (no reset) or std::invalid_argument.
void requireAdvance(const std::string& method, bool started, double t, double t_end);

}  // namespace ecpd::integrators::detail

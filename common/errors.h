#pragma once
// The two kinds of failure a user sees, and the exit codes of CONTRACT.md they map to.
#include <stdexcept>

namespace ecpd {

// Bad input the user can fix (a file, a field, a flag). The message names it and says what
// was expected; the command line prints it once and exits 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical failure (an integrator or optimizer gave up, a singular mass matrix at run
// time). The command line keeps what was computed so far and exits 3.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The machine ran out of something a run needs that the input does not decide (disk space for
// the trace's temporary file). The command line prints it once and exits 3.
class ResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ecpd

#pragma once
// Include Simbody only through this header.
//
// Debian's Simbody 3.7 library was built without NDEBUG, and SimTKcommon/internal/StateImpl.h
// changes class layout under NDEBUG: a translation unit that includes Simbody with NDEBUG
// defined disagrees with the library about State's layout and segfaults in
// realizeTopology() (upstream simbody issue 701). The top-level CMakeLists.txt strips -DNDEBUG
// from every build type; this makes a regression a compile error instead of a crash.
#ifdef NDEBUG
#error "Simbody headers must not be compiled with NDEBUG here (see ARCHITECTURE.md, pitfalls)"
#endif
#include <Simbody.h>

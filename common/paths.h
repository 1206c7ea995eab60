#pragma once
// Where the bundled data (the TALOS URDF, the scenarios) is found at run time.
#include <string>

namespace ecpd {

// The path of a file shipped in the source tree, e.g. "model/talos/talos_right_arm.urdf".
// Looked for under $ECPD_DATA_DIR, then beside the program (build/ecpd → the tree above it),
// then in the source tree the program was built from. Returns the last candidate when none
// exists, so that the caller's "cannot open" message names a real place.
std::string bundledFile(const std::string& relative);

inline const char* kBundledUrdf = "model/talos/talos_right_arm.urdf";

}  // namespace ecpd

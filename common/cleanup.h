#pragma once
// Temporary files and folders are removed on every exit: by their owner's destructor on a
// return or an exception, and by a signal-handling thread on SIGINT, SIGTERM, SIGHUP and
// SIGQUIT, which removes whatever is registered and then lets the signal end the process as
// it would have. A process killed with SIGKILL cannot clean up: its temporaries carry its
// process id in their names, and removeStaleTemporaries() deletes those of dead processes.
#include <string>

namespace ecpd {

// Call first thing in main(), before any thread starts (threads inherit the signal mask).
void removeTemporariesOnSignals();

// Registers or unregisters a path to remove if a signal ends the process.
void registerTemporary(const std::string& path);
void unregisterTemporary(const std::string& path);

// The name of a temporary for this process: "<prefix><pid>." (followed by a random part).
std::string temporaryPrefix(const std::string& prefix);
// In `folder`, removes entries named "<prefix><pid>.*" whose process no longer exists.
void removeStaleTemporaries(const std::string& folder, const std::string& prefix);

}  // namespace ecpd

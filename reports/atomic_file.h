#pragma once
// Outputs are written whole or not at all: to a temporary file beside the target, then renamed
// over it (rename is atomic within a file system).
#include <string>

namespace ecpd::reports {

// Writes `content` to `path` atomically. Throws InputError naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& content);

// Creates `dir` (and parents) and checks that a file can be written in it, before any work is
// done. Throws InputError naming the folder and the reason.
void prepareOutputDirectory(const std::string& dir);

// Checks that `dir` exists, is a folder and is writable (it is not created: it holds the
// inputs of `ecpd report`). Throws InputError naming the folder and the reason.
void requireWritableDirectory(const std::string& dir);

}  // namespace ecpd::reports

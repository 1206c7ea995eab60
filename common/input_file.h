#pragma once
// Reading a file that someone else wrote: only a regular file (a FIFO, a device or a folder
// would block or never end), only up to a size limit, read whole. Every failure is an
// InputError naming the file and what was expected (exit 2).
#include <cstddef>
#include <string>

namespace ecpd {

// The limits, written once (README, "Limits").
inline constexpr std::size_t kMaxYamlBytes =
    4u << 20;  // a scenario, campaign, tuning or falsification file
inline constexpr std::size_t kMaxUrdfBytes = 16u << 20;  // a URDF or SRDF
inline constexpr std::size_t kMaxJsonBytes = 64u
                                             << 20;  // verification.json, summary.json, tuning.json
inline constexpr std::size_t kMaxCsvBytes =
    1u << 30;  // trace.csv, budget.csv read back by ecpd report

// Reads `path` whole. `what` names the kind of file for messages ("scenario file"); `limit` is
// its size limit in bytes.
std::string readInputFile(const std::string& path, const std::string& what, std::size_t limit);

// True when `text` is valid UTF-8 (names and texts that go into JSON, CSV and HTML).
bool isValidUtf8(const std::string& text);

// `text` on one line for a message: control characters (a newline, an escape sequence) as
// "\n", "\x1b"..., long texts cut with "…".
std::string printableForMessage(const std::string& text, std::size_t max_chars = 200);

}  // namespace ecpd

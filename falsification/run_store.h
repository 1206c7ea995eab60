#pragma once
// DIR/runs.sqlite (CONTRACT.md): table `runs`, one row per finished run, written as each run
// completes (one transaction per row), so that a campaign killed at any moment resumes with
// --resume without losing or repeating a run. Table `spec` holds the fingerprint of the spec the
// rows belong to; a resume against another spec or seed is refused.
#include <sqlite3.h>

#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "falsification/falsify_spec.h"

namespace ecpd::falsification {

struct RunRecord {
  std::size_t id = 0;
  std::string phase;        // sampling | search
  std::vector<double> u;    // the drawn coordinates in [0, 1)
  double robustness = 0.0;  // J (smallest over the requirements); meaningless unless status == ok
  double peak_energy_J = 0.0;
  std::string status;   // ok | failed
  std::string failure;  // why, when failed
};

// A text that changes whenever the runs of the spec would: the class, the base scenario, the
// requirements, the design, the runs, the seed and the search.
std::string specFingerprint(const FalsifySpec& spec);

class RunStore {
 public:
  // `fresh`: replaces any old file at `path` by an empty one; otherwise opens the existing file
  // (which must hold `fingerprint`). Throws InputError naming the file.
  RunStore(const std::string& path, const FalsifySpec& spec, bool fresh);
  ~RunStore();
  RunStore(const RunStore&) = delete;
  RunStore& operator=(const RunStore&) = delete;

  // Inserts the row and commits; safe from several threads, and from several processes on one
  // machine (SQLite's file lock, waited for). Throws NumericalError if the database refuses.
  void insert(const RunRecord& record, const Member& member);
  // Every finished row, by id.
  std::map<std::size_t, RunRecord> finished() const;

 private:
  void exec(const std::string& sql) const;
  std::string path_;
  const FalsifySpec& spec_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  mutable std::mutex mutex_;
};

}  // namespace ecpd::falsification

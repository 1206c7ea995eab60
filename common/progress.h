#pragma once
// Progress of a long run (verify, tune, falsify) on stderr, never on stdout: on a terminal one
// live line (done/total, the item just finished, elapsed time, an estimate of the time left),
// otherwise one line per finished item, so that a log shows how far a run got. `quiet` silences
// it. Safe to call from several threads.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace ecpd {

class Progress {
 public:
  // `what` names the run ("verify thesis-campaign"); `total` is the number of items expected.
  Progress(std::string what, std::size_t total, bool quiet, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // One item finished (a scenario, a simulation, a run): `item` names it.
  void finished(const std::string& item);
  // More items than announced (a tuner's iterations): raises the total.
  void addToTotal(std::size_t more);
  std::size_t done() const;

 private:
  void print(const std::string& item);  // with mutex_ held

  std::string what_;
  std::size_t total_, done_ = 0;
  bool quiet_, live_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  mutable std::mutex mutex_;
};

}  // namespace ecpd

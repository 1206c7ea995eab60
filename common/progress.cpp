#include "common/progress.h"

#include "common/input_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace ecpd {
namespace {

std::string duration(double s) {
  if (s < 60.0) return fmt::format("{:.0f} s", s);
  return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60.0), std::fmod(s, 60.0));
}

}  // namespace

Progress::Progress(std::string what, std::size_t total, bool quiet, std::FILE* out)
    : what_(std::move(what)),
      total_(total),
      quiet_(quiet),
      live_(!quiet && ::isatty(::fileno(out)) == 1),
      out_(out),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (live_ && done_ > 0) std::fputs("\n", out_);  // leave the live line standing
}

void Progress::finished(const std::string& item) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (done_ > total_) total_ = done_;
  print(item);
}

void Progress::addToTotal(std::size_t more) {
  std::lock_guard<std::mutex> lock(mutex_);
  total_ += more;
}

std::size_t Progress::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_;
}

void Progress::print(const std::string& item) {
  if (quiet_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double left = elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
  // Names come from other people's files: no escape sequence reaches the terminal.
  const std::string line = fmt::format("[{}] {}/{} {} — {} elapsed{}", printableForMessage(what_),
                                       done_, total_, printableForMessage(item), duration(elapsed),
                                       done_ < total_ ? ", about " + duration(left) + " left" : "");
  if (live_)
    std::fprintf(out_, "\r\033[K%s", line.c_str());  // rewrite the one line in place
  else
    std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
}

}  // namespace ecpd

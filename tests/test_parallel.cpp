// parallelFor: every job runs once, into its own slot, whatever the thread count; a throwing
// job does not stop the others, and the first failure in index order is the one rethrown.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>

#include "common/parallel.h"

namespace ecpd::verification {
namespace {

TEST(ParallelFor, EveryJobOnceInItsSlotWhateverTheThreads) {
  for (unsigned threads : {1u, 2u, 7u}) {
    std::vector<int> slot(50, -1);
    std::atomic<int> calls{0};
    parallelFor(slot.size(), threads, [&](std::size_t i) {
      slot[i] = static_cast<int>(i * i);
      ++calls;
    });
    EXPECT_EQ(calls.load(), 50);
    for (std::size_t i = 0; i < slot.size(); ++i)
      EXPECT_EQ(slot[i], static_cast<int>(i * i)) << threads;
  }
}

TEST(ParallelFor, RethrowsTheFirstFailureInIndexOrderAfterRunningTheRest) {
  std::atomic<int> done{0};
  try {
    parallelFor(20, 3, [&](std::size_t i) {
      if (i == 13 || i == 4) throw std::runtime_error("job " + std::to_string(i));
      ++done;
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "job 4");
  }
  EXPECT_EQ(done.load(), 18);
  // Twin: no failing job, no exception.
  EXPECT_NO_THROW(parallelFor(20, 3, [](std::size_t) {}));
}

}  // namespace
}  // namespace ecpd::verification

// GoogleTest main for the MPI tests (style.md §D.4): MPI_Init, run every test on every rank,
// reduce the result so that a failure on any rank fails the run on all of them. Rank 0 prints
// GoogleTest's usual output; the other ranks print only their failed assertions, prefixed
// with the rank.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cstdio>
#include <string>

#include "parallel/mpi_test_support.h"

namespace {

class RankFailurePrinter : public ::testing::EmptyTestEventListener {
 public:
  explicit RankFailurePrinter(int rank) : rank_(rank) {}
  void OnTestPartResult(const ::testing::TestPartResult& result) override {
    if (!result.failed()) return;
    std::fprintf(stderr, "[rank %d] %s:%d: Failure\n%s\n", rank_, result.file_name() ? result.file_name() : "?",
                 result.line_number(), result.summary());
  }
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (info.result()->Failed())
      std::fprintf(stderr, "[rank %d] FAILED %s.%s\n", rank_, info.test_suite_name(), info.name());
  }

 private:
  int rank_;
};

}  // namespace

namespace tribofix::testing {
std::vector<std::string>& mpi_test_arguments() {
  static std::vector<std::string> arguments;
  return arguments;
}
}  // namespace tribofix::testing

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  for (int a = 1; a < argc; ++a) tribofix::testing::mpi_test_arguments().emplace_back(argv[a]);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ::testing::TestEventListeners& listeners = ::testing::UnitTest::GetInstance()->listeners();
  if (rank != 0) {
    delete listeners.Release(listeners.default_result_printer());
    listeners.Append(new RankFailurePrinter(rank));  // GoogleTest owns listeners
  }
  const int local = RUN_ALL_TESTS();
  int global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (rank == 0)
    std::printf("%s on %d rank%s\n", global == 0 ? "PASSED" : "FAILED (on at least one rank)", size, size == 1 ? "" : "s");
  MPI_Finalize();
  return global == 0 ? 0 : 1;
}

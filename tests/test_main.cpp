// Kokkos can be initialised once per process: one session for the whole suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "engine/kokkos_session.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Listing needs no backend: a CUDA build's tests are listed (and discovered by CTest)
  // on a machine without a GPU.
  if (::testing::GTEST_FLAG(list_tests)) return RUN_ALL_TESTS();
  int threads = 2;  // the OpenMP backend runs with 2 threads unless OMP_NUM_THREADS says otherwise
  if (const char* env = std::getenv("OMP_NUM_THREADS")) threads = std::max(1, std::atoi(env));
  millfire::KokkosSession kokkos(threads);
  return RUN_ALL_TESTS();
}

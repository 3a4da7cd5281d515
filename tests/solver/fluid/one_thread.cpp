// The fluid tests are sized for one core ("< 20 s on one core"): unless OMP_NUM_THREADS says otherwise, run them on one
// thread, so that a loaded machine does not oversubscribe its cores with spinning OpenMP teams.
#include <omp.h>

#include <cstdlib>

namespace {
const bool kOneThread = [] {
  if (std::getenv("OMP_NUM_THREADS") == nullptr) omp_set_num_threads(1);
  return true;
}();
}  // namespace

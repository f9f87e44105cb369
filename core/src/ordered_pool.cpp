// The ordered pool's clock (ordered_pool.hpp).
#include "ilgap/ordered_pool.hpp"

#include <time.h>

namespace ilgap {

double thread_cpu_seconds() {
  timespec now{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace ilgap

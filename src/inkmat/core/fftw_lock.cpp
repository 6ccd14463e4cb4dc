#include <inkmat/core/fftw_lock.h>

namespace inkmat {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace inkmat

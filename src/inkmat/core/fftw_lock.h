#pragma once
// FFTW's planner (plan creation and destruction) is not thread-safe, across the whole process;
// executing a plan with the new-array interface is. Every file that plans takes this one lock.
#include <mutex>

namespace inkmat {

std::mutex& fftw_planner_mutex();

}  // namespace inkmat

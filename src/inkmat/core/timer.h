#pragma once
// The one stage timer of inkmat: wall-clock seconds of consecutive stages, in order, for
// `--timings`, drawing.settings.json and the benchmarks.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace inkmat {

/// Seconds per stage, in the order the stages ran.
using StageTimings = std::vector<std::pair<std::string, double>>;

/// lap(name) records the seconds since the previous lap (or since construction) under `name`.
/// Without a destination it only measures.
class StageTimer {
 public:
  explicit StageTimer(StageTimings* out = nullptr) : out_(out), last_(Clock::now()) {}
  double lap(const std::string& name) {
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    if (out_) out_->emplace_back(name, seconds);
    return seconds;
  }
  /// Seconds since the previous lap, without starting a new one.
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - last_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  StageTimings* out_;
  Clock::time_point last_;
};

/// Appends `stages` to `out`, each name prefixed (e.g. "analysis: ").
inline void append_timings(StageTimings& out, const std::string& prefix, const StageTimings& stages) {
  for (const auto& [name, seconds] : stages) out.emplace_back(prefix + name, seconds);
}

}  // namespace inkmat

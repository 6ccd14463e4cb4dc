#pragma once
// Progress of long work, reported on stderr: a bar on a terminal, a few plain lines
// otherwise (logs, CI), nothing when quiet. Thread-safe: stages call report() from workers.
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace inkmat {

class Progress {
 public:
  virtual ~Progress() = default;
  /// `fraction` in [0,1] of the named stage; 1 marks the stage done.
  virtual void report(const std::string& stage, double fraction) = 0;
};

/// Discards everything (the default when a caller passes no sink).
class NullProgress final : public Progress {
 public:
  void report(const std::string&, double) override {}
};

class StderrProgress final : public Progress {
 public:
  enum class Mode { automatic, bar, lines, quiet };
  explicit StderrProgress(Mode mode = Mode::automatic);
  void report(const std::string& stage, double fraction) override;

 private:
  Mode mode_;
  std::mutex mutex_;
  std::string stage_;
  int last_step_ = -1;
  std::chrono::steady_clock::time_point last_draw_{};
};

/// Counts finished work items from many threads and forwards fractions to a Progress.
class ProgressCounter {
 public:
  ProgressCounter(Progress& sink, std::string stage, std::size_t total);
  void add(std::size_t items);
  void done();

 private:
  Progress& sink_;
  std::string stage_;
  std::size_t total_;
  std::atomic<std::size_t> finished_{0};
};

}  // namespace inkmat

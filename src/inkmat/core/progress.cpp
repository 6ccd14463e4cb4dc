#include <inkmat/core/progress.h>

#include <cstdio>
#include <unistd.h>

namespace inkmat {

StderrProgress::StderrProgress(Mode mode) : mode_(mode) {
  if (mode_ == Mode::automatic) mode_ = isatty(fileno(stderr)) ? Mode::bar : Mode::lines;
}

void StderrProgress::report(const std::string& stage, double fraction) {
  if (mode_ == Mode::quiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (stage != stage_) {
    if (mode_ == Mode::bar && !stage_.empty() && last_step_ < 100) std::fputc('\n', stderr);
    stage_ = stage;
    last_step_ = -1;
  }
  if (mode_ == Mode::bar) {
    const int step = static_cast<int>(fraction * 100);
    const auto now = std::chrono::steady_clock::now();
    if (step == last_step_ || (step < 100 && now - last_draw_ < std::chrono::milliseconds(50))) return;
    last_draw_ = now;
    last_step_ = step;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '.');
    std::fprintf(stderr, "\r%-24s [%s] %3d%%", stage.c_str(), bar.c_str(), step);
    if (step >= 100) std::fputc('\n', stderr);
    std::fflush(stderr);
  } else {
    // Plain lines: the start and every quarter, so a log stays short.
    const int step = static_cast<int>(fraction * 4);
    if (step == last_step_) return;
    last_step_ = step;
    std::fprintf(stderr, "%s: %d%%\n", stage.c_str(), step * 25);
    std::fflush(stderr);
  }
}

ProgressCounter::ProgressCounter(Progress& sink, std::string stage, std::size_t total)
    : sink_(sink), stage_(std::move(stage)), total_(total == 0 ? 1 : total) {
  sink_.report(stage_, 0.0);
}

void ProgressCounter::add(std::size_t items) {
  const std::size_t now = finished_.fetch_add(items) + items;
  if (now < total_) sink_.report(stage_, static_cast<double>(now) / static_cast<double>(total_));
}

void ProgressCounter::done() { sink_.report(stage_, 1.0); }

}  // namespace inkmat

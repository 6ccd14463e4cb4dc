// The resource budget (budget.h).
#include <inkmat/core/budget.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numeric>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace inkmat {

void release_free_memory(double view_pixels) {
#if defined(__GLIBC__)
  if (view_pixels >= 2048.0 * 2048.0) malloc_trim(0);
#else
  (void)view_pixels;
#endif
}


namespace {
std::atomic<std::int64_t> g_memory_bytes{ResourceBudget{}.memory_bytes};
std::atomic<double> g_seconds{0};
}  // namespace

void set_resource_budget(const ResourceBudget& budget) {
  g_memory_bytes = budget.memory_bytes;
  g_seconds = budget.seconds;
}

ResourceBudget resource_budget() { return {g_memory_bytes.load(), g_seconds.load()}; }

void JobEstimate::add(std::string what, double bytes, double seconds, std::string lower) {
  parts_.push_back({std::move(what), bytes, seconds, std::move(lower)});
}

double JobEstimate::bytes() const {
  return std::accumulate(parts_.begin(), parts_.end(), 0.0, [](double s, const Part& p) { return s + p.bytes; });
}

double JobEstimate::seconds() const {
  return std::accumulate(parts_.begin(), parts_.end(), 0.0, [](double s, const Part& p) { return s + p.seconds; });
}

std::string format_bytes(double bytes) {
  // Binary units, as --max-memory reads them (4G = 4 GiB).
  constexpr double KiB = 1024, MiB = KiB * 1024, GiB = MiB * 1024, TiB = GiB * 1024;
  char buf[64];
  if (!std::isfinite(bytes) || bytes >= 1e6 * TiB) return "more than a million TiB";
  if (bytes >= TiB) std::snprintf(buf, sizeof buf, "%.1f TiB", bytes / TiB);
  else if (bytes >= GiB) std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / GiB);
  else if (bytes >= MiB) std::snprintf(buf, sizeof buf, "%.0f MiB", bytes / MiB);
  else std::snprintf(buf, sizeof buf, "%.0f KiB", std::max(1.0, bytes / KiB));
  return buf;
}

std::string format_seconds(double seconds) {
  char buf[64];
  if (!std::isfinite(seconds) || seconds >= 1e7) return "more than 100 days";
  if (seconds >= 3600) std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
  else if (seconds >= 120) std::snprintf(buf, sizeof buf, "%.1f min", seconds / 60);
  else if (seconds >= 10) std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  else std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  return buf;
}

void enforce_budget(const JobEstimate& job, const std::string& file, const std::string& field) {
  const ResourceBudget budget = resource_budget();
  const bool over_memory = job.bytes() > static_cast<double>(budget.memory_bytes);
  const bool over_time = budget.seconds > 0 && job.seconds() > budget.seconds;
  if (!over_memory && !over_time) return;
  // The largest parts by what is over, so the message points at what to lower first.
  std::vector<JobEstimate::Part> parts = job.parts();
  std::stable_sort(parts.begin(), parts.end(), [&](const auto& a, const auto& b) {
    return over_memory ? a.bytes > b.bytes : a.seconds > b.seconds;
  });
  std::string msg = over_memory ? "this needs about " + format_bytes(job.bytes()) + " of memory, more than the budget of " +
                                      format_bytes(static_cast<double>(budget.memory_bytes)) + " (--max-memory)"
                                : "this needs about " + format_seconds(job.seconds()) + ", more than the time budget of " +
                                      format_seconds(budget.seconds);
  msg += ": ";
  for (std::size_t i = 0; i < parts.size() && i < 3; ++i) {
    const double share = over_memory ? parts[i].bytes : parts[i].seconds;
    if (i > 0 && share < 0.05 * (over_memory ? job.bytes() : job.seconds())) break;
    if (i > 0) msg += "; ";
    msg += parts[i].what + " " + (over_memory ? format_bytes(share) : format_seconds(share));
  }
  msg += ". " + std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(parts.front().lower[0])))) +
         parts.front().lower.substr(1);
  if (over_memory) msg += ", or raise --max-memory";
  throw BudgetError(file, field, msg);
}

std::int64_t parse_memory_size(const std::string& text, const std::string& field) {
  std::size_t i = 0;
  while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
  std::string unit = text.substr(i);
  std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return std::toupper(c); });
  if (unit.size() == 2 && unit[1] == 'B') unit.pop_back();
  double scale = 0;
  if (unit.empty() || unit == "M") scale = 1 << 20;
  else if (unit == "K") scale = 1 << 10;
  else if (unit == "G") scale = double(1 << 30);
  else if (unit == "T") scale = 1024.0 * double(1 << 30);
  double value = 0;
  bool number_ok = i > 0 && std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(i), '.') <= 1 && text[0] != '.';
  if (number_ok) value = std::strtod(text.substr(0, i).c_str(), nullptr);
  const double bytes = value * scale;
  if (!number_ok || scale == 0 || !(bytes >= double(64 << 20)) || bytes > 1024.0 * 1024 * double(1 << 30))
    throw InputError("", field,
                     "expected a memory size from 64M to 1024T such as 4G, 512M or 4096 (megabytes), got '" + text + "'");
  return static_cast<std::int64_t>(bytes);
}

}  // namespace inkmat

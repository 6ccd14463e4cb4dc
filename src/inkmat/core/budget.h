#pragma once
// The resource budget: how much memory (and, where a caller sets one, time) one job may take.
//
//   input:  the budget — the process's, set once by the program (the CLI's --max-memory,
//           default 4 GB), like its thread count — and each stage's estimate of what it is about
//           to allocate, made from sizes it knows before the work: a map's header, the view, the
//           page raster at the requested dpi, the marks that the pen and the page allow
//   output: nothing when the estimate fits; otherwise BudgetError (an InputError: exit 2), which
//           says which part needs how much and what to lower
//
// The per-item costs are measured on the reference machine (2-core EPYC; docs/BENCHMARKS.md
// "Resource estimates"): an estimate is a bound for refusing a job at once, not an accounting.
#include <cstdint>
#include <string>
#include <vector>

#include <inkmat/core/error.h>

namespace inkmat {

struct ResourceBudget {
  std::int64_t memory_bytes = std::int64_t{4} << 30;  // 4 GiB
  double seconds = 0;                                  // estimated time; 0 = no limit
};

/// Hands the memory the process has freed back to the system (glibc's malloc_trim), so that
/// one stage's freed buffers, fragments between live ones, do not stay resident beside the
/// next stage's: called between the pipeline's stages with the view's pixel count
/// (docs/BENCHMARKS.md, "Memory"). Below 2048² it does nothing: there the fragments are small
/// beside the program, and trimming cost the gallery's concurrent renders 7% of their time.
void release_free_memory(double view_pixels);

/// The process's budget (set_resource_budget is not meant to race with running jobs).
void set_resource_budget(const ResourceBudget& budget);
ResourceBudget resource_budget();

class BudgetError : public InputError {
 public:
  using InputError::InputError;
};

/// What one job will need: its parts, each with its share and what lowers it.
class JobEstimate {
 public:
  struct Part {
    std::string what;   // "the 8192x8192 view"
    double bytes = 0;
    double seconds = 0;
    std::string lower;  // "lower --resolution"
  };
  void add(std::string what, double bytes, double seconds, std::string lower);
  double bytes() const;
  double seconds() const;
  const std::vector<Part>& parts() const { return parts_; }

 private:
  std::vector<Part> parts_;
};

/// Throws BudgetError naming `file` and `field` when `job` needs more memory (or estimated time)
/// than the budget allows; the message gives the total, the largest parts and what to lower.
void enforce_budget(const JobEstimate& job, const std::string& file, const std::string& field);

/// "1.5 GiB", "340 MiB", "12 KiB" (binary units, as --max-memory reads them).
std::string format_bytes(double bytes);
/// "0.4 s", "12 s", "3.5 min".
std::string format_seconds(double seconds);
/// Parses "4G", "512M", "4096" (MB), "2.5GB", "1T"; throws InputError naming `field`.
std::int64_t parse_memory_size(const std::string& text, const std::string& field);

}  // namespace inkmat

#pragma once
// What the libFuzzer targets share (tests/fuzz/README.md): a private scratch folder, writing
// an input there as a file, and the budget the targets run under.
//
// Every target treats InputError (the user's mistake, exit 2) as the expected way to refuse an
// input; any other exception, a crash, a sanitizer report, a leak, an input slower than the
// run's -timeout or an allocation over its -malloc_limit_mb is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

namespace inkmat_fuzz {

/// A folder of its own for this process, created on first use and removed at exit.
const std::string& scratch_dir();
/// Writes `size` bytes to scratch_dir()/name and returns the path.
std::string write_scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size);
/// One thread (libFuzzer runs one input at a time; the rows of a parallel loop would only
/// interleave), and the image codec loaded.
void init_fuzz_process();
/// A small budget of memory and estimated time: a fuzzed input may ask for any size, and what
/// the budget refuses is refused before it allocates, as a user's job would be.
void apply_fuzz_budget();

}  // namespace inkmat_fuzz

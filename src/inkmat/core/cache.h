#pragma once
// The cache of derived images that renders share (issue 16; ARCHITECTURE "The cache").
//
//   input:  a key — a 128-bit hash (XXH3) of everything an entry is computed from, its kind and
//           the version of the code that computes it — and the function that computes it
//   output: the entry's images: from this process's memory (a batch, the gallery), else from
//           the cache folder (other processes, earlier runs), else computed and kept in both
//
// What is cached: the environment pre-convolved with a sharp lobe (render/env_lighting.cpp,
// up to seconds for a mirror-like metal, the same at every view of a turntable), the
// environments themselves as their lookup pyramids (a light probe decoded, resampled from an
// angular map, scaled; a built-in sky or studio made), keyed by the probe file's bytes, and
// the procedural maps' heights (scene/scene_reader.cpp). An entry is the same whoever computed it,
// so the cache never changes a drawing.
//
// The folder (`--cache-dir`, INKMAT_CACHE_DIR) may be shared by processes and machines: an
// entry is written to a temporary and renamed into place, so readers see whole files or none;
// each file carries a checksum, and one that fails it (a disk fault, a truncated copy) is
// reported once on stderr, removed and computed again. Past the size limit, the entries least
// recently used are removed. Memory is off by default (a single render would hold its maps
// twice); batches and the gallery turn it on.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <inkmat/core/image.h>

namespace inkmat {

struct CacheKey {
  std::array<std::uint64_t, 2> hash{};
  std::string hex() const;  // 32 hex digits
  auto operator<=>(const CacheKey&) const = default;
};

/// Builds a key from an entry's inputs, in order.
class CacheKeyBuilder {
 public:
  /// `kind` names what is cached ("env-sharp-lobe"); bump `version` whenever the code that
  /// computes the entry changes its result.
  CacheKeyBuilder(std::string_view kind, int version);
  CacheKeyBuilder& add(const void* bytes, std::size_t size);
  CacheKeyBuilder& add(std::string_view text);
  CacheKeyBuilder& add(double value);
  CacheKeyBuilder& add(std::int64_t value);
  CacheKeyBuilder& add(const Image& image);  // its size, channel names and every float
  /// The bytes of a file (streamed, never held whole); false, with nothing added, when it
  /// cannot be read to its end.
  bool add_file_contents(const std::string& path);
  CacheKey key() const;

 private:
  std::string bytes_;
};

/// The entry for `key`: its images, as `make` returns them (computed at most once per process
/// when the memory cache is on; concurrent callers of one key may both compute it).
std::vector<Image> cached_images(const CacheKey& key, const std::function<std::vector<Image>()>& make);

/// The cache folder ("" = none) and its size limit in bytes. Throws InputError naming the
/// folder when it cannot be created.
void set_cache_folder(const std::string& folder, std::uint64_t max_bytes);
/// How much of the derived images this process keeps in memory for later renders (0 = none).
void set_memory_cache_limit(std::uint64_t bytes);

struct CacheStats {
  std::uint64_t memory_hits = 0, folder_hits = 0, misses = 0, corrupt = 0, evicted = 0;
};
CacheStats cache_stats();

}  // namespace inkmat

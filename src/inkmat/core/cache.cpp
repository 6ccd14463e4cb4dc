#include <inkmat/core/cache.h>

#include <fcntl.h>
#include <unistd.h>

#include <xxhash.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include <inkmat/core/error.h>

namespace inkmat {

namespace fs = std::filesystem;

std::string CacheKey::hex() const {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(hash[0]),
                static_cast<unsigned long long>(hash[1]));
  return buf;
}

CacheKeyBuilder::CacheKeyBuilder(std::string_view kind, int version) {
  add(kind);
  add(static_cast<std::int64_t>(version));
}
CacheKeyBuilder& CacheKeyBuilder::add(const void* bytes, std::size_t size) {
  // Long inputs (an environment's texels) are folded in as their own hash, so the builder
  // holds a few bytes per input.
  if (size > 256) {
    const XXH128_hash_t h = XXH3_128bits(bytes, size);
    const std::uint64_t parts[3] = {h.low64, h.high64, size};
    bytes_.append(reinterpret_cast<const char*>(parts), sizeof parts);
  } else {
    const std::uint64_t n = size;
    bytes_.append(reinterpret_cast<const char*>(&n), sizeof n);
    bytes_.append(static_cast<const char*>(bytes), size);
  }
  return *this;
}
CacheKeyBuilder& CacheKeyBuilder::add(std::string_view text) { return add(text.data(), text.size()); }
CacheKeyBuilder& CacheKeyBuilder::add(double value) { return add(&value, sizeof value); }
CacheKeyBuilder& CacheKeyBuilder::add(std::int64_t value) { return add(&value, sizeof value); }
CacheKeyBuilder& CacheKeyBuilder::add(const Image& image) {
  add(static_cast<std::int64_t>(image.width()));
  add(static_cast<std::int64_t>(image.height()));
  for (const std::string& name : image.channel_names()) add(name);
  return add(image.data().data(), image.data().size() * sizeof(float));
}
bool CacheKeyBuilder::add_file_contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  XXH3_state_t* state = XXH3_createState();
  if (!state) return false;
  XXH3_128bits_reset(state);
  std::vector<char> chunk(1 << 20);
  std::uint64_t size = 0;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    XXH3_128bits_update(state, chunk.data(), static_cast<std::size_t>(got));
    size += static_cast<std::uint64_t>(got);
  }
  const bool whole = in.eof() && !in.bad();
  const XXH128_hash_t h = XXH3_128bits_digest(state);
  XXH3_freeState(state);
  if (!whole) return false;
  const std::uint64_t parts[3] = {h.low64, h.high64, size};
  bytes_.append(reinterpret_cast<const char*>(parts), sizeof parts);
  return true;
}
CacheKey CacheKeyBuilder::key() const {
  const XXH128_hash_t h = XXH3_128bits(bytes_.data(), bytes_.size());
  return CacheKey{{h.high64, h.low64}};
}

namespace {

// --- the file format: "INKMATC1", u32 count, per image u32 width, height, channels, each name
// (u32 length, bytes), the floats; then the XXH3-64 of everything before it.
constexpr char kMagic[8] = {'I', 'N', 'K', 'M', 'A', 'T', 'C', '1'};

void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

std::string encode(const std::vector<Image>& images) {
  std::string out(kMagic, sizeof kMagic);
  put_u32(out, static_cast<std::uint32_t>(images.size()));
  for (const Image& img : images) {
    put_u32(out, static_cast<std::uint32_t>(img.width()));
    put_u32(out, static_cast<std::uint32_t>(img.height()));
    put_u32(out, static_cast<std::uint32_t>(img.channels()));
    for (const std::string& name : img.channel_names()) {
      put_u32(out, static_cast<std::uint32_t>(name.size()));
      out += name;
    }
    out.append(reinterpret_cast<const char*>(img.data().data()), img.data().size() * sizeof(float));
  }
  const std::uint64_t sum = XXH3_64bits(out.data(), out.size());
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return out;
}

/// The images of a file's bytes, or false where they are not a whole, checked entry.
bool decode(const std::string& bytes, std::vector<Image>& images) {
  if (bytes.size() < sizeof kMagic + 4 + 8 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) return false;
  const std::size_t body = bytes.size() - 8;
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes.data() + body, sizeof sum);
  if (XXH3_64bits(bytes.data(), body) != sum) return false;
  std::size_t pos = sizeof kMagic;
  const auto u32 = [&](std::uint32_t& v) {
    if (pos + 4 > body) return false;
    std::memcpy(&v, bytes.data() + pos, 4);
    pos += 4;
    return true;
  };
  std::uint32_t count = 0;
  if (!u32(count) || count > 64) return false;
  images.clear();
  for (std::uint32_t i = 0; i < count; ++i) {
    std::uint32_t w = 0, h = 0, c = 0;
    if (!u32(w) || !u32(h) || !u32(c) || c == 0 || c > 64 || w > 65536 || h > 65536) return false;
    std::vector<std::string> names(c);
    for (std::string& name : names) {
      std::uint32_t len = 0;
      if (!u32(len) || len > 64 || pos + len > body) return false;
      name.assign(bytes.data() + pos, len);
      pos += len;
    }
    const std::size_t floats = std::size_t{w} * h * c;
    if (pos + floats * sizeof(float) > body) return false;
    Image img(static_cast<int>(w), static_cast<int>(h), names);
    std::memcpy(img.data().data(), bytes.data() + pos, floats * sizeof(float));
    pos += floats * sizeof(float);
    images.push_back(std::move(img));
  }
  return pos == body;
}

std::uint64_t image_bytes(const std::vector<Image>& images) {
  std::uint64_t n = 0;
  for (const Image& img : images) n += img.data().size() * sizeof(float);
  return n;
}

struct CacheState {
  std::mutex mutex;
  std::string folder;
  std::uint64_t folder_limit = 0;
  std::uint64_t memory_limit = 0, memory_used = 0;
  std::list<CacheKey> lru;  // most recent first
  struct Entry {
    std::shared_ptr<const std::vector<Image>> images;
    std::list<CacheKey>::iterator place;
  };
  std::map<CacheKey, Entry> memory;
  CacheStats stats;
};
CacheState& state() {
  static CacheState s;
  return s;
}

fs::path entry_path(const std::string& folder, const CacheKey& key) {
  const std::string hex = key.hex();
  return fs::path(folder) / hex.substr(0, 2) / (hex + ".inkmatcache");
}

std::optional<std::vector<Image>> read_entry(const fs::path& path, bool& corrupt) {
  corrupt = false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Image> images;
  if (!decode(bytes, images)) {
    corrupt = true;
    return std::nullopt;
  }
  std::error_code ec;
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);  // used now: the last to go
  return images;
}

/// Removes the least recently used entries until the folder is within its limit.
void trim_folder(const std::string& folder, std::uint64_t limit, CacheStats& stats) {
  std::error_code ec;
  std::vector<std::pair<fs::file_time_type, fs::path>> files;
  std::uint64_t total = 0;
  for (auto it = fs::recursive_directory_iterator(folder, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->path().extension() != ".inkmatcache") continue;
    total += it->file_size(ec);
    files.emplace_back(it->last_write_time(ec), it->path());
  }
  if (total <= limit) return;
  std::sort(files.begin(), files.end());
  for (const auto& [time, path] : files) {
    if (total <= limit) break;
    const std::uint64_t size = fs::file_size(path, ec);
    if (fs::remove(path, ec)) total -= std::min(total, size), ++stats.evicted;
  }
}

void write_entry(const std::string& folder, std::uint64_t limit, const CacheKey& key, const std::vector<Image>& images,
                 CacheStats& stats) {
  const fs::path path = entry_path(folder, key);
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  std::ostringstream name;  // (a stream: GCC 12 warns falsely of overlapping copies in a chain of string +)
  name << '.' << path.filename().string() << ".tmp-" << ::getpid() << '-' << std::this_thread::get_id();
  const fs::path temp = path.parent_path() / name.str();
  {
    const std::string bytes = encode(images);
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.good()) {  // a full or read-only disk: the cache is an optimisation, so go on without
      out.close();
      fs::remove(temp, ec);
      return;
    }
  }
  fs::rename(temp, path, ec);
  if (ec) fs::remove(temp, ec);
  if (limit > 0) trim_folder(folder, limit, stats);
}

}  // namespace

std::vector<Image> cached_images(const CacheKey& key, const std::function<std::vector<Image>()>& make) {
  CacheState& s = state();
  std::string folder;
  std::uint64_t limit = 0;
  bool memory_on = false;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (const auto it = s.memory.find(key); it != s.memory.end()) {
      s.lru.splice(s.lru.begin(), s.lru, it->second.place);
      ++s.stats.memory_hits;
      return *it->second.images;
    }
    folder = s.folder;
    limit = s.folder_limit;
    memory_on = s.memory_limit > 0;
  }
  std::optional<std::vector<Image>> images;
  if (!folder.empty()) {
    bool corrupt = false;
    const fs::path path = entry_path(folder, key);
    images = read_entry(path, corrupt);
    std::lock_guard<std::mutex> lock(s.mutex);
    if (images) ++s.stats.folder_hits;
    if (corrupt) {
      ++s.stats.corrupt;
      std::cerr << "inkmat: warning: the cache entry " << path.string() << " is corrupt (its checksum fails); computing it again\n";
      std::error_code ec;
      fs::remove(path, ec);
    }
  }
  const bool made = !images;
  if (made) {
    images = make();
    std::lock_guard<std::mutex> lock(s.mutex);
    ++s.stats.misses;
  }
  if (made && !folder.empty()) {
    CacheStats local;
    write_entry(folder, limit, key, *images, local);
    std::lock_guard<std::mutex> lock(s.mutex);
    s.stats.evicted += local.evicted;
  }
  if (memory_on) {
    std::lock_guard<std::mutex> lock(s.mutex);
    const std::uint64_t bytes = image_bytes(*images);
    if (!s.memory.count(key) && bytes <= s.memory_limit) {
      while (s.memory_used + bytes > s.memory_limit && !s.lru.empty()) {
        const auto last = s.memory.find(s.lru.back());
        s.memory_used -= image_bytes(*last->second.images);
        s.memory.erase(last);
        s.lru.pop_back();
      }
      s.lru.push_front(key);
      s.memory[key] = {std::make_shared<const std::vector<Image>>(*images), s.lru.begin()};
      s.memory_used += bytes;
    }
  }
  return std::move(*images);
}

void set_cache_folder(const std::string& folder, std::uint64_t max_bytes) {
  if (!folder.empty()) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder, ec))
      throw InputError(folder, "--cache-dir", "cannot use it as the cache folder: " + (ec ? ec.message() : std::string("not a folder")));
  }
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.folder = folder;
  s.folder_limit = max_bytes;
}

void set_memory_cache_limit(std::uint64_t bytes) {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  s.memory_limit = bytes;
  if (bytes == 0) {
    s.memory.clear();
    s.lru.clear();
    s.memory_used = 0;
  }
}

CacheStats cache_stats() {
  CacheState& s = state();
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.stats;
}

}  // namespace inkmat

#pragma once
// The one gate every reader passes before it reads a byte of a user's file: the path must be an
// existing regular file (a symbolic link to one is fine) no larger than the limit for its kind.
// A folder, a FIFO, a device or a socket is refused at once (a FIFO would block the read, a
// device never end it); so is a file beyond its limit, before it is read. docs/SCENE.md lists
// the limits.
#include <cstdint>
#include <string>

namespace inkmat {

/// Byte limits of the files a user may pass, chosen for what a 2-core, 24 GB machine reads in
/// seconds: far above any real input, far below what would exhaust memory.
struct InputFileLimit {
  const char* kind;      // with its article, as messages name it: "a JSON file"
  std::uintmax_t bytes;  // the largest file accepted
};
inline constexpr InputFileLimit kJsonFileLimit{"a JSON file", std::uintmax_t{64} << 20};  // scene, settings, abstraction
inline constexpr InputFileLimit kImageFileLimit{"an image file", std::uintmax_t{1} << 30};
inline constexpr InputFileLimit kMeshFileLimit{"a mesh file", std::uintmax_t{1} << 30};
inline constexpr InputFileLimit kTextFileLimit{"a text file", std::uintmax_t{16} << 20};  // CSV tables, docs

/// Throws InputError(path, "", why) unless `path` is a regular file of at most limit.bytes;
/// returns its size.
std::uintmax_t check_input_file(const std::string& path, const InputFileLimit& limit);

/// check_input_file, then the whole file's bytes (a read error names the file and its reason).
std::string read_input_file(const std::string& path, const InputFileLimit& limit);

}  // namespace inkmat

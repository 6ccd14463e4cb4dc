#include <inkmat/core/input_file.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include <inkmat/core/error.h>

namespace inkmat {

namespace {

namespace fs = std::filesystem;

std::string megabytes(std::uintmax_t bytes) {
  const std::uintmax_t mib = bytes >> 20;
  return mib > 0 ? std::to_string(mib) + " MiB" : std::to_string(bytes) + " bytes";
}

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

}  // namespace

std::uintmax_t check_input_file(const std::string& path, const InputFileLimit& limit) {
  const std::string expected = std::string("expected ") + limit.kind;
  if (path.empty()) throw InputError("<input>", "", "no file named; " + expected);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows symbolic links
  if (st.type() == fs::file_type::not_found) throw InputError(path, "", "the file does not exist; " + expected);
  if (ec) throw InputError(path, "", "cannot look at the file: " + ec.message() + "; " + expected);
  switch (st.type()) {
    case fs::file_type::regular: break;
    case fs::file_type::directory: throw InputError(path, "", "is a folder; " + expected);
    case fs::file_type::fifo: throw InputError(path, "", "is a FIFO (named pipe), which is not read; " + expected);
    case fs::file_type::character:
    case fs::file_type::block: throw InputError(path, "", "is a device, which is not read; " + expected);
    case fs::file_type::socket: throw InputError(path, "", "is a socket, which is not read; " + expected);
    default: throw InputError(path, "", "is not a regular file; " + expected);
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, "", "cannot read the file's size: " + ec.message());
  if (size > limit.bytes)
    throw InputError(path, "", "the file is " + megabytes(size) + ", larger than the " + megabytes(limit.bytes) +
                                   " accepted for " + limit.kind);
  return size;
}

std::string read_input_file(const std::string& path, const InputFileLimit& limit) {
  const std::uintmax_t size = check_input_file(path, limit);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "", "cannot open the file: " + errno_text(errno));
  // Read to the end, not just `size` bytes: the file may have grown (up to the limit) since.
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::size_t got = std::fread(bytes.data(), 1, bytes.size(), f);
  char more[4096];
  while (!std::ferror(f) && !std::feof(f)) {
    const std::size_t n = std::fread(more, 1, sizeof more, f);
    if (n == 0) break;
    if (bytes.size() + n > limit.bytes) {
      std::fclose(f);
      throw InputError(path, "", "the file grew past the " + megabytes(limit.bytes) + " accepted for " + limit.kind);
    }
    bytes.append(more, n);
    got += n;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path, "", "cannot read the file: " + errno_text(err));
  bytes.resize(got);
  return bytes;
}

}  // namespace inkmat

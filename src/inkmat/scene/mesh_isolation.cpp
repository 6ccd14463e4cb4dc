// load_mesh: the model read by a separate program, inkmat_mesh_reader (load_mesh_in_process
// there, serve_mesh_reply), the mesh sent back through a pipe. Assimp's readers of some fifty formats are not all proof against
// malformed files (fuzzing found an endless loop in its PLY reader in a minute); a crash or a
// hang of the child is an InputError naming the file, never the end of the caller.
#include <inkmat/scene/mesh.h>

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>
#include <inkmat/core/install_paths.h>

namespace inkmat {

namespace {

// ---------------------------------------------------------------------------------------------
// The mesh as bytes: sizes as 64-bit, arrays as their raw bytes (both ends are this program).
// ---------------------------------------------------------------------------------------------

class Writer {
 public:
  template <typename T>
  void operator()(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void operator()(const std::string& s) {
    (*this)(std::uint64_t{s.size()});
    out_ += s;
  }
  void operator()(const char*) = delete;  // a pointer would be written, not its text
  template <typename T>
  void operator()(const std::vector<T>& v) {
    (*this)(std::uint64_t{v.size()});
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  template <typename T, typename Each>
  void list(const std::vector<T>& items, Each each) {
    (*this)(std::uint64_t{items.size()});
    for (const T& item : items) each(item);
  }
  const std::string& bytes() const { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& in, std::size_t start) : in_(in), pos_(start) {}
  template <typename T>
  void operator()(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    take(&v, sizeof v);
  }
  void operator()(std::string& s) {
    s.assign(count(1), '\0');
    take(s.data(), s.size());
  }
  template <typename T>
  void operator()(std::vector<T>& v) {
    v.resize(count(sizeof(T)));
    take(v.data(), v.size() * sizeof(T));
  }
  template <typename T, typename Each>
  void list(std::vector<T>& items, Each each) {
    items.resize(count(1));  // each item takes a byte at least
    for (T& item : items) each(item);
  }

 private:
  std::size_t count(std::size_t item) {
    std::uint64_t n = 0;
    (*this)(n);
    if (n > (in_.size() - pos_) / item) throw std::runtime_error("mesh reader: truncated reply");
    return static_cast<std::size_t>(n);
  }
  void take(void* out, std::size_t n) {
    if (n > in_.size() - pos_) throw std::runtime_error("mesh reader: truncated reply");
    std::memcpy(out, in_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& in_;
  std::size_t pos_;
};

/// Every field of the mesh, in one order, for the Writer (Mesh const) and the Reader alike.
template <typename IO, typename Mesh>
void transfer(IO& io, Mesh& m) {
  io(m.positions);
  io(m.normals);
  io(m.us);
  io(m.vs);
  io(m.tangents);
  io(m.tangent_signs);
  io(m.indices);
  io(m.triangle_materials);
  io.list(m.materials, [&](auto& mat) {
    io(mat.name);
    io(mat.model);
    io(mat.diffuse);
    io(mat.specular);
    io(mat.shininess);
    io(mat.base_color);
    io(mat.metallic);
    io(mat.roughness);
    io(mat.diffuse_texture);
    io(mat.normal_texture);
    io(mat.height_texture);
    io(mat.normal_scale);
    io(mat.bump_scale);
  });
  io.list(m.embedded_textures, [&](auto& t) {
    io(t.extension);
    io(t.bytes);
    io(t.width);
    io(t.height);
  });
  io.list(m.cameras, [&](auto& c) {
    io(c.name);
    io(c.position);
    io(c.direction);
    io(c.up);
    io(c.orthographic);
    io(c.horizontal_fov_rad);
    io(c.orthographic_half_width);
    io(c.aspect);
  });
  io(m.automatic_uvs);
  io(m.automatic_normals);
}

std::string encode(const TriangleMesh& m) {
  Writer w;
  transfer(w, m);
  return w.bytes();
}

TriangleMesh decode(Reader& r) {
  TriangleMesh m;
  transfer(r, m);
  return m;
}

// The reply's first byte.
enum class Reply : char { mesh = 0, input_error = 1, other_error = 2 };

/// How long the reader may take: generous for the largest files (a 1 GiB model), a bound for
/// an endless loop.
std::chrono::seconds time_limit(std::uintmax_t bytes) {
  if (const char* s = std::getenv("INKMAT_MESH_READER_SECONDS")) return std::chrono::seconds(std::max(1, std::atoi(s)));  // tests
  return std::chrono::seconds(60 + static_cast<long long>(bytes >> 24));  // + 1 s per 16 MiB
}

}  // namespace

int serve_mesh_reply(int fd, const std::string& path) {
  // Fault injection for the tests (docs/RELIABILITY.md): a reader that crashes or never ends.
  if (const char* fault = std::getenv("INKMAT_MESH_READER_FAULT")) {
    if (std::strcmp(fault, "crash") == 0) std::raise(SIGSEGV);
    if (std::strcmp(fault, "hang") == 0)
      for (;;) ::pause();
  }
  std::string reply(1, static_cast<char>(Reply::mesh));
  try {
    reply += encode(load_mesh_in_process(path));
  } catch (const InputError& e) {
    Writer w;
    w(e.file());
    w(e.where());
    w(e.expected());
    reply.assign(1, static_cast<char>(Reply::input_error));
    reply += w.bytes();
  } catch (const std::exception& e) {
    Writer w;
    w(std::string(e.what()));
    reply.assign(1, static_cast<char>(Reply::other_error));
    reply += w.bytes();
  }
  for (std::size_t done = 0; done < reply.size();) {
    const ssize_t n = ::write(fd, reply.data() + done, reply.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return 4;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

namespace {
/// The reader program: in the installation's helper folders (core/install_paths.h), else where
/// the build put it.
std::string reader_program() {
#ifndef INKMAT_MESH_READER
#define INKMAT_MESH_READER ""
#endif
  std::error_code ec;
  for (const std::filesystem::path& folder : helper_folders()) {
    const std::filesystem::path candidate = folder / "inkmat_mesh_reader";
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
  }
  return INKMAT_MESH_READER;
}
}  // namespace

TriangleMesh load_mesh(const std::string& path) {
  const std::uintmax_t bytes = check_input_file(path, kMeshFileLimit);
  const std::string program = reader_program();
  std::error_code ec;
  // Without the reader program (a library copied without it), read here, unprotected.
  if (program.empty() || !std::filesystem::is_regular_file(program, ec)) return load_mesh_in_process(path);
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("load_mesh: pipe failed: " + std::string(std::strerror(errno)));
  // posix_spawn, not fork: a process that has loaded the image codec maps hundreds of
  // libraries, and copying its page tables cost 0.1-0.3 s a model.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;  // the caller's SIGINT/SIGTERM handlers remove its outputs: not the reader's
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::string arg0 = program, arg1 = path;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  // The reader's environment is ours, with transparent huge pages for malloc: a fresh process
  // faults in every page of its ~600 MB for a million triangles, 3.4 s in all with 4 KiB pages
  // against 2.2 s with 2 MiB ones.
  std::vector<std::string> env_strings;
  std::string tunables = "GLIBC_TUNABLES=glibc.malloc.hugetlb=1";
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "GLIBC_TUNABLES=", 15) == 0) tunables = std::string(*e) + ":glibc.malloc.hugetlb=1";
    else env_strings.emplace_back(*e);
  }
  env_strings.push_back(tunables);
  std::vector<char*> envp;
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t child = 0;
  const int spawned = ::posix_spawn(&child, program.c_str(), &actions, &attributes, argv, envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(fds[1]);
  if (spawned != 0) {
    ::close(fds[0]);
    throw std::runtime_error("load_mesh: cannot run " + program + ": " + std::strerror(spawned));
  }

  // Read the reply as it comes (it may exceed the pipe's buffer), within the time limit.
  std::string reply;
  const auto deadline = std::chrono::steady_clock::now() + time_limit(bytes);
  bool timed_out = false;
  std::vector<char> chunk(1 << 20);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed its end (done, or dead)
    reply.append(chunk.data(), static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    throw InputError(path, "", "reading the model took longer than " + std::to_string(time_limit(bytes).count()) +
                                   " s and was stopped (Assimp does not finish on this file)");
  }
  // A crash: killed by a signal, or (a sanitized build catches the signal itself) an exit
  // without a reply.
  if (WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) != 0 && reply.empty())) {
    const std::string how = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                                : "exit " + std::to_string(WEXITSTATUS(status));
    throw InputError(path, "", "the model reader crashed on this file (Assimp 5.2, " + how +
                                   "): it is malformed or of a kind Assimp mishandles");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || reply.empty()) {
    throw std::runtime_error("load_mesh: the reader process failed (exit " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
  Reader r(reply, 1);
  switch (static_cast<Reply>(reply[0])) {
    case Reply::mesh: return decode(r);
    case Reply::input_error: {
      std::string file, where, what;
      r(file);
      r(where);
      r(what);
      throw InputError(std::move(file), std::move(where), std::move(what));
    }
    default: {
      std::string what;
      r(what);
      throw std::runtime_error(what);
    }
  }
}

}  // namespace inkmat

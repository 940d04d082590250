// Implementation of write_file_atomically(): temp file + flush + close + rename.
#include "io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#ifdef _WIN32
#include <process.h>
#else
#include <unistd.h>
#endif

namespace dustwake::io {
namespace {

namespace fs = std::filesystem;

long long current_pid() {
#ifdef _WIN32
  return static_cast<long long>(_getpid());
#else
  return static_cast<long long>(getpid());
#endif
}

/// The pid keeps concurrent processes apart; the counter keeps apart two threads of one
/// process writing the same target (and a retry after a failed attempt).
fs::path temporary_path_for(const fs::path& path) {
  static std::atomic<unsigned long> counter{0};
  const unsigned long n = counter.fetch_add(1, std::memory_order_relaxed);
  std::string name = "." + path.filename().string() + ".tmp." +
                     std::to_string(current_pid()) + "." +
                     std::to_string(n);
  return path.parent_path() / name;
}

[[noreturn]] void fail(const fs::path& path, const std::string& what) {
  throw std::runtime_error("cannot write file '" + path.string() + "': " + what);
}

/// errno is not guaranteed to be set by the iostream layer, so it is reported only when the
/// failing operation did set it.
std::string errno_suffix(int err) {
  return err != 0 ? std::string(" (") + std::strerror(err) + ")" : std::string();
}

void remove_quietly(const fs::path& p) {
  std::error_code ignored;
  fs::remove(p, ignored);
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::string& contents) {
  if (path.empty() || !path.has_filename()) fail(path, "path has no file name");

  const fs::path parent = path.parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec) fail(path, "cannot create directory '" + parent.string() + "': " + ec.message());
  }

  const fs::path tmp = temporary_path_for(path);
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int err = errno;
      remove_quietly(tmp);
      fail(path, "cannot create temporary file '" + tmp.string() + "'" + errno_suffix(err));
    }
    errno = 0;
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    // close() is what surfaces a deferred write error (e.g. disk full), so it is checked too.
    out.close();
    if (out.fail()) {
      const int err = errno;
      remove_quietly(tmp);
      fail(path, "error while writing temporary file '" + tmp.string() + "'" + errno_suffix(err));
    }
  }

  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    remove_quietly(tmp);
    fail(path, "cannot rename temporary file onto it: " + ec.message());
  }
}

}  // namespace dustwake::io

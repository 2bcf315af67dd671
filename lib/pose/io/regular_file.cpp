#include "pose/io/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace pose {
namespace {

const char *kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

std::string not_regular(const std::string &path, mode_t mode) {
  return "\"" + path + "\" is " + kind_of(mode) + ", not a regular file";
}

}  // namespace

bool check_regular_file(const std::string &path, std::string *error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    *error = "cannot open \"" + path + "\": " + std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    *error = not_regular(path, st.st_mode);
    return false;
  }
  return true;
}

namespace {

// Opens path for reading without blocking and checks, on the descriptor, that
// it is a regular file: the descriptor, or -1 with *error set.
int open_regular(const std::string &path, struct stat *st, std::string *error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = "cannot open \"" + path + "\": " + std::strerror(errno);
    return -1;
  }
  if (::fstat(fd, st) != 0) {
    *error = "cannot read \"" + path + "\": " + std::strerror(errno);
  } else if (!S_ISREG(st->st_mode)) {
    *error = not_regular(path, st->st_mode);
  } else {
    return fd;
  }
  ::close(fd);
  return -1;
}

std::string too_large(const std::string &path, std::uint64_t size, std::uint64_t max_bytes) {
  return "\"" + path + "\" is " + std::to_string(size) + " bytes; at most " +
         std::to_string(max_bytes) + " are read";
}

// Reads fd to its end through consume; false with *error on a read error, a
// file over max_bytes, or consume refusing a chunk.
bool read_all(int fd, const std::string &path, std::uint64_t max_bytes,
              const std::function<bool(const char *, std::size_t)> &consume, std::string *error) {
  char chunk[65536];
  std::uint64_t total = 0;
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got == 0) return true;
    if (got < 0) {
      if (errno == EINTR) continue;
      *error = "cannot read \"" + path + "\": " + std::strerror(errno);
      return false;
    }
    total += static_cast<std::uint64_t>(got);
    if (total > max_bytes) {  // it grew while read
      *error = too_large(path, total, max_bytes);
      return false;
    }
    if (!consume(chunk, static_cast<std::size_t>(got))) {
      *error = "cannot read \"" + path + "\"";
      return false;
    }
  }
}

}  // namespace

bool read_regular_file(const std::string &path, std::string *contents, std::string *error,
                       std::uint64_t max_bytes) {
  struct stat st {};
  const int fd = open_regular(path, &st, error);
  if (fd < 0) return false;
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    *error = too_large(path, size, max_bytes);
    ::close(fd);
    return false;
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(size));
  const bool ok = read_all(
      fd, path, max_bytes,
      [&](const char *p, std::size_t n) {
        out.append(p, n);
        return true;
      },
      error);
  ::close(fd);
  if (ok) *contents = std::move(out);
  return ok;
}

bool read_regular_file_chunks(const std::string &path,
                              const std::function<bool(const char *, std::size_t)> &consume,
                              std::string *error) {
  struct stat st {};
  const int fd = open_regular(path, &st, error);
  if (fd < 0) return false;
  const bool ok = read_all(fd, path, kAnySize, consume, error);
  ::close(fd);
  return ok;
}

}  // namespace pose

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

bool read_regular_file(const std::string &path, std::string *contents, std::string *error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = "cannot open \"" + path + "\": " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    *error = ::fstat(fd, &st) != 0 ? "cannot read \"" + path + "\": " + std::strerror(errno)
                                   : not_regular(path, st.st_mode);
    ::close(fd);
    return false;
  }
  std::string out;
  out.reserve(static_cast<size_t>(st.st_size));
  char chunk[65536];
  for (;;) {
    const ssize_t got = ::read(fd, chunk, sizeof chunk);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      *error = "cannot read \"" + path + "\": " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    out.append(chunk, static_cast<size_t>(got));
  }
  ::close(fd);
  *contents = std::move(out);
  return true;
}

}  // namespace pose

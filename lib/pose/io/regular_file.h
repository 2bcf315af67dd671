// Reading a file a user named, safely: only a regular file is read. A FIFO
// opened the ordinary way waits for a writer forever (and an element would
// hang in start()), a device never ends, a directory reads as an error with a
// misleading message. Plain C++ (POSIX), no GLib or GStreamer types.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace pose {

// True when path (symbolic links followed) is a regular file; otherwise false
// with *error a sentence naming the file and what it is instead ("is a FIFO
// (named pipe), not a regular file"), or why it cannot be looked at. Never
// opens the file, so never blocks.
bool check_regular_file(const std::string &path, std::string *error);

// No bound on a file's size (read_regular_file's default).
constexpr std::uint64_t kAnySize = ~std::uint64_t{0};

// Reads a regular file whole, and at most max_bytes of it: a larger file is
// refused by its size before anything is read (and one that grows past the
// bound while read is refused too), with *error saying "\"PATH\" is N bytes;
// at most M are read". Opened with O_NONBLOCK and checked with fstat() on the
// descriptor first, so a FIFO, device, socket or directory is refused at once,
// by name, without blocking. False with *error (naming the file) on any
// failure.
bool read_regular_file(const std::string &path, std::string *contents, std::string *error,
                       std::uint64_t max_bytes = kAnySize);

// The same file checks, the contents handed to `consume` a chunk at a time
// (a digest of a file too large to hold); consume returns false to stop,
// which is then a failure with *error "cannot read \"PATH\"".
bool read_regular_file_chunks(const std::string &path,
                              const std::function<bool(const char *, std::size_t)> &consume,
                              std::string *error);

}  // namespace pose

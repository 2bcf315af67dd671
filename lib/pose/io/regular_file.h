// Reading a file a user named, safely: only a regular file is read. A FIFO
// opened the ordinary way waits for a writer forever (and an element would
// hang in start()), a device never ends, a directory reads as an error with a
// misleading message. Plain C++ (POSIX), no GLib or GStreamer types.
#pragma once

#include <string>

namespace pose {

// True when path (symbolic links followed) is a regular file; otherwise false
// with *error a sentence naming the file and what it is instead ("is a FIFO
// (named pipe), not a regular file"), or why it cannot be looked at. Never
// opens the file, so never blocks.
bool check_regular_file(const std::string &path, std::string *error);

// Reads a regular file whole. Opened with O_NONBLOCK and checked with fstat()
// on the descriptor before anything is read, so a FIFO, device, socket or
// directory is refused at once, by name, without blocking. False with *error
// (naming the file) on any failure.
bool read_regular_file(const std::string &path, std::string *contents, std::string *error);

}  // namespace pose

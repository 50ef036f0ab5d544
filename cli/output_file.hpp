// The files the program writes are complete or absent. The text goes to a temporary file beside
// the target, renamed over it only once all of it was written and the file closed without error;
// a failure or an interrupt leaves the target as it was and no temporary behind. Devices and pipes
// (/dev/stdout, /dev/full, a FIFO) cannot be replaced and are written directly, and checked.
// A symbolic link is written through (it stays, its target is replaced); a read-only file is refused.
// Every failure is an OutputError "cannot write FILE: reason"; stdout is checked the same way.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

namespace stickslip::cli {

class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& what) : std::runtime_error(what) {}
};

// Thrown by long writing loops when Ctrl-C was pressed: the file is abandoned.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// "cannot write PATH: reason" from errno.
std::string cannot_write(const std::string& path, int error);

class OutputFile {
 public:
  explicit OutputFile(std::string path);  // opens the temporary (or the device); throws OutputError
  ~OutputFile();                          // removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, closes and checks, then renames the temporary over the target. Throws OutputError.
  void commit();

 private:
  std::string path_, target_, temp_;  // target_: path_ with its symbolic links followed; temp_ empty
                                      // when writing a device or pipe directly
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `text` to `path` in one go (OutputFile).
void write_file(const std::string& path, const std::string& text);
// Installs an existing file (a plot drawn elsewhere) at `path`, by copy into a temporary beside it
// and rename. Throws OutputError.
void install_file(const std::string& from, const std::string& path);

// Flushes stdout and throws OutputError "cannot write stdout: reason" if any write to it failed.
void check_stdout();

}  // namespace stickslip::cli

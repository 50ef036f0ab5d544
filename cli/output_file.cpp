#include "output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>

namespace stickslip::cli {

namespace fs = std::filesystem;

std::string cannot_write(const std::string& path, int error) {
  return "cannot write " + path + ": " + (error ? std::strerror(error) : "the write failed");
}

namespace {

// Whether the path names something other than a regular file (a device, a pipe), which is
// written in place: a rename would replace it.
bool written_in_place(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
}

std::string temporary_beside(const std::string& path) {
  const fs::path p(path);
  std::random_device rd;
  return (p.parent_path() / ("." + p.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd())))
      .string();
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw OutputError("cannot write \"\": no file name given");
  if (fs::is_directory(path_)) throw OutputError("cannot write " + path_ + ": it is a directory");
  if (!written_in_place(path_)) temp_ = temporary_beside(path_);
  errno = 0;
  out_.open(temp_.empty() ? path_ : temp_, std::ios::out | std::ios::trunc);
  if (!out_) throw OutputError(cannot_write(path_, errno));
  errno = 0;  // from here on, errno is that of the first failed write (only failures set it)
}

OutputFile::~OutputFile() {
  if (committed_ || temp_.empty()) return;
  out_.close();
  std::error_code ec;
  fs::remove(temp_, ec);
}

void OutputFile::commit() {
  if (out_) out_.flush();
  const bool written = static_cast<bool>(out_);
  const int write_error = errno;
  out_.close();
  if (!written || out_.fail()) throw OutputError(cannot_write(path_, write_error ? write_error : errno));
  if (!temp_.empty() && std::rename(temp_.c_str(), path_.c_str()) != 0) throw OutputError(cannot_write(path_, errno));
  committed_ = true;
}

void write_file(const std::string& path, const std::string& text) {
  OutputFile f(path);
  f.stream() << text;
  f.commit();
}

void install_file(const std::string& from, const std::string& path) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw OutputError("cannot write " + path + ": the drawn file " + from + " cannot be read");
  OutputFile f(path);
  if (in.peek() != std::char_traits<char>::eof()) f.stream() << in.rdbuf();
  f.commit();
}

void check_stdout() {
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!failed) return;
  // The failed write's errno may have been overwritten since: a write of one byte tells again.
  errno = 0;
  const bool again = ::write(STDOUT_FILENO, "\n", 1) != 1;
  throw OutputError(cannot_write("stdout", again ? errno : 0));
}

}  // namespace stickslip::cli

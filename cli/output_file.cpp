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

// The file the path names, its last component's symbolic links followed: the rename then replaces
// the link's target and the link stays (as a shell's `>` leaves it). Links in the directories do
// not matter, the temporary being beside the target.
std::string followed(const std::string& path) {
  fs::path p(path);
  std::error_code ec;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40) throw OutputError(cannot_write(path, ELOOP));  // the kernel's own limit
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw OutputError(cannot_write(path, ec.value()));
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  return p.string();
}

// Whether an existing regular file may not be written: a rename would replace it all the same.
// The mode's write bits decide as well as access(), since for root access() grants W_OK on a
// file of mode 444.
bool read_only(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  return (st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0 || ::access(path.c_str(), W_OK) != 0;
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
  target_ = followed(path_);
  if (read_only(target_)) throw OutputError("cannot write " + path_ + ": it is read-only");
  if (!written_in_place(target_)) temp_ = temporary_beside(target_);
  errno = 0;
  out_.open(temp_.empty() ? target_ : temp_, std::ios::out | std::ios::trunc);
  if (!out_) throw OutputError(cannot_write(path_, errno));
  // A replaced file keeps its permissions.
  struct stat st {};
  if (!temp_.empty() && ::stat(target_.c_str(), &st) == 0) ::chmod(temp_.c_str(), st.st_mode & 07777);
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
  if (!temp_.empty() && std::rename(temp_.c_str(), target_.c_str()) != 0) throw OutputError(cannot_write(path_, errno));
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

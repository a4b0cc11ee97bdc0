// Whole-file reading and atomic writing (file_io.hpp).
#include "model/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "uavrelay/scenario.hpp"

namespace uavrelay::file_io {

std::string read_text_file(const std::string& path) {
  struct stat info {};
  // A folder opens fine as an ifstream on Linux and then reads as empty text ("truncated
  // file?"), so it is named for what it is before reading.
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
    throw InputError({{path, "is a folder, not a file"}});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({{path, std::string("cannot open file for reading: ") + std::strerror(errno)}});
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError({{path, "error while reading the file"}});
  return buffer.str();
}

void write_file_atomic(const std::string& given_path, const std::string& text, bool sync) {
  // Through a symbolic link, the file it points to is replaced (not the link itself).
  std::string path = given_path;
  struct stat link_info {};
  if (::lstat(given_path.c_str(), &link_info) == 0 && S_ISLNK(link_info.st_mode)) {
    std::error_code ec;
    const std::filesystem::path target = std::filesystem::weakly_canonical(given_path, ec);
    if (!ec) path = target.string();
  }
  struct stat info {};
  const bool exists = ::stat(path.c_str(), &info) == 0;
  if (exists && S_ISDIR(info.st_mode)) throw IoError(path, "is a folder, not a file: cannot write it");
  // A device or a pipe (/dev/stdout, /dev/null, a FIFO) is written in place: renaming a file
  // over it would replace the device itself.
  const bool in_place = exists && !S_ISREG(info.st_mode);
  const std::string tmp = in_place ? path : path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path, std::string("cannot open file for writing: ") + std::strerror(errno));
  auto fail = [&](const std::string& what, int err) {
    if (in_place) throw IoError(path, what + ": " + std::strerror(err));
    ::unlink(tmp.c_str());
    throw IoError(path, what + ": " + std::strerror(err) + " (the previous file, if any, is unchanged)");
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("error while writing", err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (sync && !in_place && ::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail("error while writing (fsync)", err);
  }
  // A delayed write error (NFS, a full disk) may only show at close.
  if (::close(fd) != 0) fail("error while writing (close)", errno);
  if (in_place) return;
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("cannot rename the temporary file", errno);
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace uavrelay::file_io

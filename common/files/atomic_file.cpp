#include "common/files/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace farsight::files {
namespace {

std::string systemError(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

Status writeAll(int fd, std::string_view bytes, const std::string& path) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return makeError(systemError("cannot write", path));
    }
    done += static_cast<std::size_t>(n);
  }
  return okStatus();
}

}  // namespace

Status writeFileAtomic(const std::string& path, std::string_view bytes) {
  const std::filesystem::path target(path);
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return makeError(systemError("cannot create", tmp));
  Status st = writeAll(fd, bytes, tmp);
  if (st && ::fsync(fd) != 0) st = makeError(systemError("cannot fsync", tmp));
  if (::close(fd) != 0 && st) st = makeError(systemError("cannot close", tmp));
  if (!st) {
    ::unlink(tmp.c_str());
    return st;
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const Status err = makeError(systemError("cannot rename " + tmp + " to", path));
    ::unlink(tmp.c_str());
    return err;
  }
  // The rename itself is durable once the directory is synced.
  const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return makeError(systemError("cannot open directory", dir));
  const bool synced = ::fsync(dfd) == 0;
  ::close(dfd);
  if (!synced) return makeError(systemError("cannot fsync directory", dir));
  return okStatus();
}

}  // namespace farsight::files

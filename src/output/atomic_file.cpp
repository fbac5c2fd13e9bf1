#include "vbi/output/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>
#include <algorithm>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace vbi {

void write_file_atomically(const std::filesystem::path& path, std::string_view content, Durability durability) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string temp = (dir / ("." + path.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) throw std::runtime_error(fmt::format("cannot create a file in {}: {}", dir.string(), std::strerror(errno)));
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), std::strerror(err)));
    }
    written += static_cast<std::size_t>(n);
  }
  ::fchmod(fd, 0644);
  if ((durability == Durability::Flushed && ::fsync(fd) != 0) || ::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), std::strerror(err)));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw std::runtime_error(fmt::format("cannot rename into {}: {}", path.string(), std::strerror(err)));
  }
}

void flush_files(const std::vector<std::filesystem::path>& files) {
  // In batches (a sweep may have written 10^6 records, more than a process may hold open):
  // writeback started for the whole batch first, then waited for file by file, so that the
  // waits overlap. Then each directory they were renamed into.
  constexpr std::size_t batch = 256;
  const auto fail = [](const std::filesystem::path& p, int err) {
    throw std::runtime_error(fmt::format("cannot flush {}: {}", p.string(), std::strerror(err)));
  };
  std::set<std::filesystem::path> dirs;
  std::vector<int> fds;
  for (std::size_t start = 0; start < files.size(); start += batch) {
    const std::size_t stop = std::min(files.size(), start + batch);
    fds.clear();
    int error = 0;
    std::size_t failed = 0;
    for (std::size_t i = start; i < stop; ++i) {
      const int fd = ::open(files[i].c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) {
        error = errno;
        failed = i;
        break;
      }
      ::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
      fds.push_back(fd);
      dirs.insert(files[i].has_parent_path() ? files[i].parent_path() : ".");
    }
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (::fdatasync(fds[k]) != 0 && error == 0) {
        error = errno;
        failed = start + k;
      }
      ::close(fds[k]);
    }
    if (error != 0) fail(files[failed], error);
  }
  for (const auto& d : dirs) {
    const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) fail(d, errno);
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) fail(d, err);
  }
}

}  // namespace vbi

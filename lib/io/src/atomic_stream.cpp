#include "atomic_stream.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace es::io::detail {

AtomicStream::AtomicStream(std::filesystem::path target) : target_(std::move(target)) {
  const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::filesystem::create_directories(dir);
  tmp_ = (dir / ("." + target_.filename().string() + ".tmp.XXXXXX")).string();
  fd_ = mkstemp(tmp_.data());
  if (fd_ < 0) {
    throw std::runtime_error("cannot create a temporary file beside " + target_.string() + ": " + std::strerror(errno));
  }
}

AtomicStream::~AtomicStream() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicStream::write(const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd_, bytes + written, size - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + target_.string() + ": " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
}

void AtomicStream::write_at(std::size_t offset, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::pwrite(fd_, bytes + written, size - written, static_cast<off_t>(offset + written));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + target_.string() + ": " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
}

void AtomicStream::commit() {
  ::fchmod(fd_, 0644);
  const bool flushed = ::fsync(fd_) == 0;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  if (!flushed || !closed) {
    ::unlink(tmp_.c_str());
    throw std::runtime_error("cannot flush " + target_.string() + ": " + std::strerror(errno));
  }
  if (std::rename(tmp_.c_str(), target_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw std::runtime_error("cannot rename into " + target_.string() + ": " + reason);
  }
}

}  // namespace es::io::detail

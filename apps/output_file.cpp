#include "output_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace backsub::cli {
namespace {

std::runtime_error ioError(const std::string& what, const std::string& path, int err) {
  return std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  const std::size_t slash = path_.rfind('/');
  const std::string dir = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  // A hidden name with the pid, created exclusively, so concurrent runs never share one.
  for (int attempt = 0; attempt < 100 && !file_; ++attempt) {
    tempPath_ = dir + "." + base + ".tmp." + std::to_string(::getpid()) +
                (attempt ? "." + std::to_string(attempt) : "");
    const int fd = ::open(tempPath_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      throw ioError("cannot create output file", path_, errno);
    }
    file_ = ::fdopen(fd, "w");
    if (!file_) {
      const int err = errno;
      ::close(fd);
      ::unlink(tempPath_.c_str());
      throw ioError("cannot create output file", path_, err);
    }
  }
  if (!file_) throw std::runtime_error(path_ + ": cannot create a temporary output file");
}

AtomicOutputFile::~AtomicOutputFile() {
  if (file_) std::fclose(file_);
  if (!committed_) ::unlink(tempPath_.c_str());
}

void AtomicOutputFile::write(std::string_view text) {
  if (!file_) throw std::logic_error("write after close: " + path_);
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw ioError("cannot write output file", path_, errno);
  }
}

void AtomicOutputFile::close() {
  if (!file_) return;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_);
  const int err = errno;
  const bool closeFailed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || closeFailed) throw ioError("cannot write output file", path_, err);
}

void AtomicOutputFile::commit() {
  close();
  if (std::rename(tempPath_.c_str(), path_.c_str()) != 0) {
    throw ioError("cannot write output file", path_, errno);
  }
  committed_ = true;
}

}  // namespace backsub::cli

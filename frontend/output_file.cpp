#include "output_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include <backsub/errors.h>

#include "usage_error.h"

namespace backsub::cli {
namespace {

struct FreeDeleter {
  void operator()(char* p) const { std::free(p); }
};
struct DirCloser {
  void operator()(DIR* d) const { ::closedir(d); }
};

std::runtime_error ioError(const std::string& what, const std::string& path, int err) {
  return std::runtime_error(path + ": " + what + ": " + std::strerror(err));
}

std::pair<std::string, std::string> splitFolder(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return {".", path};
  return {slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1)};
}

// The path itself, or for a symbolic link to a regular file the file's real path, so that the
// temporary is made in the folder where the rename happens and the link stays a link.
std::string followLink(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(path + ": is a symbolic link to nothing that can be written (" +
                     std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) return path;  // a device or FIFO is opened through the link
  const std::unique_ptr<char, FreeDeleter> real(::realpath(path.c_str(), nullptr));
  if (!real) throw ioError("cannot follow symbolic link", path, errno);
  return real.get();
}

constexpr const char* kTempPrefix = ".backsub-";
constexpr const char* kTempSuffix = ".tmp";

std::string tempName(const std::string& folder, long pid, int serial) {
  return folder + "/" + kTempPrefix + std::to_string(pid) + "-" + std::to_string(serial) +
         kTempSuffix;
}

// Removes temporaries that a killed run (SIGKILL, power loss) left in `folder`: names of this
// program's form whose process no longer exists.
void sweepStaleTemporaries(const std::string& folder) {
  const std::unique_ptr<DIR, DirCloser> dir(::opendir(folder.c_str()));
  if (!dir) return;
  const std::string prefix = kTempPrefix;
  while (const dirent* entry = ::readdir(dir.get())) {
    const std::string name = entry->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid <= 0 || *end != '-' || name.size() < 4 ||
        name.compare(name.size() - 4, 4, kTempSuffix) != 0) {
      continue;
    }
    if (pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      ::unlink((folder + "/" + name).c_str());
    }
  }
}

int nextSerial() {
  static int serial = 0;
  return serial++;
}

}  // namespace

std::optional<FileIdentity> fileIdentity(const std::string& path) {
  std::string target;
  try {
    target = followLink(path);
  } catch (const InputError&) {
    target = path;  // a dangling link is still one name in one folder
  }
  const auto [folder, name] = splitFolder(target);
  struct stat st;
  if (::stat(folder.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{st.st_dev, st.st_ino, name};
}

bool sameFile(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return false;
  const std::optional<FileIdentity> ia = fileIdentity(a), ib = fileIdentity(b);
  if (ia && ib && *ia == *ib) return true;
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino && S_ISREG(sa.st_mode);
  }
  return (ia && ib) ? false : a == b;
}

void refuseOverlappingFiles(std::initializer_list<NamedPath> outputs, std::initializer_list<NamedPath> inputs) {
  for (auto out = outputs.begin(); out != outputs.end(); ++out) {
    if (out->path.empty()) continue;
    for (auto other = outputs.begin(); other != out; ++other) {
      if (!other->path.empty() && sameFile(out->path, other->path)) {
        throw UsageError(std::string(other->name) + " and " + out->name + " name the same file ('" +
                         other->path + "', '" + out->path + "')");
      }
    }
    for (const NamedPath& in : inputs) {
      if (!in.path.empty() && sameFile(out->path, in.path)) {
        throw UsageError(std::string(out->name) + " would overwrite " + in.name + " '" + in.path +
                         "', an input of this command");
      }
    }
  }
}

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  target_ = followLink(path_);
  folder_ = splitFolder(target_).first;
  struct stat st;
  if (::stat(target_.c_str(), &st) != 0) {
    if (errno != ENOENT) throw ioError("cannot create output file", path_, errno);
    openTemporary(folder_, std::nullopt);
    return;
  }
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    // Replacing a device node by a regular file would break it (as root, /dev/null itself).
    const int fd = ::open(target_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) throw ioError("cannot open output", path_, errno);
    file_ = ::fdopen(fd, "w");
    if (!file_) {
      const int err = errno;
      ::close(fd);
      throw ioError("cannot open output", path_, err);
    }
    direct_ = true;
    return;
  }
  if (S_ISDIR(st.st_mode)) throw InputError(path_ + ": is a directory");
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path_ + ": is neither a regular file nor a character device or FIFO");
  }
  // access() is true for root whatever the mode, so a file nobody may write counts as read-only.
  if ((st.st_mode & 0222) == 0 || ::access(target_.c_str(), W_OK) != 0) {
    throw InputError(path_ + ": is read-only; not replacing it");
  }
  openTemporary(folder_, st.st_mode & 07777);
}

void AtomicOutputFile::openTemporary(const std::string& folder, std::optional<mode_t> keepMode) {
  const mode_t mode = keepMode ? *keepMode : 0666;  // a new file gets the umask, as any other
  sweepStaleTemporaries(folder);
  int fd = -1;
  // An unnamed file needs /proc/self/fd to be given a name later (linkat without privileges).
  if (::access("/proc/self/fd", X_OK) == 0) {
    fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, mode);
  }
  if (fd < 0) {
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
      tempPath_ = tempName(folder, ::getpid(), nextSerial());
      fd = ::open(tempPath_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
      if (fd < 0 && errno != EEXIST) throw ioError("cannot create output file", path_, errno);
    }
    if (fd < 0) throw std::runtime_error(path_ + ": cannot create a temporary output file");
  }
  // An existing file's mode is kept exactly, whatever the umask.
  if (keepMode && ::fchmod(fd, mode) != 0) {
    const int err = errno;
    ::close(fd);
    if (!tempPath_.empty()) ::unlink(tempPath_.c_str());
    throw ioError("cannot set the mode of output file", path_, err);
  }
  file_ = ::fdopen(fd, "w");
  if (!file_) {
    const int err = errno;
    ::close(fd);
    if (!tempPath_.empty()) ::unlink(tempPath_.c_str());
    throw ioError("cannot create output file", path_, err);
  }
  if (tempPath_.empty()) fd_ = fd;
}

AtomicOutputFile::~AtomicOutputFile() {
  if (file_) std::fclose(file_);
  if (!committed_ && !tempPath_.empty()) ::unlink(tempPath_.c_str());
}

void AtomicOutputFile::write(std::string_view text) {
  if (!file_) throw std::logic_error("write after close: " + path_);
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw ioError("cannot write output file", path_, errno);
  }
}

void AtomicOutputFile::nameTemporary() {
  const std::string procPath = "/proc/self/fd/" + std::to_string(fd_);
  for (int attempt = 0; attempt < 100; ++attempt) {
    tempPath_ = tempName(folder_, ::getpid(), nextSerial());
    if (::linkat(AT_FDCWD, procPath.c_str(), AT_FDCWD, tempPath_.c_str(), AT_SYMLINK_FOLLOW) == 0) {
      fd_ = -1;
      return;
    }
    if (errno != EEXIST) break;
  }
  const int err = errno;
  tempPath_.clear();
  throw ioError("cannot name the temporary output file", path_, err);
}

void AtomicOutputFile::close() {
  if (!file_) return;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_);
  int err = errno;
  if (!failed && fd_ >= 0) {
    try {
      nameTemporary();
    } catch (...) {
      std::fclose(file_);
      file_ = nullptr;
      throw;
    }
  }
  const bool closeFailed = std::fclose(file_) != 0;
  if (closeFailed && !failed) err = errno;
  file_ = nullptr;
  if (failed || closeFailed) throw ioError("cannot write output file", path_, err);
}

void AtomicOutputFile::commitAll(std::initializer_list<AtomicOutputFile*> files) {
  for (AtomicOutputFile* f : files) {
    if (f) f->close();
  }
  // One lock per folder, taken in (device, inode) order so that two runs cannot deadlock.
  struct Lock {
    dev_t dev;
    ino_t ino;
    int fd;
  };
  std::vector<Lock> locks;
  for (AtomicOutputFile* f : files) {
    if (!f || f->direct_) continue;
    const int fd = ::open(f->folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    struct stat st;
    if (fd < 0 || ::fstat(fd, &st) != 0) {
      if (fd >= 0) ::close(fd);
      continue;  // renaming will report the problem
    }
    locks.push_back({st.st_dev, st.st_ino, fd});
  }
  std::sort(locks.begin(), locks.end(), [](const Lock& a, const Lock& b) {
    return std::tie(a.dev, a.ino) < std::tie(b.dev, b.ino);
  });
  for (std::size_t i = 0; i < locks.size(); ++i) {
    const bool repeat = i > 0 && locks[i].dev == locks[i - 1].dev && locks[i].ino == locks[i - 1].ino;
    // A file system without flock (some network ones) still gets the renames, unserialised.
    if (!repeat) ::flock(locks[i].fd, LOCK_EX);
  }
  int err = 0;
  const AtomicOutputFile* failed = nullptr;
  for (AtomicOutputFile* f : files) {
    if (!f || failed) continue;
    if (!f->direct_ && std::rename(f->tempPath_.c_str(), f->target_.c_str()) != 0) {
      err = errno;
      failed = f;
      continue;
    }
    f->committed_ = true;
  }
  for (const Lock& lock : locks) ::close(lock.fd);  // closing releases the lock
  if (failed) throw ioError("cannot write output file", failed->path_, err);
}

}  // namespace backsub::cli

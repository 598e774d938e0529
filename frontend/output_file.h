#pragma once
// Output files that appear only when complete and never replace what they should not.
//
// A regular file (new, or existing and writable) is written to an unnamed temporary file in the
// target's folder (O_TMPFILE; a hidden ".backsub-PID-N.tmp" where the file system lacks it),
// given a name only once complete, and renamed onto the target, keeping an existing file's mode.
// A character device or FIFO (/dev/null, /dev/stdout, a named pipe) is written directly, as it
// cannot be replaced. A symbolic link is followed to what it names. Anything else (a directory,
// socket, block device, dangling link) and a read-only file are refused with an InputError.

#include <sys/types.h>

#include <cstdio>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace backsub::cli {

// Which directory entry a path names once symbolic links are followed: (device and inode of its
// folder, name). Two paths with the same identity are one file, however they are spelt, whether
// or not it exists yet. Empty when the folder does not exist (nothing can be written there).
struct FileIdentity {
  dev_t folderDevice;
  ino_t folderInode;
  std::string name;
  bool operator==(const FileIdentity& o) const {
    return folderDevice == o.folderDevice && folderInode == o.folderInode && name == o.name;
  }
};
std::optional<FileIdentity> fileIdentity(const std::string& path);

// Whether two paths name one file: the same directory entry (fileIdentity), or, for existing
// files, the same device and inode (a hard link). "-" (standard input) names no file.
bool sameFile(const std::string& a, const std::string& b);

// A command's file arguments, by option ("--out") or role ("the scenario") and path.
struct NamedPath {
  const char* name;
  const std::string& path;
};
// Throws UsageError when an output names the same file as an input or as another output, however
// spelt or linked: no command may replace what it reads, or write one file twice. Empty paths are
// not given and skipped.
void refuseOverlappingFiles(std::initializer_list<NamedPath> outputs, std::initializer_list<NamedPath> inputs);

class AtomicOutputFile {
 public:
  // Checks the target and creates the temporary file (or opens the device). Throws InputError
  // for a target that must not be written, std::runtime_error when the system refuses.
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();  // removes the temporary file unless committed
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  void write(std::string_view text);
  // Flushes, checks for write errors and closes; a regular file is then complete under its
  // temporary name.
  void close();
  // close()s each file, then renames them all onto their targets while holding an exclusive
  // flock on each target folder, so that concurrent runs on the same outputs leave a set that
  // comes from one run. Null entries are skipped.
  static void commitAll(std::initializer_list<AtomicOutputFile*> files);
  const std::string& path() const { return path_; }

 private:
  void openTemporary(const std::string& folder, std::optional<mode_t> keepMode);
  void nameTemporary();

  std::string path_;      // as given (for messages)
  std::string target_;    // after following symbolic links
  std::string folder_;    // the target's folder, "." for a bare name
  std::string tempPath_;  // the temporary's name once it has one
  int fd_ = -1;           // an unnamed temporary, until nameTemporary()
  std::FILE* file_ = nullptr;
  bool direct_ = false;   // a device or FIFO: written in place, nothing to rename
  bool committed_ = false;
};

}  // namespace backsub::cli

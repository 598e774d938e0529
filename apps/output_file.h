#pragma once
// An output file that appears only when complete: written under a temporary name in the target's
// folder (so the final rename stays on one file system and is atomic) and removed on any failure.

#include <cstdio>
#include <string>
#include <string_view>

namespace backsub::cli {

class AtomicOutputFile {
 public:
  // Creates the temporary file; throws std::runtime_error when it cannot.
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();  // removes the temporary file unless committed
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  void write(std::string_view text);
  // Flushes and closes, checking for write errors; the file is still under its temporary name.
  void close();
  // close() if needed, then renames onto the target path. Throws std::runtime_error on failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tempPath_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace backsub::cli

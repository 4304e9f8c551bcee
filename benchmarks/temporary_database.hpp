// A results database file in the temporary folder for one benchmark: removed,
// with its -wal and -shm companions, before use and afterwards.
#pragma once

#include <filesystem>
#include <string>

namespace deburr {

class TemporaryDatabase {
 public:
  explicit TemporaryDatabase(const std::string& name)
      : path_((std::filesystem::temp_directory_path() / name).string()) {
    remove();
  }
  ~TemporaryDatabase() { remove(); }
  TemporaryDatabase(const TemporaryDatabase&) = delete;
  TemporaryDatabase& operator=(const TemporaryDatabase&) = delete;

  const std::string& path() const { return path_; }

  // Deletes the file and its companions, for a fresh start.
  void remove() const {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix);
  }

 private:
  std::string path_;
};

}  // namespace deburr

#pragma once
// Temporary files for tests: Remember(path) registers a path that is removed when the
// test process exits.
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace dip_test {

inline std::string Remember(const std::string& path) {
  struct TempFiles {
    std::vector<std::string> paths;
    ~TempFiles() {
      std::error_code ignored;
      for (const std::string& p : paths) std::filesystem::remove(p, ignored);
    }
  };
  static TempFiles files;
  files.paths.push_back(path);
  return path;
}

}  // namespace dip_test

// Paths of repository files used by tests.
#pragma once

#include <filesystem>
#include <string>

namespace screener::testing {

// `relative` under the source tree. The tree's absolute path is compiled
// into one file (test_paths.cpp), not into every test, so that a clone in
// another directory recompiles one file (ccache hits the rest).
std::string SourcePath(const std::string& relative);

// A fresh, empty directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "screener-test-XXXXXX").string();
    path_ = mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace screener::testing

#pragma once
// A scratch directory for one test: created under $TMPDIR (or /tmp) and
// removed with everything in it when the object goes out of scope. Tests
// write their map/parameter files here, never into the repository.

#include <stdlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tag_amcl {
namespace testing {

class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/tag_amcl_test_XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (!mkdtemp(buffer.data())) throw std::runtime_error("TempDir: mkdtemp failed for " + pattern);
    path_ = buffer.data();
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

  // Writes `content` to `name` (relative to the directory); returns the full path.
  std::string writeText(const std::string& name, const std::string& content) const {
    const std::string full = file(name);
    std::ofstream out(full, std::ios::binary);
    out << content;
    if (!out) throw std::runtime_error("TempDir: cannot write " + full);
    return full;
  }

  // Writes a binary 8-bit PGM (P5). `pixels` row-major, row 0 = top row.
  std::string writePgm(const std::string& name, int width, int height,
                       const std::vector<uint8_t>& pixels) const {
    if (pixels.size() != static_cast<size_t>(width) * height) {
      throw std::invalid_argument("TempDir::writePgm: pixel count does not match the size");
    }
    std::string content = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
    content.append(pixels.begin(), pixels.end());
    return writeText(name, content);
  }

 private:
  std::string path_;
};

}  // namespace testing
}  // namespace tag_amcl

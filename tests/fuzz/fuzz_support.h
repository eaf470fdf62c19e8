#pragma once
// Helpers shared by the fuzz targets (see tests/fuzz/README.md).

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

namespace sonarslam::fuzz
{
/// The fuzzer's bytes as a string (they may hold any byte, NUL included).
inline std::string textOf(const std::uint8_t* data, std::size_t size)
{
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A documented error the target caught (a handled input, not a finding). Printed to stderr
/// when SONARSLAM_FUZZ_VERBOSE is set, to check what a corpus file exercises.
void handled(const std::exception& error);

/// A file in the temporary directory holding given bytes, removed when it goes out of scope.
/// The name carries the process id and `tag`, so parallel fuzzing jobs do not collide.
class TempFile
{
 public:
  TempFile(const std::string& tag, const std::string& bytes);
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace sonarslam::fuzz

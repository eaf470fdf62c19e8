#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace sonarslam::fuzz
{
void handled(const std::exception& error)
{
  static const bool verbose = std::getenv("SONARSLAM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "handled: %s\n", error.what());
}

TempFile::TempFile(const std::string& tag, const std::string& bytes)
{
  path_ = (std::filesystem::temp_directory_path() /
           ("sonarslam_fuzz_" + std::to_string(::getpid()) + "_" + tag))
              .string();
  std::FILE* f = std::fopen(path_.c_str(), "wb");
  if (!f) throw std::logic_error("fuzz: cannot create " + path_);  // not a finding: setup
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok) throw std::logic_error("fuzz: cannot write " + path_);
}

TempFile::~TempFile() { std::remove(path_.c_str()); }

}  // namespace sonarslam::fuzz

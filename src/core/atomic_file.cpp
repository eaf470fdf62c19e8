#include <sonarslam/core/atomic_file.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace sonarslam
{
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporaryPath)>& write)
{
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path temporary =
      target.parent_path() /
      ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  try
  {
    write(temporary.string());
    fs::rename(temporary, target);
  }
  catch (...)
  {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

void writeTextFileAtomically(const std::string& path, const std::string& contents)
{
  writeFileAtomically(path, [&](const std::string& temporaryPath) {
    std::ofstream out(temporaryPath, std::ios::binary);
    if (!out) throw std::runtime_error("cannot open '" + temporaryPath + "' for writing");
    out << contents;
    out.close();
    if (!out) throw std::runtime_error("failed writing '" + path + "'");
  });
}

}  // namespace sonarslam

#include <sonarslam/results/row_file.h>

#include <filesystem>
#include <stdexcept>
#include <thread>
#include <functional>
#include <unistd.h>

namespace sonarslam::results
{
namespace fs = std::filesystem;

RowFile::RowFile(std::string path, bool flushEveryLine) : path_(std::move(path)), flush_(flushEveryLine)
{
  // A name of its own per process and thread: concurrent runs never share a temporary file.
  const fs::path target(path_);
  temporary_ = (target.parent_path() /
                ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()) + "." +
                 std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()))))
                   .string();
  out_.open(temporary_, std::ios::binary);
  if (!out_) throw std::runtime_error("cannot open '" + temporary_ + "' for writing " + path_);
}

RowFile::~RowFile()
{
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  fs::remove(temporary_, ignored);
}

void RowFile::line(const std::string& text)
{
  out_ << text;
  if (flush_) out_.flush();
  if (!out_) throw std::runtime_error("failed writing '" + path_ + "'");
}

void RowFile::commit()
{
  if (committed_) return;  // a second commit has nothing left to do
  out_.close();
  if (!out_) throw std::runtime_error("failed writing '" + path_ + "'");
  fs::rename(temporary_, path_);
  committed_ = true;
}

}  // namespace sonarslam::results

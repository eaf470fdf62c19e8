#pragma once
/// A text file written row by row as results arrive, and complete or absent: rows go to a
/// temporary file in the target's folder, renamed onto the target by commit(). A RowFile
/// destroyed without commit() removes its temporary file and leaves the target as it was.

#include <fstream>
#include <string>

namespace sonarslam::results
{
class RowFile
{
 public:
  /// Opens the temporary file; throws std::runtime_error naming `path` when it cannot.
  /// With `flushEveryLine`, every line() reaches the file at once (a follower can tail it).
  explicit RowFile(std::string path, bool flushEveryLine = false);
  ~RowFile();
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;

  /// Appends `text` (one or more whole lines).
  void line(const std::string& text);
  /// Closes the temporary file and renames it onto the target; throws naming the file. Once
  /// committed, later calls do nothing.
  void commit();
  const std::string& path() const { return path_; }
  /// Where the rows go until commit().
  const std::string& temporaryPath() const { return temporary_; }

 private:
  std::string path_, temporary_;
  std::ofstream out_;
  bool flush_ = false, committed_ = false;
};

}  // namespace sonarslam::results

#pragma once
/// The logs of a batch: rawlog files, folders searched recursively, and manifests.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace sonarslam::batch
{
/// A batch's input, options or shard records are unusable; raised before any job starts.
/// The message names the path, the manifest line or the option and what is wrong with it.
struct BatchInputError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// One rawlog of the batch.
struct LogInput
{
  std::string path;  ///< As found (a folder's or manifest's path joined with the entry).
  std::string name;  ///< Stable name of its result folders: the file name without .rawlog(.gz),
                     ///< preceded by parent folders only where two logs would share it.
  std::uintmax_t size = 0;  ///< Bytes of the file.
};

/// Expands the batch inputs into the sorted list of logs (by name):
///   - a file is one log (it must be a non-empty regular file);
///   - a folder gives every *.rawlog and *.rawlog.gz beneath it (recursively); none is an error;
///   - `@list.txt` reads a manifest: one path per line, relative to the manifest's folder
///     unless absolute, naming a file or a folder as above; blank lines and lines starting
///     with # are skipped.
/// A path listed twice (by any route) is one log. Throws BatchInputError naming the input (and
/// the manifest line) that does not exist or holds no rawlog.
std::vector<LogInput> expandInputs(const std::vector<std::string>& inputs);

/// True for a file name ending in .rawlog or .rawlog.gz.
bool isRawlogName(const std::string& fileName);

/// 64-bit FNV-1a hash of a file's bytes, as 16 hex digits (the completion records' identity of
/// an input). Throws std::runtime_error naming the file when it cannot be read.
std::string fileHash(const std::string& path);

/// 64-bit FNV-1a hash of a text, as 16 hex digits.
std::string textHash(const std::string& text);

}  // namespace sonarslam::batch

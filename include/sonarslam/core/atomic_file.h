#pragma once
/// Outputs are written completely or not at all.

#include <functional>
#include <string>

namespace sonarslam
{
/// Calls `write(temporaryPath)`, then renames the temporary file onto `path`. If `write`
/// throws, the temporary file is removed and `path` is left as it was. The temporary file sits
/// in the same folder, so the rename is atomic on POSIX file systems.
void writeFileAtomically(const std::string& path,
                         const std::function<void(const std::string& temporaryPath)>& write);

/// Writes `contents` to `path` atomically; throws std::runtime_error naming the file on failure.
void writeTextFileAtomically(const std::string& path, const std::string& contents);

}  // namespace sonarslam

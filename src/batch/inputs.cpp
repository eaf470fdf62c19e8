// Expanding the batch inputs (files, folders, manifests) into the sorted list of logs.

#include <sonarslam/batch/inputs.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace sonarslam::batch
{
namespace
{
constexpr std::uint64_t kFnvOffset = 14695981039346656037ull, kFnvPrime = 1099511628211ull;

std::uint64_t fnv1a(std::uint64_t hash, const char* data, std::size_t size)
{
  for (std::size_t i = 0; i < size; ++i)
  {
    hash ^= static_cast<unsigned char>(data[i]);
    hash *= kFnvPrime;
  }
  return hash;
}

std::string hex16(std::uint64_t value)
{
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

bool endsWith(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// The file name without .rawlog / .rawlog.gz (or without its last extension otherwise).
std::string stemOf(const fs::path& path)
{
  std::string name = path.filename().string();
  for (const char* suffix : {".rawlog.gz", ".rawlog", ".gz"})
    if (endsWith(name, suffix) && name.size() > std::string(suffix).size())
      return name.substr(0, name.size() - std::string(suffix).size());
  return path.stem().string();
}

/// Characters that are safe in a folder name everywhere; others become '_'.
std::string safeName(const std::string& text)
{
  std::string out = text;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  return out.empty() ? "_" : out;
}

struct Collector
{
  std::vector<fs::path> files;
  std::set<std::string> seen;  ///< Canonical paths already listed.

  void addFile(const fs::path& path)
  {
    std::error_code error;
    const fs::path canonical = fs::weakly_canonical(path, error);
    if (seen.insert((error ? path : canonical).string()).second) files.push_back(path);
  }

  /// Adds `path` (a file or a folder); `origin` names where it came from for messages.
  void add(const fs::path& path, const std::string& origin)
  {
    std::error_code error;
    const auto status = fs::status(path, error);
    if (error || !fs::exists(status)) throw BatchInputError(origin + " does not exist");
    if (fs::is_directory(status))
    {
      std::vector<fs::path> found;
      for (auto it = fs::recursive_directory_iterator(
               path, fs::directory_options::follow_directory_symlink |
                         fs::directory_options::skip_permission_denied);
           it != fs::recursive_directory_iterator(); ++it)
        if (it->is_regular_file() && isRawlogName(it->path().filename().string()))
          found.push_back(it->path());
      if (found.empty())
        throw BatchInputError(origin + " is a folder that holds no *.rawlog or *.rawlog.gz file");
      std::sort(found.begin(), found.end());
      for (const auto& file : found) addFile(file);
      return;
    }
    if (!fs::is_regular_file(status)) throw BatchInputError(origin + " is not a file or folder");
    if (fs::file_size(path) == 0) throw BatchInputError(origin + " is empty: not a rawlog");
    addFile(path);
  }

  void addManifest(const std::string& manifest)
  {
    std::ifstream in(manifest);
    if (!in) throw BatchInputError("manifest " + manifest + " does not exist or cannot be read");
    const fs::path base = fs::path(manifest).parent_path();
    std::string line;
    std::size_t entries = 0;
    for (int number = 1; std::getline(in, line); ++number)
    {
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const auto last = line.find_last_not_of(" \t\r");
      const fs::path entry = line.substr(first, last - first + 1);
      add(entry.is_absolute() ? entry : base / entry,
          manifest + ":" + std::to_string(number) + ": '" + entry.string() + "'");
      ++entries;
    }
    if (entries == 0) throw BatchInputError("manifest " + manifest + " lists no path");
  }
};

/// Names from the last `depth` components of the path (stem last), joined by '-'.
std::string nameAtDepth(const fs::path& path, std::size_t depth)
{
  std::string name = safeName(stemOf(path));
  fs::path parent = fs::absolute(path).parent_path();
  for (std::size_t d = 1; d < depth && !parent.filename().empty(); ++d)
  {
    name = safeName(parent.filename().string()) + "-" + name;
    parent = parent.parent_path();
  }
  return name;
}
}  // namespace

bool isRawlogName(const std::string& fileName)
{
  return endsWith(fileName, ".rawlog") || endsWith(fileName, ".rawlog.gz");
}

std::string textHash(const std::string& text)
{
  return hex16(fnv1a(kFnvOffset, text.data(), text.size()));
}

std::string fileHash(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  std::uint64_t hash = kFnvOffset;
  std::vector<char> buffer(1 << 20);
  while (in)
  {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    hash = fnv1a(hash, buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return hex16(hash);
}

std::vector<LogInput> expandInputs(const std::vector<std::string>& inputs)
{
  if (inputs.empty()) throw BatchInputError("no input: give rawlog files, folders or @manifest");
  Collector collector;
  for (const auto& input : inputs)
  {
    if (!input.empty() && input[0] == '@')
      collector.addManifest(input.substr(1));
    else
      collector.add(input, "input " + input);
  }
  // Stable names: the stem alone, with parent folders prepended only where names clash.
  std::vector<std::size_t> depth(collector.files.size(), 1);
  std::vector<std::string> names(collector.files.size());
  for (bool clash = true; clash;)
  {
    clash = false;
    std::map<std::string, std::vector<std::size_t>> byName;
    for (std::size_t i = 0; i < names.size(); ++i)
      byName[names[i] = nameAtDepth(collector.files[i], depth[i])].push_back(i);
    for (const auto& [name, members] : byName)
      if (members.size() > 1)
        for (std::size_t i : members)
        {
          const auto before = nameAtDepth(collector.files[i], depth[i]);
          if (nameAtDepth(collector.files[i], depth[i] + 1) != before)
          {
            ++depth[i];
            clash = true;
          }
        }
  }
  std::vector<LogInput> logs;
  std::set<std::string> used;
  for (std::size_t i = 0; i < names.size(); ++i)
  {
    std::string name = names[i];
    // Paths that still clash at the root (a/x.rawlog and a/x.rawlog.gz): number them.
    for (int n = 2; !used.insert(name).second; ++n) name = names[i] + "-" + std::to_string(n);
    logs.push_back({collector.files[i].string(), name, fs::file_size(collector.files[i])});
  }
  std::sort(logs.begin(), logs.end(),
            [](const LogInput& a, const LogInput& b) { return a.name < b.name; });
  return logs;
}

}  // namespace sonarslam::batch

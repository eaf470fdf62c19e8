// Expanding batch inputs: folders, manifests, names, and the errors for bad input.

#include "test_folder.h"

#include <sonarslam/batch/inputs.h>

using namespace sonarslam::batch;
using namespace sonarslam::batch::testing;
namespace fs = std::filesystem;

namespace
{
std::vector<std::string> namesOf(const std::vector<LogInput>& logs)
{
  std::vector<std::string> names;
  for (const auto& log : logs) names.push_back(log.name);
  return names;
}
}  // namespace

TEST(BatchInputs, FolderIsSearchedRecursivelyForRawlogsOnly)
{
  const auto dir = freshTestFolder();
  writeFile(dir / "logs/a.rawlog", "x");
  writeFile(dir / "logs/deep/er/b.rawlog.gz", "xy");
  writeFile(dir / "logs/notes.txt", "not a log");
  writeFile(dir / "logs/c.rawlog.bak", "not a log either");
  const auto logs = expandInputs({(dir / "logs").string()});
  // Two rawlogs, named by their stems, sorted; their sizes are their bytes.
  ASSERT_EQ(namesOf(logs), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(logs[0].size, 1u);
  EXPECT_EQ(logs[1].size, 2u);
}

TEST(BatchInputs, ManifestPathsAreRelativeToTheManifestAndCommentsSkipped)
{
  const auto dir = freshTestFolder();
  writeFile(dir / "data/one.rawlog", "1");
  writeFile(dir / "data/more/two.rawlog", "2");
  writeFile(dir / "lists/list.txt", "# the logs of Monday\n\n../data/one.rawlog\n  ../data/more  \n");
  const auto logs = expandInputs({"@" + (dir / "lists/list.txt").string()});
  EXPECT_EQ(namesOf(logs), (std::vector<std::string>{"one", "two"}));
}

TEST(BatchInputs, ALogListedTwiceIsOneLogAndClashingNamesTakeTheirFolder)
{
  const auto dir = freshTestFolder();
  writeFile(dir / "monday/run.rawlog", "1");
  writeFile(dir / "tuesday/run.rawlog", "22");
  writeFile(dir / "list.txt", "monday/run.rawlog\n");
  const auto logs = expandInputs({(dir / "monday/run.rawlog").string(), dir.string(),
                                  "@" + (dir / "list.txt").string()});
  // Three routes to monday/run.rawlog, one to tuesday's: two logs, their names prefixed by the
  // folder that tells them apart.
  EXPECT_EQ(namesOf(logs), (std::vector<std::string>{"monday-run", "tuesday-run"}));
}

TEST(BatchInputs, BadInputIsNamed)
{
  const auto dir = freshTestFolder();
  writeFile(dir / "empty/readme.txt", "no logs here");
  writeFile(dir / "zero.rawlog", "");
  writeFile(dir / "list.txt", "# header\nreal.rawlog\nmissing.rawlog\n");
  writeFile(dir / "real.rawlog", "r");
  writeFile(dir / "blank.txt", "# only a comment\n");
  EXPECT_NE(errorOf([&] { expandInputs({(dir / "nope.rawlog").string()}); })
                .find("nope.rawlog does not exist"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { expandInputs({(dir / "empty").string()}); })
                .find("holds no *.rawlog"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { expandInputs({(dir / "zero.rawlog").string()}); }).find("is empty"),
            std::string::npos);
  // The manifest's third line names nothing: the error gives file, line and entry.
  EXPECT_NE(errorOf([&] { expandInputs({"@" + (dir / "list.txt").string()}); })
                .find("list.txt:3: 'missing.rawlog' does not exist"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { expandInputs({"@" + (dir / "blank.txt").string()}); })
                .find("lists no path"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { expandInputs({"@" + (dir / "absent.txt").string()}); })
                .find("absent.txt does not exist"),
            std::string::npos);
}

TEST(BatchInputs, FileHashIsFnv1aOfTheBytes)
{
  const auto dir = freshTestFolder();
  writeFile(dir / "a", "a");
  // FNV-1a 64 of "" is its offset basis, of "a" the published test vector af63dc4c8601ec8c.
  EXPECT_EQ(textHash(""), "cbf29ce484222325");
  EXPECT_EQ(fileHash((dir / "a").string()), "af63dc4c8601ec8c");
}

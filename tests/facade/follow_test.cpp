// `sonarslam slam --follow` (issue 10, item 5) on a rawlog another thread is still writing:
// the poles log (gzip, as rawlog-grabber writes) appended in small chunks with pauses, so
// that entries arrive cut at arbitrary bytes. Expected: every output equals the batch run's
// byte for byte (same entries, same steps, same filter), metrics.json but for its timing and
// the rawlog's name; ekf_live.tum, written during the run, holds the same poses as ekf.tum.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace
{
const std::string kSonarslam = std::string(SONARSLAM_BINARY_DIR) + "/bin/sonarslam";
const std::string kPoles = std::string(SONARSLAM_SOURCE_DIR) + "/datasets/poles.rawlog";

std::string readText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes the poles log into `path` in chunks of `chunk` bytes, `pause` apart.
void appendSlowly(const std::string& path, std::size_t chunk, std::chrono::milliseconds pause)
{
  const std::string bytes = readText(kPoles);
  std::ofstream out(path, std::ios::binary | std::ios::app);
  for (std::size_t at = 0; at < bytes.size(); at += chunk)
  {
    out.write(bytes.data() + at, std::streamsize(std::min(chunk, bytes.size() - at)));
    out.flush();
    std::this_thread::sleep_for(pause);
  }
}

std::string freshDir(const std::string& name)
{
  const auto dir = std::filesystem::temp_directory_path() /
                   ("sonarslam_follow_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

void expectSameOutputs(const std::string& batch, const std::string& followed)
{
  for (const char* file : {"ekf.tum", "odometry.tum", "ground_truth.tum", "map.json",
                           "associations.csv", "innovations.csv", "ekf_covariance.csv",
                           "config.ini", "nees.csv"})
  {
    const std::string expected = readText(batch + "/" + file);
    ASSERT_FALSE(expected.empty()) << file;
    EXPECT_TRUE(readText(followed + "/" + file) == expected) << file << " differs";
  }
  auto a = nlohmann::json::parse(readText(batch + "/metrics.json"));
  auto b = nlohmann::json::parse(readText(followed + "/metrics.json"));
  for (auto* m : {&a, &b})
  {
    m->erase("timing");
    m->erase("rawlog");
    (*m)["config"].erase("file");
  }
  EXPECT_EQ(a, b);
  // The live trajectory: the same poses, written as they came.
  EXPECT_EQ(readText(followed + "/ekf_live.tum"), readText(batch + "/ekf.tum"));
}

int runShell(const std::string& command)
{
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(SlamFollow, AGrowingRawlogGivesTheBatchOutputsStoppedByIdleTime)
{
  const std::string dir = freshDir("idle");
  ASSERT_EQ(runShell(kSonarslam + " slam --rawlog " + kPoles + " --out " + dir + "/batch > " +
                     dir + "/batch.txt 2>&1"),
            0);
  const std::string live = dir + "/live.rawlog";
  std::ofstream(live).close();  // the writer has created the file, nothing in it yet
  std::thread writer(appendSlowly, live, 1500, std::chrono::milliseconds(10));
  const int status = runShell(kSonarslam + " slam --follow --follow-idle-s 1.5 --rawlog " + live +
                              " --out " + dir + "/followed > " + dir + "/followed.txt 2>&1");
  writer.join();
  ASSERT_EQ(status, 0) << readText(dir + "/followed.txt");
  expectSameOutputs(dir + "/batch", dir + "/followed");
}

TEST(SlamFollow, SigintStopsFollowingAndEveryOutputIsWritten)
{
  const std::string dir = freshDir("sigint");
  ASSERT_EQ(runShell(kSonarslam + " slam --rawlog " + kPoles + " --out " + dir + "/batch > " +
                     dir + "/batch.txt 2>&1"),
            0);
  const std::string live = dir + "/live.rawlog";
  std::ofstream(live).close();
  std::thread writer(appendSlowly, live, 8000, std::chrono::milliseconds(20));
  // No idle limit: only the SIGINT ends the run. It is sent once the follower has written a
  // live pose for every step of the batch run (so the writer is done and every entry was
  // read), not after a fixed time: a slow start (the sanitizer build at low priority took
  // more than 4 s) must not turn the test into a race with the signal handler's installation.
  const std::string followed = dir + "/followed";
  const int status = runShell(
      "n=$(grep -vc '^#' " + dir + "/batch/ekf.tum); " + kSonarslam + " slam --follow --rawlog " +
      live + " --out " + followed + " > " + dir + "/followed.txt 2>&1 & pid=$!; " +
      "for i in $(seq 6000); do [ -f " + followed + "/ekf_live.tum ] && [ $(grep -vc '^#' " +
      followed + "/ekf_live.tum) -ge $n ] && break; sleep 0.1; done; kill -INT $pid; wait $pid");
  writer.join();
  ASSERT_EQ(status, 0) << readText(dir + "/followed.txt");
  expectSameOutputs(dir + "/batch", dir + "/followed");
}

TEST(SlamFollow, ACorruptTailIsAUsageErrorAndNoOutputIsWritten)
{
  const std::string dir = freshDir("corrupt");
  const std::string live = dir + "/live.rawlog";
  {
    std::ofstream out(live, std::ios::binary);
    const std::string bytes = readText(kPoles);
    out.write(bytes.data(), std::streamsize(bytes.size() / 2));
    out << std::string(64, 'x');  // not gzip: the stream breaks in the middle of the log
  }
  const int status = runShell(kSonarslam + " slam --follow --follow-idle-s 0.5 --rawlog " + live +
                              " --out " + dir + "/followed > " + dir + "/followed.txt 2>&1");
  EXPECT_EQ(status, 2);
  const std::string message = readText(dir + "/followed.txt");
  EXPECT_NE(message.find("sonarslam: slam: " + live), std::string::npos) << message;
  EXPECT_NE(message.find("corrupt"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir + "/followed/ekf.tum"));
}

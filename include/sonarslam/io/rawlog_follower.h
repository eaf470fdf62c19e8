#pragma once
/// Reading a rawlog that another program (MRPT's rawlog-grabber on a robot) is still writing.

#include <sonarslam/io/rawlog_reader.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>

namespace sonarslam::io
{
/// When a followed rawlog ends.
struct FollowOptions
{
  /// Stop after this many seconds without new bytes in the file; 0: never (only `stop`).
  double idleSeconds = 0;
  /// How long to sleep at the end of the file before looking again.
  double pollSeconds = 0.02;
  /// Set (by a SIGINT handler, another thread) to stop: the entries complete in the file by
  /// then are still read, then next() returns no step.
  const std::atomic<bool>* stop = nullptr;
};

/// The steps of a growing rawlog as they arrive, exactly as readRun would make them from the
/// finished file: the same entry parsing, odometry pairing and checks. The file may be
/// gzip-compressed (rawlog-grabber's default) or plain; an entry still being written is waited
/// for. Memory: the steps delivered so far are kept (as readRun keeps them).
class RawlogFollower
{
 public:
  /// Opens the file (it must exist; it may be empty still). Throws RawlogError.
  RawlogFollower(const std::string& path, const RawlogReadOptions& read = {},
                 const FollowOptions& follow = {});
  ~RawlogFollower();
  RawlogFollower(const RawlogFollower&) = delete;
  RawlogFollower& operator=(const RawlogFollower&) = delete;

  /// The next step, waiting for the writer at the end of the file; no value once stopped
  /// (options.stop set, or idle for options.idleSeconds). Throws RawlogError naming the file and
  /// the entry for a corrupt entry (as readRun), and at the stop when no step was read at all.
  std::optional<Step> next();

  /// What the log held so far (entries, classes, labels, embedded scenario).
  const RawlogSummary& summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonarslam::io

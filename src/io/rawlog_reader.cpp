// Reads a run from an MRPT rawlog: one Step per sonar ring observation.

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservationComment.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/obs/CObservationRobotPose.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>
#include <sonarslam/core/observation_conversion.h>
#include <sonarslam/io/rawlog_follower.h>
#include <sonarslam/io/rawlog_reader.h>
#include "io/scenario_comment.h"

#include "allocation_limit.h"

#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace sonarslam::io
{
namespace
{
using mrpt::obs::CObservation;

/// MRPT exception texts nest "Message: ..." lines between call traces; the innermost (last)
/// message says what actually went wrong.
std::string innermostMessage(const std::string& text)
{
  const auto at = text.rfind("Message:");
  const std::size_t start = at == std::string::npos ? 0 : at + 8;
  const auto end = text.find('\n', start);
  const std::string line = text.substr(start, end == std::string::npos ? end : end - start);
  const auto first = line.find_first_not_of(' ');
  return first == std::string::npos ? line : line.substr(first);
}

/// The rawlog's bytes as MRPT's archive reads them, refusing the objects that MRPT's typed
/// reads (ReadObject<T>) would turn into an empty pointer, which MRPT's own deserialisers then
/// dereference (segfaults inside libmrpt-obs, found by tests/fuzz/fuzz_rawlog):
/// - a null object (class name "nullptr") or one of an abstract class, anywhere;
/// - an element of a CActionCollection that is no CAction;
/// - the pose PDF of a CActionRobotMovement2D (version 7) estimated by other means than
///   odometry that is no CPosePDF.
/// MRPT reads an object header as one byte, 0x80 | the name's length, then the name, then a
/// version byte, and ends each object with the byte 0x88. A refused header's name is handed to
/// MRPT as question marks, a class it does not know, so that MRPT stops with its own error
/// (throwing from inside its header read would leave its name buffer unterminated), and
/// refusal() says why. Inside a CActionCollection the
/// guard counts the nesting by headers and one-byte reads of 0x88: a one-byte field of value
/// 0x88 in an action (none of MRPT's actions has one that a valid log sets so) can only make
/// it check more headers as elements, never fewer.
class ObjectHeaderGuard : public mrpt::io::CStream
{
 public:
  explicit ObjectHeaderGuard(mrpt::io::CStream& in) : in_(in) {}

  /// The next header read is a top-level rawlog entry's.
  void beginEntry()
  {
    refusal_.clear();
    topLevel_ = true;
    collectionDepth_ = 0;
    pendingNameLength_ = 0;
    movement_ = Movement::None;
    requiredBase_ = nullptr;
  }

  size_t Read(void* buffer, size_t count) override
  {
    const size_t n = in_.Read(buffer, count);
    const auto* bytes = static_cast<const unsigned char*>(buffer);
    const size_t nameLength = pendingNameLength_;
    pendingNameLength_ = 0;
    if (nameLength > 0 && count == nameLength && n == count)
    {
      const std::string name(reinterpret_cast<const char*>(bytes), n);
      const auto* type = name == "nullptr" ? nullptr : mrpt::rtti::findRegisteredClass(name);
      const std::string refused = name == "nullptr" ? "it holds a null object"
                                  : type            ? onHeader(name, *type)
                                                    : std::string();
      if (!refused.empty())
      {
        refusal_ = refused;
        std::memset(buffer, '?', n);
      }
      if (type || !refused.empty()) return n;
    }
    if (count == 1 && n == 1)
    {
      if (movement_ == Movement::AwaitVersion)
        movement_ = bytes[0] == 7 ? Movement::AwaitMethod : Movement::None;
      else if (collectionDepth_ > 0 && bytes[0] == 0x88)
        --collectionDepth_;
      if (bytes[0] & 0x80) pendingNameLength_ = bytes[0] & 0x7f;
    }
    else if (movement_ == Movement::AwaitMethod)
    {
      std::int32_t method = 0;
      if (count == 4 && n == 4) std::memcpy(&method, bytes, 4);
      if (method != 0) requiredBase_ = CLASS_ID(mrpt::poses::CPosePDF);  // not emOdometry
      movement_ = Movement::None;
    }
    return n;
  }
  size_t Write(const void*, size_t) override
  {
    throw std::logic_error("ObjectHeaderGuard: read-only stream");
  }
  uint64_t Seek(int64_t offset, CStream::TSeekOrigin origin) override
  {
    return in_.Seek(offset, origin);
  }
  uint64_t getTotalBytesCount() const override { return in_.getTotalBytesCount(); }
  uint64_t getPosition() const override { return in_.getPosition(); }

  /// Why the guard refused the current entry's object, or empty.
  const std::string& refusal() const { return refusal_; }

 private:
  enum class Movement
  {
    None,
    AwaitVersion,
    AwaitMethod
  };

  /// Notes a header; returns why it is refused, or empty.
  std::string onHeader(const std::string& name, const mrpt::rtti::TRuntimeClassId& type)
  {
    const auto mismatch = [&](const mrpt::rtti::TRuntimeClassId* base, const char* where) {
      return type.derivedFrom(base) ? std::string()
                                    : "it holds a " + name + " where " + where + " is expected";
    };
    if (!type.ptrCreateObject)  // MRPT creates no object of an abstract class: a null one
      return "it holds an object of the abstract class " + name;
    if (requiredBase_)
      if (auto why = mismatch(requiredBase_, "a pose PDF (CPosePDF)"); !why.empty()) return why;
    requiredBase_ = nullptr;
    if (collectionDepth_ == 1)
      if (auto why = mismatch(CLASS_ID(mrpt::obs::CAction), "an action"); !why.empty()) return why;
    if (collectionDepth_ > 0) ++collectionDepth_;
    if (topLevel_ && type.derivedFrom(CLASS_ID(mrpt::obs::CActionCollection)))
      collectionDepth_ = 1;
    topLevel_ = false;
    movement_ = type.derivedFrom(CLASS_ID(mrpt::obs::CActionRobotMovement2D))
                    ? Movement::AwaitVersion
                    : Movement::None;
    return {};
  }

  mrpt::io::CStream& in_;
  bool topLevel_ = false;
  int collectionDepth_ = 0;  ///< 1: inside a top-level CActionCollection, at its elements.
  size_t pendingNameLength_ = 0;
  Movement movement_ = Movement::None;
  const mrpt::rtti::TRuntimeClassId* requiredBase_ = nullptr;
  std::string refusal_;
};

/// Turns the object stream of a rawlog into steps, whatever its format.
class StepAssembler
{
 public:
  StepAssembler(const RawlogReadOptions& options, Run& run) : options_(options), run_(run) {}

  void onAction(const mrpt::obs::CActionCollection& actions)
  {
    noteFormat("action-sensoryframe");
    for (const auto& action : actions)
    {
      const auto* motion = dynamic_cast<const mrpt::obs::CActionRobotMovement2D*>(action.get());
      if (!motion) continue;
      const auto increment = motion->poseChange->getMeanVal().asTPose();
      odometry_ = compose(odometry_.value_or(Pose2(0, 0, 0)), increment);
    }
    if (!odometry_) odometry_ = Pose2(0, 0, 0);
  }

  void onSensoryFrame(const mrpt::obs::CSensoryFrame& frame)
  {
    noteFormat("action-sensoryframe");
    // Truth and comments first: they describe the instant the ring fired.
    for (const auto& obs : frame)  // MRPT leaves an element that is no observation empty
      if (!obs) throw std::invalid_argument("its sensory frame holds an object that is no observation");
    for (const auto& obs : frame)
      if (!IS_CLASS(*obs, mrpt::obs::CObservationRange)) onObservation(*obs);
    for (const auto& obs : frame)
      if (IS_CLASS(*obs, mrpt::obs::CObservationRange)) onObservation(*obs);
  }

  void onLooseObservation(const CObservation& obs)
  {
    noteFormat("observations");
    onObservation(obs);
  }

 private:
  void noteFormat(const char* format)
  {
    if (run_.summary.format.empty()) run_.summary.format = format;
  }

  void onObservation(const CObservation& obs)
  {
    run_.summary.observationClasses[obs.GetRuntimeClass()->className]++;
    run_.summary.sensorLabels[obs.sensorLabel]++;
    if (const auto* odo = dynamic_cast<const mrpt::obs::CObservationOdometry*>(&obs))
      odometry_ = odo->odometry.asTPose();
    else if (const auto* pose = dynamic_cast<const mrpt::obs::CObservationRobotPose*>(&obs))
    {
      if (obs.sensorLabel == options_.groundTruthLabel)
      {
        const auto p = pose->pose.mean.asTPose();
        truth_ = Pose2(p.x, p.y, p.yaw);
      }
    }
    else if (const auto* comment = dynamic_cast<const mrpt::obs::CObservationComment*>(&obs))
    {
      if (!run_.summary.scenarioText) run_.summary.scenarioText = scenarioTextOf(*comment);
    }
    else if (const auto* range = dynamic_cast<const mrpt::obs::CObservationRange*>(&obs))
      onRange(*range);
  }

  void onRange(const mrpt::obs::CObservationRange& range)
  {
    if (!options_.sonarLabel.empty() && range.sensorLabel != options_.sonarLabel) return;
    // Read even when it is skipped: an observation that lists part of the ring needs the
    // ring (and its values) from the label's observations before it.
    SonarScan scan = scans_.scan(range);
    if (!odometry_)
    {
      run_.summary.sonarBeforeOdometry++;
      return;
    }
    Step step;
    step.index = run_.steps.size();
    step.time = mrpt::Clock::toDouble(range.timestamp);
    if (!run_.steps.empty() && step.time < run_.steps.back().time)
    {
      std::ostringstream msg;
      msg.precision(15);
      msg << "the sonar observation's timestamp " << step.time << " s is earlier than the "
          << "previous one's (" << run_.steps.back().time << " s, step "
          << run_.steps.back().index << "): timestamps go backwards";
      throw std::invalid_argument(msg.str());
    }
    step.odometry = *odometry_;
    step.scan = std::move(scan);
    step.truth = truth_;
    run_.steps.push_back(std::move(step));
  }

  const RawlogReadOptions& options_;
  Run& run_;
  std::optional<Pose2> odometry_, truth_;
  ObservationScans scans_;  ///< The rings by sensor label; partial observations.
};

std::string entryContext(const std::string& path, std::size_t entry)
{
  return path + ": entry " + std::to_string(entry);
}

/// Hands one rawlog entry to the assembler; throws RawlogError naming the entry.
void dispatch(const mrpt::serialization::CSerializable::Ptr& object, StepAssembler& assembler,
              const std::string& path, std::size_t entry)
{
  try
  {
    if (const auto actions = std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(object))
      assembler.onAction(*actions);
    else if (const auto frame = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(object))
      assembler.onSensoryFrame(*frame);
    else if (const auto obs = std::dynamic_pointer_cast<CObservation>(object))
      assembler.onLooseObservation(*obs);
    else
      throw RawlogError(entryContext(path, entry) + " holds a " +
                        object->GetRuntimeClass()->className +
                        ", which is no action, sensory frame or observation");
  }
  catch (const std::invalid_argument& e)
  {
    throw RawlogError(entryContext(path, entry) + ": " + e.what());
  }
}

/// The bytes received so far as a stream; remembers whether a read wanted more than there was
/// (the entry is not complete yet).
class BufferStream : public mrpt::io::CStream
{
 public:
  BufferStream(const std::string& data, std::size_t start) : data_(data), position_(start) {}
  size_t Read(void* buffer, size_t count) override
  {
    const std::size_t n = std::min(count, data_.size() - position_);
    std::memcpy(buffer, data_.data() + position_, n);
    position_ += n;
    if (n < count) hitEnd_ = true;
    return n;
  }
  size_t Write(const void*, size_t) override
  {
    throw std::logic_error("BufferStream: read-only stream");
  }
  uint64_t Seek(int64_t offset, CStream::TSeekOrigin origin) override
  {
    const int64_t base = origin == sFromBeginning ? 0
                         : origin == sFromCurrent ? int64_t(position_)
                                                  : int64_t(data_.size());
    position_ = std::size_t(std::clamp<int64_t>(base + offset, 0, int64_t(data_.size())));
    return position_;
  }
  uint64_t getTotalBytesCount() const override { return data_.size(); }
  uint64_t getPosition() const override { return position_; }
  bool hitEnd() const { return hitEnd_; }

 private:
  const std::string& data_;
  std::size_t position_;
  bool hitEnd_ = false;
};

/// Reads objects until the end of the stream; returns false when the stream broke.
bool readObjects(mrpt::serialization::CArchive& archive, ObjectHeaderGuard& guard,
                 const std::string& path, StepAssembler& assembler, Run& run,
                 bool allowTruncated)
{
  // No entry of a rawlog legitimately allocates more than a few times the file's size (in
  // memory a measurement takes about 4x its stored bytes), nor more than 64 MB in a small file
  // (a full-HD stereo image pair is 12 MB); a corrupted length field asking for more is
  // refused while MRPT constructs the elements. The floor bounds the time too: MRPT samples
  // the particles of a Thrun-model odometry action while reading it (a corrupted particle
  // count took 5.7 s with a 256 MB floor).
  const std::size_t limit =
      std::max<std::size_t>(std::size_t(64) << 20, 8 * std::filesystem::file_size(path));
  for (std::size_t entry = 0;; ++entry)
  {
    mrpt::serialization::CSerializable::Ptr object;
    try
    {
      const AllocationLimit bounded(limit);
      guard.beginEntry();
      object = archive.ReadObject();
    }
    catch (const mrpt::serialization::CExceptionEOF&)
    {
      run.summary.entries = entry;
      return true;
    }
    catch (const std::exception& e)
    {
      const std::string reason =
          entryContext(path, entry) + " is truncated or corrupt (" +
          (guard.refusal().empty() ? innermostMessage(e.what()) : guard.refusal()) + ")";
      if (!allowTruncated)
        throw RawlogError(reason + "; use --allow-truncated to keep the steps before it");
      run.summary.entries = entry;
      run.summary.truncated = true;
      run.summary.truncationReason = reason;
      return false;
    }
    dispatch(object, assembler, path, entry);
  }
}
}  // namespace

struct RawlogFollower::Impl
{
  Impl(const std::string& p, const RawlogReadOptions& r, const FollowOptions& f)
      : path(p), read(r), follow(f), assembler(read, run)
  {
    run.summary.path = path;
  }
  ~Impl()
  {
    if (gzip) inflateEnd(&zs);
  }

  /// Appends the file's new bytes (decompressed) to data; returns whether there were any.
  bool readMore()
  {
    char chunk[1 << 16];
    bool any = false;
    for (;;)
    {
      file.clear();  // past the end before: look again
      file.read(chunk, sizeof chunk);
      const std::streamsize n = file.gcount();
      if (n <= 0) break;
      any = true;
      rawBytes += std::size_t(n);
      append(chunk, std::size_t(n));
    }
    return any;
  }

  void append(const char* bytes, std::size_t n)
  {
    if (!formatKnown)
    {
      pendingHeader.append(bytes, n);
      if (pendingHeader.size() < 2) return;
      formatKnown = true;
      gzip = static_cast<unsigned char>(pendingHeader[0]) == 0x1f &&
             static_cast<unsigned char>(pendingHeader[1]) == 0x8b;
      if (gzip && inflateInit2(&zs, 15 + 32) != Z_OK)
        throw RawlogError(path + ": cannot start the gzip decompression");
      const std::string header = std::move(pendingHeader);
      append(header.data(), header.size());
      return;
    }
    if (!gzip)
    {
      data.append(bytes, n);
      return;
    }
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes));
    zs.avail_in = uInt(n);
    char out[1 << 16];
    while (zs.avail_in > 0)
    {
      zs.next_out = reinterpret_cast<Bytef*>(out);
      zs.avail_out = sizeof out;
      const int status = inflate(&zs, Z_NO_FLUSH);
      data.append(out, sizeof out - zs.avail_out);
      if (status == Z_STREAM_END)
        inflateReset(&zs);  // another gzip member may follow
      else if (status != Z_OK && status != Z_BUF_ERROR)
        throw RawlogError(path + ": the gzip stream is corrupt after " + std::to_string(rawBytes) +
                          " bytes (" + (zs.msg ? zs.msg : "inflate failed") + ")");
      else if (status == Z_BUF_ERROR)
        break;
    }
  }

  /// Parses the next complete entry; returns false when the bytes so far end inside it.
  bool parseOne()
  {
    if (position >= data.size()) return false;
    BufferStream stream(data, position);
    ObjectHeaderGuard guard(stream);
    auto archive = mrpt::serialization::archiveFrom(guard);
    mrpt::serialization::CSerializable::Ptr object;
    try
    {
      const AllocationLimit bounded(std::max<std::size_t>(std::size_t(64) << 20, 8 * rawBytes));
      guard.beginEntry();
      object = archive.ReadObject();
    }
    catch (const std::exception& e)
    {
      if (stream.hitEnd()) return false;  // not all of it is written yet
      throw RawlogError(entryContext(path, run.summary.entries) + " is corrupt (" +
                        (guard.refusal().empty() ? innermostMessage(e.what()) : guard.refusal()) +
                        ")");
    }
    if (stream.hitEnd()) return false;
    position = std::size_t(stream.getPosition());
    dispatch(object, assembler, path, run.summary.entries);
    ++run.summary.entries;
    if (position > (std::size_t(1) << 20))  // keep the buffer small: drop what was parsed
    {
      data.erase(0, position);
      position = 0;
    }
    return true;
  }

  std::string path;
  RawlogReadOptions read;
  FollowOptions follow;
  Run run;
  StepAssembler assembler;
  std::ifstream file;
  std::size_t rawBytes = 0;
  std::string pendingHeader, data;
  std::size_t position = 0, delivered = 0;
  bool formatKnown = false, gzip = false, stopping = false;
  z_stream zs{};
};

RawlogFollower::RawlogFollower(const std::string& path, const RawlogReadOptions& read,
                               const FollowOptions& follow)
    : impl_(std::make_unique<Impl>(path, read, follow))
{
  if (!std::filesystem::is_regular_file(path)) throw RawlogError(path + ": no such rawlog file");
  impl_->file.open(path, std::ios::binary);
  if (!impl_->file) throw RawlogError(path + ": cannot be opened for reading");
}

RawlogFollower::~RawlogFollower() = default;

std::optional<Step> RawlogFollower::next()
{
  Impl& d = *impl_;
  using Clock = std::chrono::steady_clock;
  auto lastData = Clock::now();
  for (;;)
  {
    if (d.delivered < d.run.steps.size()) return std::move(d.run.steps[d.delivered++]);
    if (d.parseOne()) continue;
    if (d.readMore())
    {
      lastData = Clock::now();
      continue;
    }
    // At the end of what is written. A stop still takes in what is complete by now.
    if (d.stopping || (d.follow.stop && d.follow.stop->load()) ||
        (d.follow.idleSeconds > 0 &&
         std::chrono::duration<double>(Clock::now() - lastData).count() >= d.follow.idleSeconds))
    {
      if (!d.stopping)
      {
        d.stopping = true;
        continue;  // one last look at the file
      }
      if (d.position < d.data.size())  // the writer stopped inside an entry
      {
        d.run.summary.truncated = true;
        d.run.summary.truncationReason = entryContext(d.path, d.run.summary.entries) +
                                         " was incomplete when following stopped";
      }
      if (d.run.steps.empty())
        throw RawlogError(d.path + ": no steps were read before the end of following (" +
                          std::to_string(d.run.summary.entries) + " entries)");
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(d.follow.pollSeconds));
  }
}

const RawlogSummary& RawlogFollower::summary() const { return impl_->run.summary; }

Run readRun(const std::string& path, const RawlogReadOptions& options)
{
  if (!std::filesystem::is_regular_file(path))
    throw RawlogError(path + ": no such rawlog file");
  mrpt::io::CFileGZInputStream file;
  if (!file.open(path)) throw RawlogError(path + ": cannot be opened for reading");
  Run run;
  run.summary.path = path;
  StepAssembler assembler(options, run);
  ObjectHeaderGuard guarded(file);
  auto archive = mrpt::serialization::archiveFrom(guarded);
  readObjects(archive, guarded, path, assembler, run, options.allowTruncated);
  if (run.steps.empty())
  {
    std::string why = run.summary.entries == 0 ? "it is empty"
                      : run.summary.sonarBeforeOdometry > 0
                          ? "it has sonar observations but no odometry"
                          : "it has no CObservationRange (sonar) observations";
    if (!options.sonarLabel.empty()) why += " labelled '" + options.sonarLabel + "'";
    throw RawlogError(path + ": no steps can be read: " + why);
  }
  return run;
}

}  // namespace sonarslam::io

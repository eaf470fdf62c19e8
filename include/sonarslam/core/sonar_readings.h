#pragma once
/// Readings, not scans: the unit the detectors work on.
///
/// A published ring observation holds each transducer's latest value. On a real robot most of
/// those values are repeats of an older ping (ARIA pings the Pioneer's front ring in about
/// 0.3 s and publishes it at 10 Hz: each value is new in about a third of the scans), and the
/// new ones were taken at different times during the robot's motion. ReadingTimeline turns the
/// stream of steps into the stream of fresh readings, each with its firing time (from the
/// ring's FiringSchedule) and the robot's odometry pose at that time (interpolated between the
/// odometry of the steps around it).

#include <sonarslam/core/enum_names.h>
#include <sonarslam/core/pose.h>
#include <sonarslam/core/ring_timing.h>
#include <sonarslam/core/sonar_scan.h>

#include <mrpt/config/CLoadableOptions.h>

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sonarslam
{
/// What to do with a value the driver repeated from an earlier scan. Both apply to
/// observations of the whole ring; an observation that lists part of the ring
/// (SonarScan::listed) says itself which values are new, and no repeat test is made on it.
enum class RepeatedReadings
{
  /// A value equal to the sensor's previous published value is a repeat and is not a reading.
  /// A robot standing still whose new ping gives exactly the old value loses that reading,
  /// which costs nothing: it would add an arc from the same place (TBF gains no crossing from
  /// it; its window replaces such entries anyway) and no motion for a wall, and feeding it
  /// again would count one measurement twice.
  Drop,
  /// Every published value is a reading (the behaviour before readings existed).
  Keep
};

/// `[input] repeated_readings`.
inline constexpr EnumNames<RepeatedReadings, 2> kRepeatedReadingsNames{
    {{"drop", RepeatedReadings::Drop}, {"keep", RepeatedReadings::Keep}}};

/// INI section [input]; defaults equal config/default.ini.
struct InputOptions : public mrpt::config::CLoadableOptions
{
  RepeatedReadings repeatedReadings = RepeatedReadings::Drop;  ///< repeated_readings = drop | keep
  /// max_odometry_gap_s: a reading whose firing time falls between two odometry samples
  /// further apart than this cannot be placed (an error, not a guess).
  double maxOdometryGap = 1.0;

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

/// One fresh sonar reading with an echo, placed in the odometry frame.
struct SonarReading
{
  std::size_t sensor = 0;  ///< Ring index.
  double range = 0;        ///< Metres.
  double time = 0;         ///< Firing time, seconds since the epoch.
  Pose2 robot;             ///< Robot odometry pose at the firing time.
  Pose2 transducer;        ///< The transducer's pose in the odometry frame at that time.
  std::size_t step = 0;    ///< Index of the step that published it.
};

/// The readings one step brings.
struct StepReadings
{
  std::vector<SonarReading> echoes;  ///< Fresh readings with an echo, in ring order.
  /// By ring index: the step holds a new ping of that sensor (with or without an echo).
  std::vector<bool> fresh;
  /// By ring index: the reading behind each published value (for a repeat, the reading it
  /// repeats); none where the value is no echo.
  std::vector<std::optional<SonarReading>> latest;
  std::size_t repeated = 0;  ///< Values recognised as repeats (dropped).
};

/// Every echo of `scan` as a fresh reading taken at `odometry` (a ring that fired at once).
std::vector<SonarReading> simultaneousReadings(const Pose2& odometry, const SonarScan& scan,
                                               std::size_t step = 0);

/// A problem with the step stream itself (time going backwards, an odometry gap).
struct ReadingStreamError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// Turns steps (in time order) into fresh, timed, placed readings.
class ReadingTimeline
{
 public:
  ReadingTimeline(const RingTimingOptions& timing, const InputOptions& input);

  /// The readings of the next step. Throws ReadingStreamError when the step is older than the
  /// previous one or a reading falls into an odometry gap, and ConfigError when the
  /// [ring_timing] schedule does not match the step's ring (both name what is wrong).
  StepReadings next(const Step& step);

  /// Forgets everything (another run follows).
  void reset();

  std::size_t freshCount() const { return fresh_; }        ///< Fresh values so far.
  std::size_t repeatedCount() const { return repeated_; }  ///< Repeats dropped so far.

 private:
  Pose2 odometryAt(double time, const Step& step) const;

  RingTimingOptions timing_;
  InputOptions input_;
  std::optional<FiringSchedule> schedule_;
  std::shared_ptr<const SonarRing> ring_;
  std::vector<std::optional<double>> previous_;  ///< Last published value per ring index.
  std::vector<std::optional<SonarReading>> latest_;  ///< The reading behind it.
  struct OdometrySample
  {
    double time;
    Pose2 pose;
    std::size_t step;
  };
  std::deque<OdometrySample> history_;
  std::size_t fresh_ = 0, repeated_ = 0;
};

}  // namespace sonarslam

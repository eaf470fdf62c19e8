#pragma once
/// When each transducer of a sonar ring fires: the firing schedule ([ring_timing]).
///
/// A real ring does not fire all at once. The Pioneer's controller pings its transducers one
/// after another (ARIA: about 40 ms each, front ring in the order 0..7), so one "scan" spans
/// about 0.3 s of motion, while the driver publishes the ring at 10 Hz with each transducer's
/// latest value. The schedule says when each reading was taken, so that the detectors can
/// place it at the sensor's pose at that time. Scenario files use the same section, so the
/// simulator fires by the schedule the detectors assume.

#include <sonarslam/core/enum_names.h>
#include <sonarslam/core/sonar_ring.h>

#include <mrpt/config/CLoadableOptions.h>

#include <string>
#include <vector>

namespace sonarslam
{
/// How the ring fires.
enum class RingFiring
{
  /// Every transducer at the observation's timestamp (a ring triggered at once, or a log whose
  /// timing is unknown): the behaviour of sonarslam before the schedule existed.
  Simultaneous,
  /// One transducer after another in `pingOrder`, one every `pingPeriod` seconds, forever: the
  /// ping of pingOrder[j] in cycle c fires at origin + firstPingOffset + (c * N + j) * pingPeriod,
  /// with N the number of transducers in the order and origin the first observation's time.
  Sequential
};

/// `[ring_timing] firing`.
inline constexpr EnumNames<RingFiring, 2> kRingFiringNames{
    {{"simultaneous", RingFiring::Simultaneous}, {"sequential", RingFiring::Sequential}}};

/// INI section [ring_timing]; defaults equal config/default.ini.
struct RingTimingOptions : public mrpt::config::CLoadableOptions
{
  RingFiring firing = RingFiring::Simultaneous;  ///< firing = simultaneous | sequential
  /// ping_order: sensor ids (CObservationRange sensorID) in firing order, every sensor of the
  /// ring exactly once. Empty: the ring's ids in ascending order.
  std::vector<int> pingOrder;
  double pingPeriod = 0.04;     ///< ping_period_s: time from one ping to the next.
  /// first_ping_offset_s: when pingOrder[0] first fires, after the first observation's time.
  /// May be negative (the ring was already running when logging started).
  double firstPingOffset = 0.0;

  /// Where the options were read ("file.ini [ring_timing]"), for messages about the ring.
  std::string source = "[ring_timing]";

  void loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                          const std::string& section) override;
  void saveToConfigFile(mrpt::config::CConfigFileBase& config,
                        const std::string& section) const override;
};

/// The firing schedule of one ring, ready to answer "when did this sensor last fire".
class FiringSchedule
{
 public:
  /// Checks the options against the ring: throws ConfigError naming the key when ping_order
  /// lists an id the ring does not have, lists one twice, or leaves a sensor out.
  FiringSchedule(const RingTimingOptions& options, const SonarRing& ring, double originTime);

  /// The firing time of the latest ping of ring sensor `index` at or before `time`; with
  /// simultaneous firing, `time` itself.
  double latestFiring(std::size_t index, double time) const;

  /// The first firing of ring sensor `index` strictly after `time`.
  double nextFiring(std::size_t index, double time) const;

  /// Time for the whole ring to fire once (0 with simultaneous firing).
  double cycle() const { return cycle_; }
  RingFiring firing() const { return firing_; }

 private:
  RingFiring firing_;
  double origin_ = 0;     ///< Time of the first ping of pingOrder[0].
  double period_ = 0;
  double cycle_ = 0;
  std::vector<double> slot_;  ///< By ring index: offset of its ping within a cycle.
};

}  // namespace sonarslam

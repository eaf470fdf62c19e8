#include <sonarslam/core/angle.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/sonar_readings.h>

#include <mrpt/config/CConfigFileBase.h>

#include <sstream>

namespace sonarslam
{
void InputOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                      const std::string& section)
{
  OptionReader in(config, section);
  repeatedReadings = in.choice("repeated_readings", repeatedReadings, kRepeatedReadingsNames);
  maxOdometryGap = in.real("max_odometry_gap_s", maxOdometryGap, 1e-3, 1e6);
  in.rejectUnknownKeys();
}

void InputOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                    const std::string& section) const
{
  config.write(section, "repeated_readings", toString(repeatedReadings, kRepeatedReadingsNames));
  config.write(section, "max_odometry_gap_s", maxOdometryGap);
}

std::vector<SonarReading> simultaneousReadings(const Pose2& odometry, const SonarScan& scan,
                                               std::size_t step)
{
  std::vector<SonarReading> readings;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
  {
    if (!scan.ranges[i]) continue;
    SonarReading reading;
    reading.sensor = i;
    reading.range = *scan.ranges[i];
    reading.robot = odometry;
    reading.transducer = compose(odometry, scan.ring->sensor(i).onRobot);
    reading.step = step;
    readings.push_back(reading);
  }
  return readings;
}

ReadingTimeline::ReadingTimeline(const RingTimingOptions& timing, const InputOptions& input)
    : timing_(timing), input_(input)
{
}

void ReadingTimeline::reset()
{
  schedule_.reset();
  ring_.reset();
  previous_.clear();
  latest_.clear();
  history_.clear();
  fresh_ = repeated_ = 0;
}

Pose2 ReadingTimeline::odometryAt(double time, const Step& step) const
{
  // history_ is in time order and ends with the current step; the firing time is at or
  // before it. Before the first sample (pings from before the log began) the robot is taken
  // to be where the log starts.
  if (time <= history_.front().time) return history_.front().pose;
  for (std::size_t k = history_.size() - 1; k > 0; --k)
  {
    const OdometrySample &a = history_[k - 1], &b = history_[k];
    if (time < a.time) continue;
    const double span = b.time - a.time;
    if (span > input_.maxOdometryGap)
    {
      std::ostringstream msg;
      msg.precision(15);
      msg << "step " << step.index << ": a reading fired at " << time
          << " s falls into an odometry gap of " << span << " s between steps " << a.step
          << " and " << b.step << " (more than [input] max_odometry_gap_s = "
          << input_.maxOdometryGap << "): its sensor pose cannot be interpolated";
      throw ReadingStreamError(msg.str());
    }
    const double f = span > 0 ? (time - a.time) / span : 1.0;
    return Pose2(a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
                 wrapToPi(a.pose.phi + f * angleDifference(b.pose.phi, a.pose.phi)));
  }
  return history_.front().pose;
}

StepReadings ReadingTimeline::next(const Step& step)
{
  if (!step.scan.ring || step.scan.ranges.size() != step.scan.ring->size() ||
      !(step.scan.listed.empty() || step.scan.listed.size() == step.scan.ring->size()))
    throw std::invalid_argument("ReadingTimeline: step " + std::to_string(step.index) +
                                " has no ring or a scan of the wrong size");
  if (!history_.empty() && step.time < history_.back().time)
  {
    std::ostringstream msg;
    msg.precision(15);
    msg << "step " << step.index << " at " << step.time << " s comes before step "
        << history_.back().step << " at " << history_.back().time
        << " s: timestamps go backwards";
    throw ReadingStreamError(msg.str());
  }
  // What follows can still throw (a schedule that does not fit the ring, a reading in an
  // odometry gap): the timeline is then put back as it was, so that the caller may go on
  // with the next step as if this one had never come.
  const std::shared_ptr<const SonarRing> savedRing = ring_;
  const std::optional<FiringSchedule> savedSchedule = schedule_;  // small: one firing per sensor
  const std::vector<std::optional<double>> savedPrevious = previous_;
  const std::vector<std::optional<SonarReading>> savedLatest = latest_;
  const std::size_t savedHistory = history_.size();
  try
  {
    const SonarRing& ring = *step.scan.ring;
    if (!ring_ || !ring_->sameGeometryAs(ring))
    {
      if (ring_ && ring_->size() != ring.size()) previous_.clear();
      schedule_.emplace(timing_, ring, history_.empty() ? step.time : history_.front().time);
    }
    ring_ = step.scan.ring;
    if (previous_.size() != ring.size())
    {
      previous_.assign(ring.size(), std::nullopt);
      latest_.assign(ring.size(), std::nullopt);
    }

    history_.push_back({step.time, step.odometry, step.index});

    const bool first = history_.size() == 1;
    // An observation that lists part of the ring says which values are new pings: the
    // unlisted ones are no readings (whatever repeated_readings says: nothing was published
    // for them), the listed ones are, even when equal to the previous value.
    const bool partial = !step.scan.listed.empty();
    StepReadings readings;
    readings.fresh.assign(ring.size(), false);
    for (std::size_t i = 0; i < ring.size(); ++i)
    {
      const std::optional<double>& value = step.scan.ranges[i];
      const bool repeat =
          partial ? !step.scan.listed[i]
                  : !first && input_.repeatedReadings == RepeatedReadings::Drop &&
                        value == previous_[i];
      previous_[i] = value;
      if (repeat)
      {
        ++readings.repeated;
        continue;
      }
      readings.fresh[i] = true;
      latest_[i].reset();
      if (!value) continue;
      SonarReading reading;
      reading.sensor = i;
      reading.range = *value;
      reading.time = schedule_->latestFiring(i, step.time);
      reading.robot = reading.time == step.time ? step.odometry : odometryAt(reading.time, step);
      reading.transducer = compose(reading.robot, ring.sensor(i).onRobot);
      reading.step = step.index;
      readings.echoes.push_back(reading);
      latest_[i] = reading;
    }
    readings.latest = latest_;
    // Old odometry samples go only now (none of them was needed: a firing lies within one
    // cycle of the step, after the sample kept first).
    const double keep = schedule_->cycle() + input_.maxOdometryGap + 1.0;
    while (history_.size() > 2 && history_[1].time < step.time - keep) history_.pop_front();
    fresh_ += ring.size() - readings.repeated;
    repeated_ += readings.repeated;
    return readings;
  }
  catch (...)
  {
    ring_ = savedRing;
    schedule_ = savedSchedule;
    previous_ = savedPrevious;
    latest_ = savedLatest;
    while (history_.size() > savedHistory) history_.pop_back();
    throw;
  }
}

}  // namespace sonarslam

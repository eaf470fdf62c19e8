#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/ring_timing.h>

#include <mrpt/config/CConfigFileBase.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace sonarslam
{
void RingTimingOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                           const std::string& section)
{
  OptionReader in(config, section);
  source = in.where("").substr(0, in.where("").size() - 1);
  firing = in.choice("firing", firing, kRingFiringNames);
  std::vector<double> defaultOrder(pingOrder.begin(), pingOrder.end());
  const std::vector<double> order = in.reals("ping_order", defaultOrder, 0.0, 1e9);
  pingOrder.clear();
  for (const double id : order)
  {
    if (id != std::floor(id))
      throw ConfigError(in.where("ping_order") + ": " + std::to_string(id) +
                        " is not a sensor id (a whole number)");
    pingOrder.push_back(static_cast<int>(id));
  }
  pingPeriod = in.real("ping_period_s", pingPeriod, 1e-4, 10.0);
  firstPingOffset = in.real("first_ping_offset_s", firstPingOffset, -1e6, 1e6);
  in.rejectUnknownKeys();
}

void RingTimingOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                         const std::string& section) const
{
  config.write(section, "firing", toString(firing, kRingFiringNames));
  std::ostringstream order;
  for (std::size_t i = 0; i < pingOrder.size(); ++i) order << (i ? " " : "") << pingOrder[i];
  config.write(section, "ping_order", order.str());
  config.write(section, "ping_period_s", pingPeriod);
  config.write(section, "first_ping_offset_s", firstPingOffset);
}

FiringSchedule::FiringSchedule(const RingTimingOptions& options, const SonarRing& ring,
                               double originTime)
    : firing_(options.firing), slot_(ring.size(), 0.0)
{
  if (firing_ == RingFiring::Simultaneous) return;
  std::vector<int> order = options.pingOrder;
  if (order.empty())
  {
    for (const SonarSensor& sensor : ring.sensors()) order.push_back(sensor.id);
    std::sort(order.begin(), order.end());
  }
  std::string ids;
  for (const SonarSensor& sensor : ring.sensors())
    ids += (ids.empty() ? "" : " ") + std::to_string(sensor.id);
  const std::string where = options.source + " ping_order";
  std::set<std::size_t> seen;
  for (std::size_t j = 0; j < order.size(); ++j)
  {
    const auto index = ring.indexOfId(order[j]);
    if (!index)
      throw ConfigError(where + ": sensor id " + std::to_string(order[j]) +
                        " is not in the ring (its ids: " + ids + ")");
    if (!seen.insert(*index).second)
      throw ConfigError(where + ": sensor id " + std::to_string(order[j]) + " is listed twice");
    slot_[*index] = static_cast<double>(j) * options.pingPeriod;
  }
  if (seen.size() != ring.size())
    throw ConfigError(where + ": lists " + std::to_string(seen.size()) + " sensors, the ring has " +
                      std::to_string(ring.size()) + " (its ids: " + ids + ")");
  period_ = options.pingPeriod;
  cycle_ = static_cast<double>(order.size()) * period_;
  origin_ = originTime + options.firstPingOffset;
}

double FiringSchedule::latestFiring(std::size_t index, double time) const
{
  if (firing_ == RingFiring::Simultaneous) return time;
  const double first = origin_ + slot_.at(index);
  const double cycles = std::floor((time - first) / cycle_);
  double fired = first + cycles * cycle_;
  // Guard the floor against rounding both ways: the answer must not lie after `time`, nor a
  // whole cycle before it (a ping at `time` itself when the quotient rounds just below).
  if (fired > time) fired -= cycle_;
  else if (fired + cycle_ <= time) fired += cycle_;
  return fired;
}

double FiringSchedule::nextFiring(std::size_t index, double time) const
{
  if (firing_ == RingFiring::Simultaneous) return time;
  double next = latestFiring(index, time) + cycle_;
  if (next <= time) next += cycle_;
  return next;
}

}  // namespace sonarslam

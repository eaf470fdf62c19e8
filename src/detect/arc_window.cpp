#include <sonarslam/detect/arc_window.h>

#include <cmath>
#include <stdexcept>

namespace sonarslam::detect
{
SlidingArcWindow::SlidingArcWindow(std::size_t capacity, WindowUpdateRule rule,
                                   double minDisplacement)
    : capacity_(capacity), rule_(rule), minDisplacement_(minDisplacement)
{
  if (capacity_ == 0) throw std::invalid_argument("sliding arc window needs a capacity >= 1");
  if (!(minDisplacement_ >= 0.0))
    throw std::invalid_argument("sliding arc window displacement threshold must be >= 0");
}

void SlidingArcWindow::clear() { entries_.clear(); }

bool SlidingArcWindow::movedEnough(const WindowEntry& entry) const
{
  if (entries_.empty()) return true;
  const WindowEntry& newest = entries_.back();
  if (rule_ == WindowUpdateRule::RobotDisplacement)
    return std::hypot(entry.robotPose.x - newestAnchor_.x, entry.robotPose.y - newestAnchor_.y) >
           minDisplacement_;
  if (entry.sensorPositions.size() != newest.sensorPositions.size())
    throw std::invalid_argument("sliding arc window: scans with different ring sizes");
  for (std::size_t i = 0; i < entry.sensorPositions.size(); ++i)
  {
    const Point2 &now = entry.sensorPositions[i], &then = newest.sensorPositions[i];
    if (std::hypot(now.x - then.x, now.y - then.y) > minDisplacement_) return true;
  }
  return false;
}

SlidingArcWindow::Update SlidingArcWindow::update(WindowEntry entry)
{
  if (movedEnough(entry))
  {
    newestAnchor_ = {entry.robotPose.x, entry.robotPose.y};
    entries_.push_back(std::move(entry));
    if (entries_.size() > capacity_) entries_.pop_front();
    return Update::Appended;
  }
  if (rule_ == WindowUpdateRule::RobotDisplacement)
  {
    entries_.back() = std::move(entry);
    return Update::ReplacedNewest;
  }
  return Update::Discarded;
}

}  // namespace sonarslam::detect

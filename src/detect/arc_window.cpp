#include <sonarslam/detect/arc_window.h>

#include <algorithm>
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

void SlidingArcWindow::clear() { slots_.clear(); }

void SlidingArcWindow::setCapacity(std::size_t capacity)
{
  if (capacity == 0) throw std::invalid_argument("sliding arc window needs a capacity >= 1");
  capacity_ = capacity;
  while (slots_.size() > capacity_) slots_.pop_front();
}

std::vector<WindowArc> SlidingArcWindow::arcsOf(std::size_t sensor) const
{
  std::vector<WindowArc> arcs;
  forEachArc([&](const WindowArc& arc) {
    if (arc.sensor == sensor) arcs.push_back(arc);
  });
  return arcs;
}

std::size_t SlidingArcWindow::size() const
{
  std::size_t total = 0;
  for (const Slot& slot : slots_) total += slot.arcs.size();
  return total;
}

void SlidingArcWindow::remove(std::size_t step, std::size_t sensor)
{
  for (Slot& slot : slots_)
    slot.arcs.erase(std::remove_if(slot.arcs.begin(), slot.arcs.end(),
                                   [&](const WindowArc& a) { return a.step == step && a.sensor == sensor; }),
                    slot.arcs.end());
}

bool SlidingArcWindow::startsSlot(const Pose2& robot,
                                  const std::vector<std::optional<Point2>>& transducers) const
{
  if (slots_.empty()) return true;
  const Slot& newest = slots_.back();
  if (rule_ == WindowUpdateRule::RobotDisplacement)
    return std::hypot(robot.x - newest.anchor.x, robot.y - newest.anchor.y) > minDisplacement_;
  // Equation 2: has some transducer moved d_t since the newest slot began?
  bool compared = false;
  for (std::size_t i = 0; i < transducers.size() && i < newest.transducers.size(); ++i)
  {
    if (!transducers[i] || !newest.transducers[i]) continue;
    compared = true;
    if (std::hypot(transducers[i]->x - newest.transducers[i]->x,
                   transducers[i]->y - newest.transducers[i]->y) > minDisplacement_)
      return true;
  }
  return !compared;
}

SlidingArcWindow::Update SlidingArcWindow::update(const Pose2& robot,
                                                  const std::vector<Point2>& transducers,
                                                  const std::vector<bool>& pinged,
                                                  const std::vector<WindowArc>& arcs)
{
  return update(robot, std::vector<std::optional<Point2>>(transducers.begin(), transducers.end()),
                pinged, arcs);
}

SlidingArcWindow::Update SlidingArcWindow::update(const WindowArc& arc)
{
  std::vector<std::optional<Point2>> transducers(arc.sensor + 1);
  transducers[arc.sensor] = arc.arc.centre;
  std::vector<bool> pinged(arc.sensor + 1, false);
  pinged[arc.sensor] = true;
  return update(arc.robotPose, std::move(transducers), pinged, {arc});
}

SlidingArcWindow::Update SlidingArcWindow::update(const Pose2& robot,
                                                  std::vector<std::optional<Point2>> transducers,
                                                  const std::vector<bool>& pinged,
                                                  const std::vector<WindowArc>& arcs)
{
  if (startsSlot(robot, transducers))
  {
    slots_.push_back({arcs, {robot.x, robot.y}, std::move(transducers)});
    if (slots_.size() > capacity_) slots_.pop_front();
    return Update::Appended;
  }
  if (rule_ == WindowUpdateRule::SensorDisplacement) return Update::Discarded;
  std::vector<WindowArc>& newest = slots_.back().arcs;
  newest.erase(std::remove_if(newest.begin(), newest.end(),
                              [&](const WindowArc& a) {
                                return a.sensor < pinged.size() && pinged[a.sensor];
                              }),
               newest.end());
  newest.insert(newest.end(), arcs.begin(), arcs.end());
  return Update::ReplacedNewest;
}

}  // namespace sonarslam::detect

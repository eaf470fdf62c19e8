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

bool SlidingArcWindow::startsSlot(const Pose2& robot, const std::vector<WindowArc>& arcs) const
{
  if (slots_.empty()) return true;
  if (rule_ == WindowUpdateRule::RobotDisplacement)
    return std::hypot(robot.x - slots_.back().anchor.x, robot.y - slots_.back().anchor.y) >
           minDisplacement_;
  // Equation 2, per transducer: has one of them moved d_t since its newest stored arc?
  for (const WindowArc& arc : arcs)
  {
    const WindowArc* newest = nullptr;
    for (auto slot = slots_.rbegin(); slot != slots_.rend() && !newest; ++slot)
      for (const WindowArc& stored : slot->arcs)
        if (stored.sensor == arc.sensor) newest = &stored;
    if (!newest || std::hypot(arc.arc.centre.x - newest->arc.centre.x,
                              arc.arc.centre.y - newest->arc.centre.y) > minDisplacement_)
      return true;
  }
  return false;
}

SlidingArcWindow::Update SlidingArcWindow::update(const Pose2& robot,
                                                  const std::vector<WindowArc>& arcs)
{
  if (startsSlot(robot, arcs))
  {
    slots_.push_back({arcs, {robot.x, robot.y}});
    if (slots_.size() > capacity_) slots_.pop_front();
    return Update::Appended;
  }
  if (rule_ == WindowUpdateRule::SensorDisplacement) return Update::Discarded;
  std::vector<WindowArc>& newest = slots_.back().arcs;
  for (const WindowArc& arc : arcs)
  {
    auto same = std::find_if(newest.begin(), newest.end(),
                             [&](const WindowArc& a) { return a.sensor == arc.sensor; });
    if (same == newest.end())
      newest.push_back(arc);
    else
      *same = arc;
  }
  return Update::ReplacedNewest;
}

}  // namespace sonarslam::detect

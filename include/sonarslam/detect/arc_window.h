#pragma once
/// The sliding window of past sonar arcs that TBF intersects new readings with.

#include <sonarslam/core/enum_names.h>
#include <sonarslam/core/pose.h>
#include <sonarslam/core/sonar_arc.h>
#include <sonarslam/detect/arc_intersection.h>

#include <cstddef>
#include <deque>
#include <optional>
#include <vector>

namespace sonarslam::detect
{
/// When the window takes a new arc (paper section II-B.2), applied to each transducer's arcs
/// on their own.
enum class WindowUpdateRule
{
  /// Original TBF (equation 2): an arc enters when its transducer has moved more than d_t
  /// since that transducer's newest arc; otherwise it is not stored. Turning in place moves
  /// the transducers, so the window fills with arcs taken from one robot position.
  SensorDisplacement,
  /// The paper's update (equation 3): an arc enters when the robot has moved more than d'_t
  /// since the transducer's newest arc was first stored; otherwise it replaces that newest
  /// arc. Turning in place thus keeps the older arcs, taken from other positions.
  RobotDisplacement
};

/// `[tbf] window_update`.
inline constexpr EnumNames<WindowUpdateRule, 2> kWindowUpdateRuleNames{
    {{"robot", WindowUpdateRule::RobotDisplacement}, {"sensor", WindowUpdateRule::SensorDisplacement}}};

/// One fresh reading's arc in the odometry frame, as the window stores it.
struct WindowArc
{
  std::size_t step = 0;    ///< Step that published the reading.
  std::size_t sensor = 0;  ///< Ring index of its transducer.
  Pose2 robotPose;         ///< Odometry pose of the robot when the reading was taken.
  SonarArc arc;            ///< Centred on the transducer at that time.
  /// ArcBounds::of(arc), worked out once when the arc is made (TbfPointDetector does), so that
  /// intersecting it with every new reading needs no trigonometry; left default, the crossing
  /// test decides this arc's crossings the exact way.
  ArcBounds bounds;
};

/// A window of past arcs in `capacity` slots, with one of the two update rules.
///
/// The paper states the rule for whole scans: a scan enters as a new entry or replaces the
/// newest. A real ring's scan mixes fresh readings with repeats and fires its transducers at
/// different times, so the window keeps readings, in slots: the rule decides per step whether
/// a new slot starts (the robot moved d'_t since the newest slot began; with the sensor rule,
/// one of the step's transducers moved d_t since its newest stored arc), and a fresh arc that
/// joins the newest slot replaces only its own transducer's arc there, never another
/// transducer's fresh reading. On a ring that fires at once and always echoes this is the
/// paper's scan window; the oldest slot leaves when `capacity` are full.
class SlidingArcWindow
{
 public:
  /// What update() did with a step's arcs.
  enum class Update
  {
    Appended,        ///< They started a new slot (the oldest dropped when the window was full).
    ReplacedNewest,  ///< They joined the newest slot, each replacing its transducer's arc there.
    Discarded        ///< Not stored (sensor rule only).
  };

  /// `minDisplacement` is d_t or d'_t (metres) depending on `rule`; capacity >= 1 slots.
  SlidingArcWindow(std::size_t capacity, WindowUpdateRule rule, double minDisplacement);

  /// Applies the update rule to the arcs of one step, taken with the robot at `robot`
  /// (odometry pose of the step); `transducers` (by ring index) are where the ring's
  /// transducers were then, which the sensor rule compares (equation 2: did some transducer
  /// move d_t since the newest slot began?).
  /// `pinged` (by ring index) marks the transducers that pinged in this step, with or
  /// without a usable arc: when the step joins the newest slot, their arcs there give way (a
  /// newer reading of the same transducer replaces its older one, as the paper's scan
  /// replaces the newest scan), and the arcs of transducers that did not ping stay.
  Update update(const Pose2& robot, const std::vector<Point2>& transducers,
                const std::vector<bool>& pinged, const std::vector<WindowArc>& arcs);
  /// One arc as a step of its own, at its robot pose (only its transducer compared).
  Update update(const WindowArc& arc);

  /// Removes the arc of ring sensor `sensor` published in step `step`, if stored (a reading
  /// found to be a wall's after it entered the window).
  void remove(std::size_t step, std::size_t sensor);

  /// Calls `visit(const WindowArc&)` for every stored arc.
  template <typename Visit>
  void forEachArc(Visit&& visit) const
  {
    for (const Slot& slot : slots_)
      for (const WindowArc& arc : slot.arcs) visit(arc);
  }

  /// The stored arcs of ring sensor `sensor`, oldest first.
  std::vector<WindowArc> arcsOf(std::size_t sensor) const;
  std::size_t size() const;  ///< Arcs stored, all transducers together.
  std::size_t slots() const { return slots_.size(); }
  std::size_t capacity() const { return capacity_; }
  /// Changes the number of slots kept (>= 1); the oldest slots beyond it leave now.
  void setCapacity(std::size_t capacity);
  void clear();

 private:
  struct Slot
  {
    std::vector<WindowArc> arcs;  ///< At most one per transducer.
    /// Robot position when the slot began: joining it keeps it, so slow driving still starts
    /// a slot every d'_t metres.
    Point2 anchor;
    /// By ring index: where each transducer was when the slot began (none: not known).
    std::vector<std::optional<Point2>> transducers;
  };
  bool startsSlot(const Pose2& robot, const std::vector<std::optional<Point2>>& transducers) const;
  Update update(const Pose2& robot, std::vector<std::optional<Point2>> transducers,
                const std::vector<bool>& pinged, const std::vector<WindowArc>& arcs);

  std::size_t capacity_;
  WindowUpdateRule rule_;
  double minDisplacement_;
  std::deque<Slot> slots_;
};

}  // namespace sonarslam::detect

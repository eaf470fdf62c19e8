#include <sonarslam/detect/arc_intersection.h>
#include "detect/point_estimate.h"
#include <sonarslam/detect/tbf_point_detector.h>
#include <sonarslam/detect/triplet_classifier.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace sonarslam::detect
{
TbfPointDetector::TbfPointDetector(const TbfOptions& tbf,
                                   const WallRejectionOptions& wallRejection)
    : tbf_(tbf),
      wallRejection_(wallRejection),
      window_(static_cast<std::size_t>(tbf.windowSize.value_or(windowSlotsFor(tbf.windowReadings, 1.0))),
              tbf.windowUpdate, tbf.minDisplacement),
      crossingTest_(tbf.stableIntersections ? std::optional<double>(tbf.thetaT) : std::nullopt)
{
}

void TbfPointDetector::reset()
{
  window_.clear();
  slotFresh_.clear();
  slotEchoing_.clear();
  freshPairs_ = echoingPairs_ = 0;
  if (!tbf_.windowSize) window_.setCapacity(std::size_t(windowSlotsFor(tbf_.windowReadings, 1.0)));
}

double TbfPointDetector::freshSlotShare() const
{
  std::size_t fresh = freshPairs_, echoing = echoingPairs_;
  for (std::size_t i = 0; i < slotEchoing_.size(); ++i)
  {
    fresh += slotFresh_[i];
    echoing += slotEchoing_[i];
  }
  return echoing > 0 ? double(fresh) / double(echoing) : 1.0;
}

void TbfPointDetector::tallyFreshEchoes(const StepReadings& readings, bool appended)
{
  const std::size_t n = readings.latest.size();
  if (appended || slotEchoing_.size() != n)
  {
    // The newest slot is closed: its pairs join the counts.
    for (std::size_t i = 0; i < slotEchoing_.size(); ++i)
    {
      freshPairs_ += slotFresh_[i];
      echoingPairs_ += slotEchoing_[i];
    }
    slotFresh_.assign(n, false);
    slotEchoing_.assign(n, false);
  }
  // A transducer echoes in the slot when its published value is an echo (fresh or repeated;
  // a sensor that hears nothing says nothing about how often it pings), and echoes anew
  // when one of those values is a new ping.
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!readings.latest[i]) continue;
    slotEchoing_[i] = true;
    if (i < readings.fresh.size() && readings.fresh[i]) slotFresh_[i] = true;
  }
  if (!tbf_.windowSize)
    window_.setCapacity(std::size_t(windowSlotsFor(tbf_.windowReadings, freshSlotShare())));
}

PointFeature toRobotFrame(const Pose2& robotPose, const Point2& worldPosition,
                          const Eigen::Matrix2d& worldCovariance)
{
  const double c = std::cos(robotPose.phi), s = std::sin(robotPose.phi);
  const double dx = worldPosition.x - robotPose.x, dy = worldPosition.y - robotPose.y;
  Eigen::Matrix2d worldToRobot;
  worldToRobot << c, s, -s, c;
  PointFeature feature;
  feature.position = {c * dx + s * dy, -s * dx + c * dy};
  feature.covariance = worldToRobot * worldCovariance * worldToRobot.transpose();
  return feature;
}

std::vector<bool> TbfPointDetector::wallReadings(const SonarScan& scan) const
{
  checkScan(scan, "TbfPointDetector");
  std::vector<bool> onWall(scan.ring->size(), false);
  if (!wallRejection_.enabled) return onWall;
  onWall = readingsInSimilarTriplets(scan, wallRejection_.similarity);
  if (wallRejection_.parallelPairs)
  {
    const auto paired = readingsInParallelPairs(scan, wallRejection_.similarity,
                                                wallRejection_.parallelPairMaxHeadingGap);
    for (std::size_t i = 0; i < onWall.size(); ++i) onWall[i] = onWall[i] || paired[i];
  }
  return onWall;
}

std::optional<PointFeature> TbfPointDetector::featureFromReading(const WindowArc& reading)
{
  const SonarArc& current = reading.arc;
  std::vector<Point2>& points = points_;
  std::vector<const SonarArc*>& partners = partners_;
  points.clear();
  partners.clear();
  // The crossings intersectArcs() gives that are sharper than theta_t (with improvement 1),
  // found without trigonometry for most pairs (ArcCrossingTest).
  window_.forEachArc([&](const WindowArc& past) {
    if (!reading.bounds.mayMeet(past.bounds)) return;  // most pairs: boxes apart
    Point2 crossings[2];
    const int n =
        crossingTest_.crossings(current, reading.bounds, past.arc, past.bounds, crossings);
    for (int k = 0; k < n; ++k)
    {
      points.push_back(crossings[k]);
      partners.push_back(&past.arc);
    }
  });
  const std::vector<std::size_t> cluster = largestCluster(points, tbf_.clusterGate);
  if (cluster.size() < static_cast<std::size_t>(tbf_.minIntersections)) return std::nullopt;

  std::vector<Point2> agreeing;
  std::vector<SonarArc> supportingArcs{current};
  for (std::size_t k : cluster)
  {
    agreeing.push_back(points[k]);
    supportingArcs.push_back(*partners[k]);
  }
  PositionEstimate estimate = averageOfIntersections(agreeing, tbf_.positionStdFloor);
  if (tbf_.estimate == PointEstimateMethod::LeastSquares)
    if (const auto triangulated = triangulateArcs(supportingArcs, estimate.position,
                                                  tbf_.rangeStd, tbf_.positionStdFloor))
      estimate = *triangulated;
  addRadialUncertainty(estimate, current.centre, tbf_.reflectorRadiusStd);
  PointFeature feature;
  feature.position = estimate.position;  // odometry frame for now
  feature.covariance = estimate.covariance;
  feature.supportingIntersections = cluster.size();
  feature.sensorIndex = reading.sensor;
  return feature;
}

std::vector<PointFeature> TbfPointDetector::process(const Pose2& odometry, const SonarScan& scan,
                                                    std::size_t step)
{
  // Every value is fresh, except in a scan that lists part of the ring (SonarScan::listed):
  // there only the listed sensors' values are new pings.
  StepReadings readings;
  for (const SonarReading& echo : simultaneousReadings(odometry, scan, step))
    if (scan.isListed(echo.sensor)) readings.echoes.push_back(echo);
  readings.fresh.assign(scan.ranges.size(), true);
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) readings.fresh[i] = scan.isListed(i);
  readings.latest.assign(scan.ranges.size(), std::nullopt);
  for (const SonarReading& echo : readings.echoes) readings.latest[echo.sensor] = echo;
  return process(odometry, scan, readings);
}

std::vector<PointFeature> TbfPointDetector::process(const Pose2& odometry, const SonarScan& scan,
                                                    const StepReadings& readings,
                                                    const std::vector<SonarReading>& walls)
{
  std::vector<bool> onWall = wallReadings(scan);
  for (const SonarReading& wall : walls)
  {
    window_.remove(wall.step, wall.sensor);  // stored in an earlier step
    for (const SonarReading& reading : readings.echoes)
      if (reading.step == wall.step && reading.sensor == wall.sensor)
        onWall.at(reading.sensor) = true;
  }
  std::vector<WindowArc> arcs;
  for (const SonarReading& reading : readings.echoes)
  {
    if (onWall.at(reading.sensor)) continue;
    WindowArc entry;
    entry.step = reading.step;
    entry.sensor = reading.sensor;
    entry.robotPose = reading.robot;
    entry.arc = makeArc(reading.robot, *scan.ring, reading.sensor, reading.range);
    entry.arc.halfAperture = 0.5 * tbf_.arcAperture.value_or(scan.ring->aperture());
    entry.bounds = ArcBounds::of(entry.arc);
    arcs.push_back(entry);
  }
  std::vector<PointFeature> found;  // odometry frame
  for (const WindowArc& current : arcs)
  {
    auto feature = featureFromReading(current);
    if (!feature) continue;
    // Several beams may find one reflector: keep the best supported of nearby features.
    auto near = std::find_if(found.begin(), found.end(), [&](const PointFeature& other) {
      return std::hypot(other.position.x - feature->position.x,
                        other.position.y - feature->position.y) <= tbf_.clusterGate;
    });
    if (near == found.end())
      found.push_back(*feature);
    else if (feature->supportingIntersections > near->supportingIntersections)
      *near = *feature;
  }
  std::vector<Point2> transducers;
  for (const SonarSensor& sensor : scan.ring->sensors())
  {
    const Pose2 at = compose(odometry, sensor.onRobot);
    transducers.push_back({at.x, at.y});
  }
  const auto update = window_.update(odometry, transducers, readings.fresh, arcs);
  tallyFreshEchoes(readings, update == SlidingArcWindow::Update::Appended);

  std::vector<PointFeature> inRobotFrame;
  for (const PointFeature& f : found)
  {
    PointFeature local = toRobotFrame(odometry, f.position, f.covariance);
    local.supportingIntersections = f.supportingIntersections;
    local.sensorIndex = f.sensorIndex;
    inRobotFrame.push_back(local);
  }
  return inRobotFrame;
}

}  // namespace sonarslam::detect

#include <sonarslam/core/angle.h>
#include <sonarslam/slam/output_pose.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonarslam::slam
{
OutputPose::OutputPose(const OutputPoseSettings& settings) : settings_(settings) {}

const OutputPoseStep& OutputPose::start(const Pose2& estimate)
{
  last_ = OutputPoseStep{estimate, false};
  return *last_;
}

const OutputPoseStep& OutputPose::last() const
{
  if (!last_) throw std::logic_error("OutputPose: no step yet");
  return *last_;
}

const OutputPoseStep& OutputPose::step(const Pose2& increment, double dt, const Pose2& estimate,
                                       double turnScaleError, double headingDrift)
{
  if (!last_) throw std::logic_error("OutputPose::step before start()");
  if (settings_.correction == OutputCorrection::Immediate)
  {
    last_ = OutputPoseStep{estimate, false};
    return *last_;
  }
  // Dead reckoning; with useTurnScale as the filter predicts: the turn scaled by its estimated
  // error, plus the estimated heading drift of the forward travel.
  const double turn = settings_.useTurnScale
                          ? increment.phi * (1.0 + turnScaleError) + increment.x * headingDrift
                          : increment.phi;
  const Pose2 predicted = compose(last_->pose, Pose2(increment.x, increment.y, turn));
  const double gapX = estimate.x - predicted.x, gapY = estimate.y - predicted.y;
  const double gap = std::hypot(gapX, gapY);
  const double gapPhi = angleDifference(estimate.phi, predicted.phi);
  if (gap >= settings_.resetM || std::abs(gapPhi) >= degToRad(settings_.resetDeg))
  {
    ++resets_;
    last_ = OutputPoseStep{estimate, true};
    return *last_;
  }
  const double travel = std::hypot(increment.x, increment.y);
  const double turned = std::abs(increment.phi);
  const double seconds = std::max(0.0, dt);
  // The part of a gap beyond its dead band decays over the absorption's travel.
  const auto absorbedShare = [travel](double absorbTravel)
  { return absorbTravel > 0.0 ? travel / absorbTravel : 0.0; };
  const double maxShift = settings_.maxCorrectionMPerM * travel +
                          settings_.maxCorrectionMPerS * seconds +
                          absorbedShare(settings_.absorbTravelM) *
                              std::max(0.0, gap - settings_.absorbDeadbandM);
  const double maxTurn =
      degToRad(settings_.maxCorrectionDegPerM * travel + settings_.maxCorrectionDegPerRad * turned +
               settings_.maxCorrectionDegPerS * seconds) +
      absorbedShare(settings_.absorbHeadingTravelM) *
          std::max(0.0, std::abs(gapPhi) - degToRad(settings_.absorbDeadbandDeg));
  // Along the gap, never past the estimate.
  const double share = gap > maxShift ? maxShift / gap : 1.0;
  Pose2 out(predicted.x + share * gapX, predicted.y + share * gapY,
            wrapToPi(predicted.phi + std::clamp(gapPhi, -maxTurn, maxTurn)));
  last_ = OutputPoseStep{out, false};
  return *last_;
}

}  // namespace sonarslam::slam

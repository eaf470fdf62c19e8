#pragma once
/// The point features of a run as the rawlog MRPT's stock EKF-SLAM (kf-slam,
/// CRangeBearingKFSLAM2D) consumes.

#include <sonarslam/core/sonar_scan.h>
#include <sonarslam/detect/features.h>

#include <string>
#include <vector>

namespace sonarslam::detect
{
/// Writes an action/sensory-frame rawlog (gzip-compressed, atomically): per step a
/// CActionRobotMovement2D with the odometry increment since the previous step (the first one
/// from the origin to the first pose) and a CSensoryFrame with one CObservationBearingRange
/// of that step's point features (possibly none), labelled `sensorLabel`, stamped with the
/// step's time, reaching the ring's maximum range. `features[k]` must describe `steps[k]`;
/// throws std::invalid_argument otherwise and std::runtime_error naming the file when it
/// cannot be written.
void writeBearingRangeRawlog(const std::string& path, const std::vector<Step>& steps,
                             const std::vector<StepFeatures>& features,
                             const std::string& sensorLabel = "TBF_POINTS");

}  // namespace sonarslam::detect

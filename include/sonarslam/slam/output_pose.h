#pragma once
/// The navigation output pose: the pose a robot steers by, which takes the EKF's corrections in
/// at a bounded rate instead of as jumps (issue 12 item 5).
///
/// The EKF's estimate jumps when a landmark unseen for a while is updated again (a loop
/// closure: 39 mm and 1.1 degrees at once on home_like), and a robot navigating on it sees the
/// jump. The output pose is what an autopilot's output predictor (PX4 EKF2) or a robot's
/// smoothed "map -> odom" correction gives: it is propagated with every odometry increment
/// (with use_turn_scale, the turn corrected by the filter's turn-scale and heading-drift
/// estimates, as the filter predicts) and then moved towards the EKF's pose by at most
///
///     position: max_correction_m_per_m   x metres travelled + max_correction_m_per_s x seconds
///     heading:  max_correction_deg_per_m x metres travelled
///             + max_correction_deg_per_rad x radians turned + max_correction_deg_per_s x seconds
///
/// plus the part of the position gap beyond absorb_deadband_m times the metres travelled over
/// absorb_travel_m, and the part of the heading gap beyond absorb_deadband_deg times the metres
/// travelled over absorb_heading_travel_m (each 0: off): a gap of decimetres or degrees (a loop
/// closure after metre-scale drift) decays over that much travel instead of growing to a reset,
/// while the EKF's centimetre noise stays under the dead bands, followed at the fixed rates.
///
/// per step, along the gap (the position in a straight line, the heading the shorter way
/// round), never past the EKF's pose. A gap of at least reset_m or reset_deg (a relocalisation,
/// a loop closure of metres) is not crept towards over kilometres: the output jumps onto the
/// EKF's pose and counts a reset. The filter itself keeps its corrections; only this output is
/// smoothed. This header keeps MRPT out of its users' includes.

#include <sonarslam/core/enum_names.h>
#include <sonarslam/core/pose.h>

#include <cstddef>
#include <optional>

namespace sonarslam::slam
{
/// How the output pose takes the EKF's corrections (`[output_pose] correction`).
enum class OutputCorrection
{
  /// At once: the output is the EKF's pose, jumps included.
  Immediate,
  /// At the bounded rates of OutputPoseSettings, resetting above its thresholds.
  BoundedRate
};

/// `[output_pose] correction`.
inline constexpr EnumNames<OutputCorrection, 2> kOutputCorrectionNames{
    {{"immediate", OutputCorrection::Immediate}, {"bounded_rate", OutputCorrection::BoundedRate}}};

/// The output pose's rates and thresholds. Defaults equal the `[output_pose]` block of
/// config/default.ini (chosen there by measurement).
struct OutputPoseSettings
{
  OutputCorrection correction = OutputCorrection::BoundedRate;
  /// Dead-reckon with the filter's odometry calibration (the turn times 1 + s plus the heading
  /// drift c times the forward travel), not the raw turn.
  bool useTurnScale = false;
  double maxCorrectionMPerM = 0.0005;   ///< Position correction per metre travelled.
  double maxCorrectionMPerS = 0.0001;   ///< Position correction per second (a standing robot).
  double maxCorrectionDegPerM = 0.2;    ///< Heading correction per metre travelled.
  double maxCorrectionDegPerRad = 0.0;  ///< Heading correction per radian turned.
  double maxCorrectionDegPerS = 0.01;   ///< Heading correction per second.
  /// The position gap beyond absorbDeadbandM is absorbed over this much travel (0: off): a
  /// correction of excess x travel / absorbTravelM per step, on top of the fixed rates.
  double absorbTravelM = 0.0;
  double absorbDeadbandM = 0.02;        ///< Position gap the absorption leaves to the rates.
  /// Likewise the heading gap beyond absorbDeadbandDeg (0: off).
  double absorbHeadingTravelM = 0.0;
  double absorbDeadbandDeg = 1.0;       ///< Heading gap the absorption leaves (degrees).
  double resetM = 0.5;                  ///< A position gap this large resets the output.
  double resetDeg = 10.0;               ///< So does a heading gap this large (degrees).
};

/// The output pose of one step.
struct OutputPoseStep
{
  Pose2 pose;
  bool reset = false;  ///< The gap reached a reset threshold: the output jumped onto the EKF's.
};

/// Follows the EKF's pose at bounded rates (see the file comment). Feed it every step, in
/// order, with the odometry increment since the step before (robot frame), the time since it
/// and the EKF's pose after the step's update.
class OutputPose
{
 public:
  explicit OutputPose(const OutputPoseSettings& settings = {});

  /// The first step: the output starts on the EKF's pose (no reset counted).
  const OutputPoseStep& start(const Pose2& estimate);

  /// A later step: propagates the output by `increment` (with useTurnScale, its turn multiplied
  /// by 1 + `turnScaleError` plus `headingDrift` times its forward travel, the filter's
  /// estimates of the odometry's turn-scale error and heading drift per metre; otherwise
  /// neither is used) and moves it
  /// towards `estimate` by at most the bounds for the increment's travel, its turn and `dt`
  /// seconds (a negative dt counts as 0). Throws std::logic_error before start().
  const OutputPoseStep& step(const Pose2& increment, double dt, const Pose2& estimate,
                             double turnScaleError = 0.0, double headingDrift = 0.0);

  /// The output after the last step; std::logic_error before start().
  const OutputPoseStep& last() const;
  /// Whether start() was called.
  bool started() const { return last_.has_value(); }
  /// Resets over the run (gaps at a threshold).
  std::size_t resets() const { return resets_; }
  const OutputPoseSettings& settings() const { return settings_; }

 private:
  OutputPoseSettings settings_;
  std::optional<OutputPoseStep> last_;
  std::size_t resets_ = 0;
};

}  // namespace sonarslam::slam

#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/slam_options.h>

#include <algorithm>
#include <cmath>

namespace sonarslam::slam
{
int autoConfirmations(double meanFreshEchoShare)
{
  const double q = std::clamp(meanFreshEchoShare, 0.0, 1.0);
  return std::max(2, int(std::lround(3.0 * q)));
}

void SlamOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                     const std::string& section)
{
  OptionReader in(source, section);
  usePoints = in.flag("use_points", usePoints);
  useLines = in.flag("use_lines", useLines);
  maxPointUpdatesPerStep = in.integer("max_point_updates_per_step", maxPointUpdatesPerStep, 0, 100);
  maxLineUpdatesPerStep = in.integer("max_line_updates_per_step", maxLineUpdatesPerStep, 0, 100);
  pointUpdates = in.choice("point_updates", pointUpdates, kPointUpdatesNames);
  lineUpdates = in.choice("line_updates", lineUpdates, kLineUpdatesNames);
  pointModel = in.choice("point_model", pointModel, kPointModelNames);
  cylinderMinSpanDeg = in.real("cylinder_min_span_deg", cylinderMinSpanDeg, 1.0, 360.0);
  cylinderReadingsMaxSigmaM = in.real("cylinder_readings_max_sigma_m", cylinderReadingsMaxSigmaM, 1e-4, 10.0);
  cylinderMaxRadiusM = in.real("cylinder_max_radius_m", cylinderMaxRadiusM, 0.0, 10.0);
  cylinderFitTravelM = in.real("cylinder_fit_travel_m", cylinderFitTravelM, 0.0, 1e6);
  cylinderRadiusPriorStdM = in.real("cylinder_radius_prior_std_m", cylinderRadiusPriorStdM, 0.0, 10.0);
  cylinderViewLagM = in.real("cylinder_view_lag_m", cylinderViewLagM, 0.0, 10.0);
  pointRangeStdM = in.real("point_range_std_m", pointRangeStdM, 0.0, 10.0);
  pointReadingCorrelationTravelM =
      in.real("point_reading_correlation_travel_m", pointReadingCorrelationTravelM, 0.0, 100.0);
  pointReadingGate = in.choice("point_reading_gate", pointReadingGate, kPointReadingGateNames);
  pointReadingsMaxRadiusM = in.real("point_readings_max_radius_m", pointReadingsMaxRadiusM, 0.0, 10.0);
  wallRangeStdM = in.real("wall_range_std_m", wallRangeStdM, 0.0, 10.0);
  wallOpeningDepthM = in.real("wall_opening_depth_m", wallOpeningDepthM, 0.0, 10.0);
  wallOpeningMarginM = in.real("wall_opening_margin_m", wallOpeningMarginM, 0.0, 10.0);
  pointCovarianceScale = in.real("point_covariance_scale", pointCovarianceScale, 1e-6, 1e6);
  lineCovarianceScale = in.real("line_covariance_scale", lineCovarianceScale, 1e-6, 1e6);
  pointUpdateIntervalSteps = in.integer("point_update_interval_steps", pointUpdateIntervalSteps, 1, 100000);
  pointUpdateTravelM = in.real("point_update_travel_m", pointUpdateTravelM, 0.0, 1e3);
  pointCorrelationTravelM =
      in.real("point_correlation_travel_m", pointCorrelationTravelM, 0.0, 100.0);
  lineCorrelationTravelM = in.real("line_correlation_travel_m", lineCorrelationTravelM, 0.0, 100.0);
  // Probabilities of exactly 0 or 1 have no finite chi-square quantile.
  individualChi2Probability =
      in.real("individual_chi2_probability", individualChi2Probability, 0.5, 0.999999);
  readingChi2Probability = in.real("reading_chi2_probability", readingChi2Probability, 0.5, 0.999999);
  pointReadingChi2Probability =
      in.real("point_reading_chi2_probability", pointReadingChi2Probability, 0.5, 0.999999);
  readingHuberSigmas = in.real("reading_huber_sigmas", readingHuberSigmas, 0.0, 100.0);
  maxPairingSigmaM = in.real("max_pairing_sigma_m", maxPairingSigmaM, 0.0, 1000.0);
  rightAngleSigmaDeg = in.real("right_angle_sigma_deg", rightAngleSigmaDeg, 0.0, 45.0);
  rightAngleToleranceDeg = in.real("right_angle_tolerance_deg", rightAngleToleranceDeg, 0.0, 45.0);
  rightAngleMinLengthM = in.real("right_angle_min_length_m", rightAngleMinLengthM, 0.0, 1000.0);
  rightAngleChi2Probability = in.real("right_angle_chi2_probability", rightAngleChi2Probability, 0.5, 1.0);
  slabMaxThicknessM = in.real("slab_max_thickness_m", slabMaxThicknessM, 0.0, 10.0);
  slabThicknessM = in.real("slab_thickness_m", slabThicknessM, 0.0, 10.0);
  slabThicknessStdM = in.real("slab_thickness_std_m", slabThicknessStdM, 1e-4, 10.0);
  jointChi2Probability = in.real("joint_chi2_probability", jointChi2Probability, 0.5, 0.999999);
  newLandmarkChi2Probability =
      in.real("new_landmark_chi2_probability", newLandmarkChi2Probability, 0.5, 0.999999);
  lineExtentGapM = in.real("line_extent_gap_m", lineExtentGapM, 0.0, 100.0);
  readingExtentGapM = in.realOrAuto("reading_extent_gap_m", readingExtentGapM, 0.0, 100.0);
  readingBeyondExtent = in.choice("reading_beyond_extent", readingBeyondExtent, kReadingBeyondExtentNames);
  confirmations = in.integerOrAuto("confirmations", confirmations, 1, 1000);
  tentativeMaxAgeSteps = in.integerOrAuto("tentative_max_age_steps", tentativeMaxAgeSteps, 1, 100000);
  tentativePointGateM = in.real("tentative_point_gate_m", tentativePointGateM, 0.0, 10.0);
  tentativeLineRhoGateM = in.real("tentative_line_rho_gate_m", tentativeLineRhoGateM, 0.0, 10.0);
  tentativeLineAlphaGateDeg =
      in.real("tentative_line_alpha_gate_deg", tentativeLineAlphaGateDeg, 0.0, 90.0);
  retraceLineRhoGateM = in.real("retrace_line_rho_gate_m", retraceLineRhoGateM, 0.0, 10.0);
  retraceLineAlphaGateDeg = in.real("retrace_line_alpha_gate_deg", retraceLineAlphaGateDeg, 0.0, 90.0);
  retraceAmbiguousLines = in.flag("retrace_ambiguous_lines", retraceAmbiguousLines);
  joinNewWallPieces = in.flag("join_new_wall_pieces", joinNewWallPieces);
  localMatch = in.flag("local_match", localMatch);
  localMatchRadiusM = in.real("local_match_radius_m", localMatchRadiusM, 0.0, 1000.0);
  localMatchTriggerSigmaM = in.real("local_match_trigger_sigma_m", localMatchTriggerSigmaM, 0.0, 1000.0);
  localMatchRevisitTravelM = in.real("local_match_revisit_travel_m", localMatchRevisitTravelM, 0.0, 1e6);
  localMatchSigmaXyM = in.real("local_match_sigma_xy_m", localMatchSigmaXyM, 0.0, 100.0);
  localMatchSigmaThetaDeg = in.real("local_match_sigma_theta_deg", localMatchSigmaThetaDeg, 0.0, 90.0);
  localMatchMinPairings = in.integer("local_match_min_pairings", localMatchMinPairings, 1, 100);
  localMatchRequiresReturn = in.flag("local_match_requires_return", localMatchRequiresReturn);
  localMatchGatesWallReadings = in.flag("local_match_gates_wall_readings", localMatchGatesWallReadings);
  localMatchLiftsRefusalHold = in.flag("local_match_lifts_refusal_hold", localMatchLiftsRefusalHold);
  localMatchLostWallTravelM = in.real("local_match_lost_wall_travel_m", localMatchLostWallTravelM, 0.0, 1e6);
  lostWallsSigmaXyM = in.real("lost_walls_sigma_xy_m", lostWallsSigmaXyM, 0.0, 100.0);
  lostWallsSigmaThetaDeg = in.real("lost_walls_sigma_theta_deg", lostWallsSigmaThetaDeg, 0.0, 90.0);
  localMatchUnambiguousPairings =
      in.integer("local_match_unambiguous_pairings", localMatchUnambiguousPairings, 1, 100);
  localMatchMaxMeasurements =
      in.integer("local_match_max_measurements", localMatchMaxMeasurements, 1, 100);
  localMatchMaxNodes = in.integer("local_match_max_nodes", localMatchMaxNodes, 1, 100000000);
  mergeDuplicates = in.flag("merge_duplicates", mergeDuplicates);
  mergeChi2Probability = in.real("merge_chi2_probability", mergeChi2Probability, 0.5, 0.999999);
  mergeCheckEverySteps = in.integer("merge_check_every_steps", mergeCheckEverySteps, 1, 1000000);
  mergeLineGapM = in.real("merge_line_gap_m", mergeLineGapM, 0.0, 100.0);
  finalMergeLineGapM = in.real("final_merge_line_gap_m", finalMergeLineGapM, 0.0, 100.0);
  initialSigmaXyM = in.real("initial_sigma_xy_m", initialSigmaXyM, 1e-9, 100.0);
  initialSigmaThetaDeg = in.real("initial_sigma_theta_deg", initialSigmaThetaDeg, 1e-9, 180.0);
  initialSigmaTurnScale = in.real("initial_sigma_turn_scale", initialSigmaTurnScale, 1e-9, 1.0);
  initialTurnScale = in.real("initial_turn_scale", initialTurnScale, -0.5, 0.5);
  initialSigmaHeadingDrift =
      in.real("initial_sigma_heading_drift", initialSigmaHeadingDrift, 1e-9, 1.0);
  initialSigmaRangeScale = in.real("initial_sigma_range_scale", initialSigmaRangeScale, 1e-9, 0.1);
  symmetryTolerance = in.real("symmetry_tolerance", symmetryTolerance, 1e-15, 1.0);
  fullHealthCheckEverySteps =
      in.integer("full_health_check_every_steps", fullHealthCheckEverySteps, 1, 1000000);
  updateMethod = in.choice("update_method", updateMethod, kUpdateMethodNames);
  jacobians = in.choice("jacobians", jacobians, kJacobianPointNames);
  wallAnchor = in.choice("wall_anchor", wallAnchor, kWallAnchorNames);
  in.rejectUnknownKeys();
  if (newLandmarkChi2Probability < individualChi2Probability)
    throw ConfigError(in.where("new_landmark_chi2_probability") +
                      ": must be at least individual_chi2_probability, or a measurement could "
                      "both fail to associate and be barred from starting a landmark");
}

void SlamOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                   const std::string& section) const
{
  target.write(section, "use_points", usePoints);
  target.write(section, "use_lines", useLines);
  target.write(section, "max_point_updates_per_step", maxPointUpdatesPerStep);
  target.write(section, "max_line_updates_per_step", maxLineUpdatesPerStep);
  target.write(section, "point_updates", toString(pointUpdates, kPointUpdatesNames));
  target.write(section, "line_updates", toString(lineUpdates, kLineUpdatesNames));
  target.write(section, "point_model", toString(pointModel, kPointModelNames));
  target.write(section, "cylinder_min_span_deg", cylinderMinSpanDeg);
  target.write(section, "cylinder_readings_max_sigma_m", cylinderReadingsMaxSigmaM);
  target.write(section, "cylinder_max_radius_m", cylinderMaxRadiusM);
  target.write(section, "cylinder_fit_travel_m", cylinderFitTravelM);
  target.write(section, "cylinder_radius_prior_std_m", cylinderRadiusPriorStdM);
  target.write(section, "cylinder_view_lag_m", cylinderViewLagM);
  target.write(section, "point_range_std_m", pointRangeStdM);
  target.write(section, "point_reading_correlation_travel_m", pointReadingCorrelationTravelM);
  target.write(section, "point_reading_gate", toString(pointReadingGate, kPointReadingGateNames));
  target.write(section, "point_readings_max_radius_m", pointReadingsMaxRadiusM);
  target.write(section, "wall_range_std_m", wallRangeStdM);
  target.write(section, "wall_opening_depth_m", wallOpeningDepthM);
  target.write(section, "wall_opening_margin_m", wallOpeningMarginM);
  target.write(section, "point_covariance_scale", pointCovarianceScale);
  target.write(section, "line_covariance_scale", lineCovarianceScale);
  target.write(section, "point_update_interval_steps", pointUpdateIntervalSteps);
  target.write(section, "point_update_travel_m", pointUpdateTravelM);
  target.write(section, "point_correlation_travel_m", pointCorrelationTravelM);
  target.write(section, "line_correlation_travel_m", lineCorrelationTravelM);
  target.write(section, "individual_chi2_probability", individualChi2Probability);
  target.write(section, "reading_chi2_probability", readingChi2Probability);
  target.write(section, "point_reading_chi2_probability", pointReadingChi2Probability);
  target.write(section, "reading_huber_sigmas", readingHuberSigmas);
  target.write(section, "max_pairing_sigma_m", maxPairingSigmaM);
  target.write(section, "right_angle_sigma_deg", rightAngleSigmaDeg);
  target.write(section, "right_angle_tolerance_deg", rightAngleToleranceDeg);
  target.write(section, "right_angle_min_length_m", rightAngleMinLengthM);
  target.write(section, "right_angle_chi2_probability", rightAngleChi2Probability);
  target.write(section, "slab_max_thickness_m", slabMaxThicknessM);
  target.write(section, "slab_thickness_m", slabThicknessM);
  target.write(section, "slab_thickness_std_m", slabThicknessStdM);
  target.write(section, "joint_chi2_probability", jointChi2Probability);
  target.write(section, "new_landmark_chi2_probability", newLandmarkChi2Probability);
  target.write(section, "line_extent_gap_m", lineExtentGapM);
  if (readingExtentGapM)
    target.write(section, "reading_extent_gap_m", *readingExtentGapM);
  else
    target.write(section, "reading_extent_gap_m", std::string("auto"));
  target.write(section, "reading_beyond_extent", toString(readingBeyondExtent, kReadingBeyondExtentNames));
  target.write(section, "confirmations", integerOrAutoText(confirmations));
  target.write(section, "tentative_max_age_steps", integerOrAutoText(tentativeMaxAgeSteps));
  target.write(section, "tentative_point_gate_m", tentativePointGateM);
  target.write(section, "tentative_line_rho_gate_m", tentativeLineRhoGateM);
  target.write(section, "tentative_line_alpha_gate_deg", tentativeLineAlphaGateDeg);
  target.write(section, "retrace_line_rho_gate_m", retraceLineRhoGateM);
  target.write(section, "retrace_line_alpha_gate_deg", retraceLineAlphaGateDeg);
  target.write(section, "retrace_ambiguous_lines", retraceAmbiguousLines);
  target.write(section, "join_new_wall_pieces", joinNewWallPieces);
  target.write(section, "local_match", localMatch);
  target.write(section, "local_match_radius_m", localMatchRadiusM);
  target.write(section, "local_match_trigger_sigma_m", localMatchTriggerSigmaM);
  target.write(section, "local_match_revisit_travel_m", localMatchRevisitTravelM);
  target.write(section, "local_match_sigma_xy_m", localMatchSigmaXyM);
  target.write(section, "local_match_sigma_theta_deg", localMatchSigmaThetaDeg);
  target.write(section, "local_match_min_pairings", localMatchMinPairings);
  target.write(section, "local_match_requires_return", localMatchRequiresReturn);
  target.write(section, "local_match_gates_wall_readings", localMatchGatesWallReadings);
  target.write(section, "local_match_lifts_refusal_hold", localMatchLiftsRefusalHold);
  target.write(section, "local_match_lost_wall_travel_m", localMatchLostWallTravelM);
  target.write(section, "lost_walls_sigma_xy_m", lostWallsSigmaXyM);
  target.write(section, "lost_walls_sigma_theta_deg", lostWallsSigmaThetaDeg);
  target.write(section, "local_match_unambiguous_pairings", localMatchUnambiguousPairings);
  target.write(section, "local_match_max_measurements", localMatchMaxMeasurements);
  target.write(section, "local_match_max_nodes", localMatchMaxNodes);
  target.write(section, "merge_duplicates", mergeDuplicates);
  target.write(section, "merge_chi2_probability", mergeChi2Probability);
  target.write(section, "merge_check_every_steps", mergeCheckEverySteps);
  target.write(section, "merge_line_gap_m", mergeLineGapM);
  target.write(section, "final_merge_line_gap_m", finalMergeLineGapM);
  target.write(section, "initial_sigma_xy_m", initialSigmaXyM);
  target.write(section, "initial_sigma_theta_deg", initialSigmaThetaDeg);
  target.write(section, "initial_sigma_turn_scale", initialSigmaTurnScale);
  target.write(section, "initial_turn_scale", initialTurnScale);
  target.write(section, "initial_sigma_heading_drift", initialSigmaHeadingDrift);
  target.write(section, "initial_sigma_range_scale", initialSigmaRangeScale);
  target.write(section, "symmetry_tolerance", symmetryTolerance);
  target.write(section, "full_health_check_every_steps", fullHealthCheckEverySteps);
  target.write(section, "update_method", toString(updateMethod, kUpdateMethodNames));
  target.write(section, "jacobians", toString(jacobians, kJacobianPointNames));
  target.write(section, "wall_anchor", toString(wallAnchor, kWallAnchorNames));
}

}  // namespace sonarslam::slam

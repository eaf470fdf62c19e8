#include <mrpt/config/CConfigFileBase.h>
#include <sonarslam/core/option_reader.h>
#include <sonarslam/slam/output_pose_options.h>

namespace sonarslam::slam
{
void OutputPoseOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                           const std::string& section)
{
  OptionReader in(source, section);
  OutputPoseSettings& s = settings;
  s.correction = in.choice("correction", s.correction, kOutputCorrectionNames);
  s.useTurnScale = in.flag("use_turn_scale", s.useTurnScale);
  s.maxCorrectionMPerM = in.real("max_correction_m_per_m", s.maxCorrectionMPerM, 0.0, 1.0);
  s.maxCorrectionMPerS = in.real("max_correction_m_per_s", s.maxCorrectionMPerS, 0.0, 10.0);
  s.maxCorrectionDegPerM = in.real("max_correction_deg_per_m", s.maxCorrectionDegPerM, 0.0, 360.0);
  s.maxCorrectionDegPerRad =
      in.real("max_correction_deg_per_rad", s.maxCorrectionDegPerRad, 0.0, 360.0);
  s.maxCorrectionDegPerS = in.real("max_correction_deg_per_s", s.maxCorrectionDegPerS, 0.0, 360.0);
  s.absorbTravelM = in.real("absorb_travel_m", s.absorbTravelM, 0.0, 1e6);
  s.absorbDeadbandM = in.real("absorb_deadband_m", s.absorbDeadbandM, 0.0, 1e6);
  s.absorbHeadingTravelM = in.real("absorb_heading_travel_m", s.absorbHeadingTravelM, 0.0, 1e6);
  s.absorbDeadbandDeg = in.real("absorb_deadband_deg", s.absorbDeadbandDeg, 0.0, 180.0);
  s.resetM = in.real("reset_m", s.resetM, 0.0, 1e6);
  s.resetDeg = in.real("reset_deg", s.resetDeg, 0.0, 180.0);
  in.rejectUnknownKeys();
}

void OutputPoseOptions::saveToConfigFile(mrpt::config::CConfigFileBase& target,
                                         const std::string& section) const
{
  const OutputPoseSettings& s = settings;
  target.write(section, "correction", toString(s.correction, kOutputCorrectionNames));
  target.write(section, "use_turn_scale", s.useTurnScale);
  target.write(section, "max_correction_m_per_m", s.maxCorrectionMPerM);
  target.write(section, "max_correction_m_per_s", s.maxCorrectionMPerS);
  target.write(section, "max_correction_deg_per_m", s.maxCorrectionDegPerM);
  target.write(section, "max_correction_deg_per_rad", s.maxCorrectionDegPerRad);
  target.write(section, "max_correction_deg_per_s", s.maxCorrectionDegPerS);
  target.write(section, "absorb_travel_m", s.absorbTravelM);
  target.write(section, "absorb_deadband_m", s.absorbDeadbandM);
  target.write(section, "absorb_heading_travel_m", s.absorbHeadingTravelM);
  target.write(section, "absorb_deadband_deg", s.absorbDeadbandDeg);
  target.write(section, "reset_m", s.resetM);
  target.write(section, "reset_deg", s.resetDeg);
}

}  // namespace sonarslam::slam

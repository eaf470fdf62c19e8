#include <sonarslam/core/option_reader.h>
#include <sonarslam/core/range_noise.h>
#include "detect/line_fit.h"
#include <sonarslam/detect/motion_line_detector.h>

#include <mrpt/config/CConfigFileBase.h>

#include <Eigen/Dense>
#include <cmath>

namespace sonarslam::detect
{
void MotionLineOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& config,
                                           const std::string& section)
{
  OptionReader in(config, section);
  enabled = in.flag("enabled", enabled);
  minReadings = in.integer("min_readings", minReadings, 3, 1000);
  minTravel = in.real("min_travel_m", minTravel, 0.01, 100.0);
  maxTravel = in.real("max_travel_m", maxTravel, minTravel, 100.0);
  maxRangeJump = in.real("max_range_jump_m", maxRangeJump, 0.0, 10.0);
  rangeStd = in.real("range_std_m", rangeStd, 1e-4, 10.0);
  rangeStdFraction = in.real("range_std_fraction", rangeStdFraction, 0.0, 1.0);
  odometryStdPerM = in.real("odometry_std_per_m", odometryStdPerM, 0.0, 1.0);
  correlatedOdometry = in.flag("correlated_odometry", correlatedOdometry);
  maxAlphaStd = degToRad(in.real("max_alpha_std_deg", radToDeg(maxAlphaStd), 0.01, 90.0));
  residualChi2Probability =
      in.real("residual_chi2_probability", residualChi2Probability, 0.5, 1.0);
  skipTripletReadings = in.flag("skip_triplet_readings", skipTripletReadings);
  dropOffLobeStart = in.flag("drop_off_lobe_start", dropOffLobeStart);
  allSensors = in.choice("sensors", allSensors ? "all" : "auto", {"auto", "all"}) == "all";
  in.rejectUnknownKeys();
}

void MotionLineOptions::saveToConfigFile(mrpt::config::CConfigFileBase& config,
                                         const std::string& section) const
{
  config.write(section, "enabled", enabled);
  config.write(section, "min_readings", minReadings);
  config.write(section, "min_travel_m", minTravel);
  config.write(section, "max_travel_m", maxTravel);
  config.write(section, "max_range_jump_m", maxRangeJump);
  config.write(section, "range_std_m", rangeStd);
  config.write(section, "range_std_fraction", rangeStdFraction);
  config.write(section, "odometry_std_per_m", odometryStdPerM);
  config.write(section, "correlated_odometry", correlatedOdometry);
  config.write(section, "max_alpha_std_deg", radToDeg(maxAlphaStd));
  config.write(section, "residual_chi2_probability", residualChi2Probability);
  config.write(section, "skip_triplet_readings", skipTripletReadings);
  config.write(section, "drop_off_lobe_start", dropOffLobeStart);
  config.write(section, "sensors", std::string(allSensors ? "all" : "auto"));
}

MotionLineDetector::MotionLineDetector(const MotionLineOptions& options, double wallLobe)
    : options_(options), residualQuantiles_(options.residualChi2Probability), wallLobe_(wallLobe)
{
}

namespace
{
double travel(const SonarReading& a, const SonarReading& b)
{
  return std::hypot(b.transducer.x - a.transducer.x, b.transducer.y - a.transducer.y);
}
}  // namespace

bool MotionLineDetector::fittable(const std::vector<SonarReading>& run) const
{
  return run.size() >= static_cast<std::size_t>(options_.minReadings) &&
         travel(run.front(), run.back()) >= options_.minTravel;
}

std::size_t MotionLineDetector::offLobeStart(const Pose2& odometry, const std::vector<SonarReading>& run) const
{
  const RunGeometry g = geometryOf(odometry, run);
  const auto fitted = fitLineTangentToCircles(g.centres, g.radii, g.sigmas, g.transducers.back().phi);
  std::size_t off = 0;
  if (fitted)
    while (off < g.transducers.size() && std::abs(angleDifference(fitted->alpha, g.transducers[off].phi)) > wallLobe_)
      ++off;
  return off;
}

MotionLineDetector::RunGeometry MotionLineDetector::geometryOf(const Pose2& odometry,
                                                               const std::vector<SonarReading>& run) const
{
  // In the robot frame of the step: the robot is on the transducers' side of the wall, as the
  // tangent fit's (rho >= 0) convention needs.
  RunGeometry g;
  for (const SonarReading& reading : run)
  {
    const Pose2 local = between(odometry, reading.transducer);
    g.transducers.push_back(local);
    g.centres.push_back({local.x, local.y});
    g.radii.push_back(reading.range);
    const double range = rangeSigma(options_.rangeStd, options_.rangeStdFraction, reading.range);
    const double odometry = options_.odometryStdPerM * travel(reading, run.back());
    g.sigmas.push_back(std::sqrt(range * range + odometry * odometry));
  }
  return g;
}

std::optional<LineFeature> MotionLineDetector::fitRun(const Pose2& odometry,
                                                      const std::vector<SonarReading>& run) const
{
  const RunGeometry g = geometryOf(odometry, run);
  const std::vector<Pose2>& transducers = g.transducers;
  const std::vector<double>& radii = g.radii;
  const std::vector<double>& sigmas = g.sigmas;
  const std::vector<Point2>& centres = g.centres;
  const SonarReading& newest = run.back();
  const auto fitted = fitLineTangentToCircles(centres, radii, sigmas, transducers.back().phi);
  if (!fitted || !(std::sqrt(fitted->covariance(1, 1)) <= options_.maxAlphaStd)) return std::nullopt;
  if (options_.residualChi2Probability < 1.0 && fitted->residualDof >= 1)
  {
    if (fitted->residualChiSquare > residualQuantiles_(fitted->residualDof)) return std::nullopt;
  }
  // Every reading must have heard the wall inside its lobe, from the wall's near side.
  const double c = std::cos(fitted->alpha), s = std::sin(fitted->alpha);
  for (const Pose2& t : transducers)
    if (std::abs(angleDifference(fitted->alpha, t.phi)) > wallLobe_ ||
        fitted->rho - (t.x * c + t.y * s) <= 0.0)
      return std::nullopt;
  auto foot = [&](const Pose2& t) {
    const double d = fitted->rho - (t.x * c + t.y * s);
    return Point2{t.x + d * c, t.y + d * s};
  };
  LineFeature line;
  line.rho = fitted->rho;
  line.alpha = fitted->alpha;
  line.covariance = fitted->covariance;
  if (options_.correlatedOdometry && options_.odometryStdPerM > 0)
  {
    // The residual of reading k, e_k = rho - n(alpha).c_k - r_k, with its Jacobian J (every
    // centre on the origin's side, checked above); W the fit's weights. An error d_k of the
    // reading's distance from the wall moves e_k by d_k, so the fit's (rho, alpha) move by
    // P J^T W d: the covariance P J^T W C W J P with the readings' true covariance C.
    const auto n = Eigen::Index(run.size());
    Eigen::MatrixX2d jacobian(n, 2);
    Eigen::VectorXd weights(n), rangeVariance(n), lever(n);
    for (Eigen::Index k = 0; k < n; ++k)
    {
      const Pose2& t = transducers[std::size_t(k)];
      jacobian(k, 0) = 1.0;
      jacobian(k, 1) = t.x * s - t.y * c;
      const double range = rangeSigma(options_.rangeStd, options_.rangeStdFraction, radii[std::size_t(k)]);
      rangeVariance(k) = range * range;
      lever(k) = options_.odometryStdPerM * travel(run[std::size_t(k)], newest);
      weights(k) = 1.0 / (sigmas[std::size_t(k)] * sigmas[std::size_t(k)]);
    }
    const Eigen::Matrix2d information = jacobian.transpose() * weights.asDiagonal() * jacobian;
    const Eigen::Matrix2d p = information.inverse();
    const Eigen::MatrixX2d weighted = weights.asDiagonal() * jacobian;  // W J
    const Eigen::Vector2d rotation = weighted.transpose() * lever;      // J^T W (k s)
    const Eigen::Matrix2d inner = weighted.transpose() * rangeVariance.asDiagonal() * weighted +
                                  rotation * rotation.transpose();
    line.covariance = p * inner * p;
  }
  line.endpointA = foot(transducers.front());
  line.endpointB = foot(transducers.back());
  line.clockwiseSensor = line.middleSensor = line.counterClockwiseSensor = newest.sensor;
  line.origin = LineOrigin::Motion;
  line.readings = run.size();
  return line;
}

std::vector<LineFeature> MotionLineDetector::process(const Pose2& odometry,
                                                     const StepReadings& readings,
                                                     const std::vector<bool>& skip)
{
  std::vector<LineFeature> lines;
  wallReadings_.clear();
  if (!options_.enabled) return lines;
  if (runs_.size() != readings.fresh.size())
  {
    runs_.assign(readings.fresh.size(), {});
    runOnWall_.assign(readings.fresh.size(), false);
  }
  auto clearRun = [&](std::size_t sensor) {
    runs_[sensor].clear();
    runOnWall_[sensor] = false;
  };
  std::vector<bool> echoed(readings.fresh.size(), false);
  for (const SonarReading& reading : readings.echoes)
  {
    echoed[reading.sensor] = true;
    std::vector<SonarReading>& run = runs_[reading.sensor];
    if (skip.at(reading.sensor))
    {
      clearRun(reading.sensor);
      continue;
    }
    if (!run.empty() && std::abs(reading.range - run.back().range) >
                            options_.maxRangeJump + travel(run.back(), reading))
      clearRun(reading.sensor);
    run.push_back(reading);
    // Footprint test: one surface heard over more travel than a point stays in the beam.
    const double footprint = 2.0 * reading.range * std::tan(0.5 * aperture_);
    if (runOnWall_[reading.sensor])
      wallReadings_.push_back(reading);
    else if (travel(run.front(), run.back()) > footprint)
    {
      runOnWall_[reading.sensor] = true;
      wallReadings_.insert(wallReadings_.end(), run.begin(), run.end());
    }
    while (run.size() > 1 && travel(run.front(), run.back()) > options_.maxTravel)
      run.erase(run.begin());
    if (!fittable(run)) continue;
    auto line = fitRun(odometry, run);
    // After a turn in place onto a wall the run starts with readings heard while turning.
    for (std::size_t off = 0; options_.dropOffLobeStart && !line && (off = offLobeStart(odometry, run)) > 0;)
    {
      run.erase(run.begin(), run.begin() + long(off));
      if (!fittable(run)) break;
      line = fitRun(odometry, run);
    }
    if (line)
    {
      lines.push_back(*line);
      run.clear();  // each reading in one line; the surface is still known to be a wall
    }
  }
  // A fresh ping without an echo ends the sonar's run (a doorway, the end of the wall).
  for (std::size_t i = 0; i < readings.fresh.size(); ++i)
    if (readings.fresh[i] && !echoed[i]) clearRun(i);
  return lines;
}

}  // namespace sonarslam::detect

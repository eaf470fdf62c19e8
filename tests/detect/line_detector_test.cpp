// The line fits and the line detector on a hand-built three-sonar wall with exact ranges.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/detect/chi_square_quantiles.h>
#include <sonarslam/detect/line_detector.h>
#include "detect/line_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "synthetic_scans.h"

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
// Three sonars on a 0.2 m ring at -22.5, 0 and 22.5 degrees facing a specular wall x = 2:
// each reads its perpendicular distance 2 - c_k.x.
const double kSide = degToRad(22.5);
const std::vector<Point2> kCentres{{0.2 * std::cos(-kSide), 0.2 * std::sin(-kSide)},
                                   {0.2, 0.0},
                                   {0.2 * std::cos(kSide), 0.2 * std::sin(kSide)}};
const double kSideRange = 2.0 - 0.2 * std::cos(kSide);
const std::vector<double> kRanges{kSideRange, 1.8, kSideRange};
const std::vector<double> kEqualSigmas{0.01, 0.01, 0.01};

/// The x of the side sonars' centreline points: their axis, not the wall foot, at their range.
double sideCentrelineX() { return 0.2 * std::cos(kSide) + kSideRange * std::cos(kSide); }
}  // namespace

TEST(DetectLineFit, TangentFitRecoversTheWallExactly)
{
  const auto line = fitLineTangentToCircles(kCentres, kRanges, kEqualSigmas, 0.0);
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->rho, 2.0, 1e-9);
  EXPECT_NEAR(line->alpha, 0.0, 1e-9);
}

TEST(DetectLineFit, CentrelineFitFallsShortOfTheWallByTheSidePointsBias)
{
  // The three points are symmetric about y = 0, so the least-squares line is x = mean x:
  // (2 + 2 x_side) / 3 with x_side = 0.2 cos(22.5) + 1.8152 cos(22.5) = 1.8618, i.e.
  // rho = 1.9079 m: 9 cm short of the wall.
  std::vector<Point2> points{{sideCentrelineX(), -kSideRange * std::sin(kSide) - 0.2 * std::sin(kSide)},
                             {2.0, 0.0},
                             {sideCentrelineX(), kSideRange * std::sin(kSide) + 0.2 * std::sin(kSide)}};
  const auto line = fitLineThroughPoints(points, kEqualSigmas);
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->rho, (2.0 + 2.0 * sideCentrelineX()) / 3.0, 1e-9);
  EXPECT_NEAR(line->alpha, 0.0, 1e-9);
  EXPECT_LT(line->rho, 2.0 - 0.08);
}

TEST(DetectLineFit, TangentFitIsExactForAnOrientedWall)
{
  // Wall with normal at 30 degrees, 1.7 m from the origin, seen by sonars at 0, 22.5 and 45.
  const double alpha = degToRad(30.0), rho = 1.7;
  std::vector<Point2> centres;
  std::vector<double> ranges;
  for (double headingDeg : {0.0, 22.5, 45.0})
  {
    const double h = degToRad(headingDeg);
    centres.push_back({0.2 * std::cos(h), 0.2 * std::sin(h)});
    ranges.push_back(rho - centres.back().x * std::cos(alpha) - centres.back().y * std::sin(alpha));
  }
  const auto line = fitLineTangentToCircles(centres, ranges, kEqualSigmas, degToRad(22.5));
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->rho, rho, 1e-9);
  EXPECT_NEAR(line->alpha, alpha, 1e-9);
}

TEST(DetectLineFit, HybridTakesTheCentrelineDirectionAndTheTangentOffset)
{
  // The wall x = 2 turned by 3 degrees about (2, 0): the ranges are its perpendicular
  // distances. For the centreline's direction alpha_c, the hybrid's offset must be the mean
  // of n(alpha_c).c_k + r_k (equal weights).
  const double alpha = degToRad(3.0), rho = 2.0 * std::cos(alpha);
  std::vector<double> ranges;
  std::vector<Point2> axisPoints;
  for (std::size_t k = 0; k < 3; ++k)
  {
    ranges.push_back(rho - kCentres[k].x * std::cos(alpha) - kCentres[k].y * std::sin(alpha));
    const double heading = std::atan2(kCentres[k].y, kCentres[k].x);
    axisPoints.push_back({kCentres[k].x + ranges[k] * std::cos(heading),
                          kCentres[k].y + ranges[k] * std::sin(heading)});
  }
  const auto centreline = fitLineThroughPoints(axisPoints, kEqualSigmas);
  const auto hybrid = fitLineHybrid(axisPoints, kCentres, ranges, kEqualSigmas);
  ASSERT_TRUE(centreline && hybrid);
  EXPECT_NEAR(hybrid->alpha, centreline->alpha, 1e-12);
  double expectedRho = 0;
  for (std::size_t k = 0; k < 3; ++k)
    expectedRho += (kCentres[k].x * std::cos(hybrid->alpha) +
                    kCentres[k].y * std::sin(hybrid->alpha) + ranges[k]) / 3.0;
  EXPECT_NEAR(hybrid->rho, expectedRho, 1e-12);
  // Its offset error is far below the centreline's (about 9 cm, see the test above).
  EXPECT_LT(std::abs(hybrid->rho - rho), 0.01);
  EXPECT_GT(std::abs(centreline->rho - rho), 0.05);
  // Covariance: alpha's variance is the centreline's; the matrix is positive definite.
  EXPECT_NEAR(hybrid->covariance(1, 1), centreline->covariance(1, 1), 1e-15);
  EXPECT_GT(hybrid->covariance.determinant(), 0.0);
}

TEST(DetectLineFit, RayMeetsLineOnlyInFront)
{
  const auto hit = rayMeetsLine({0, 0}, degToRad(45.0), 1.0, 0.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->x, 1.0, 1e-12);
  EXPECT_NEAR(hit->y, 1.0, 1e-12);
  EXPECT_FALSE(rayMeetsLine({0, 0}, kPi, 1.0, 0.0));       // pointing away
  EXPECT_FALSE(rayMeetsLine({0, 0}, kPi / 2, 1.0, 0.0));   // parallel
}

TEST(DetectLineDetector, BothFitsOnTheHandBuiltWallWithEndpointsOnTheMiddleBeamEdges)
{
  const auto ring = synthetic::uniformRing();
  const SonarScan scan = synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 2.0, 0.0);
  LineDetectorOptions options;
  options.extent = LineExtent::BeamEdges;
  options.rangeStdFraction = 0;  // equal weights: the centreline result is the mean above
  // Tangent: exact. Centreline: the biased mean. Hybrid: the centreline's direction (exact
  // here by symmetry) with the tangent offset, so exact too.
  for (auto fit : {LineFitMethod::Tangent, LineFitMethod::Centerline, LineFitMethod::Hybrid})
  {
    options.fit = fit;
    const auto lines = LineDetector(options).detect(scan);
    ASSERT_EQ(lines.size(), 1u);
    const LineFeature& line = lines[0];
    const double expectedRho =
        fit == LineFitMethod::Centerline ? (2.0 + 2.0 * sideCentrelineX()) / 3.0 : 2.0;
    EXPECT_NEAR(line.rho, expectedRho, 1e-9);
    EXPECT_NEAR(line.alpha, 0.0, 1e-9);
    EXPECT_EQ(ring->sensor(line.middleSensor).id, 0);
    // Endpoints: the middle beam's edges from (0.2, 0) at -+11.25 degrees meet x = rho.
    const double halfWidth = (expectedRho - 0.2) * std::tan(degToRad(11.25));
    EXPECT_NEAR(line.endpointA.x, expectedRho, 1e-9);
    EXPECT_NEAR(line.endpointA.y, -halfWidth, 1e-9);
    EXPECT_NEAR(line.endpointB.x, expectedRho, 1e-9);
    EXPECT_NEAR(line.endpointB.y, halfWidth, 1e-9);
    // Covariance of (rho, alpha): symmetric positive definite.
    EXPECT_NEAR(line.covariance(0, 1), line.covariance(1, 0), 1e-15);
    EXPECT_GT(line.covariance.determinant(), 0.0);
  }
}

TEST(DetectLineDetector, EndpointsAreTheTransducersFeetWidenedByTheMargin)
{
  // The 0.2 m ring's sonars at -22.5, 0 and 22.5 degrees face the wall x = 2: each hears it
  // at its perpendicular foot (2, y_k) with y_k = 0.2 sin(heading_k), so the readings say the
  // wall exists at y = -0.0765, 0 and 0.0765 and nothing about it beyond. The segment is the
  // outer feet moved extent_margin_m outwards: y = -+(0.2 sin 22.5 deg + margin), on x = rho
  // (for the centreline fit too, whose rho is short of the wall: the feet on its own line).
  const auto ring = synthetic::uniformRing();
  const SonarScan scan = synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 2.0, 0.0);
  const double outerFoot = 0.2 * std::sin(degToRad(22.5));
  for (const double margin : {0.0, 0.05})
    for (auto fit : {LineFitMethod::Tangent, LineFitMethod::Centerline})
    {
      LineDetectorOptions options;
      options.fit = fit;
      options.extentMargin = margin;
      const auto lines = LineDetector(options).detect(scan);
      ASSERT_EQ(lines.size(), 1u);
      const LineFeature& line = lines[0];
      EXPECT_NEAR(line.endpointA.x, line.rho, 1e-9);
      EXPECT_NEAR(line.endpointB.x, line.rho, 1e-9);
      EXPECT_NEAR(std::min(line.endpointA.y, line.endpointB.y), -(outerFoot + margin), 1e-9);
      EXPECT_NEAR(std::max(line.endpointA.y, line.endpointB.y), outerFoot + margin, 1e-9);
    }
}

TEST(DetectLineDetector, FeetOfAnObliqueWallFromAnyRobotPose)
{
  // The wall x cos(a) + y sin(a) = 2.5 with a = 2 degrees (inside the 5-degree normal
  // tolerance of a 16-ring and the 25-degree lobe of the side sonars), seen by a robot at
  // (0.3, -0.4, 0): the transducers of sonars 15, 0 and 1 sit at c_k = 0.2 (cos h_k, sin h_k)
  // in the robot frame; in that frame the wall is rho' = 2.5 - (0.3 cos a - 0.4 sin a) and
  // each foot is c_k + (rho' - n.c_k) n. The ends are the feet of sonars 15 and 1 along the
  // direction (-sin a, cos a), margin 0.
  const auto ring = synthetic::uniformRing();
  const double a = degToRad(2.0);
  const Pose2 robot(0.3, -0.4, 0.0);
  const SonarScan scan = synthetic::wallEchoScan(ring, robot, 2.5, a);
  LineDetectorOptions options;
  options.extentMargin = 0.0;
  const auto lines = LineDetector(options).detect(scan);
  ASSERT_EQ(lines.size(), 1u);
  const double rho = 2.5 - (0.3 * std::cos(a) - 0.4 * std::sin(a));
  const Eigen::Vector2d n(std::cos(a), std::sin(a));
  auto foot = [&](double heading) {
    const Eigen::Vector2d c = 0.2 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    return Eigen::Vector2d(c + (rho - n.dot(c)) * n);
  };
  const Eigen::Vector2d low = foot(-degToRad(22.5)), high = foot(degToRad(22.5));
  const LineFeature& line = lines[0];
  EXPECT_NEAR(line.rho, rho, 1e-9);
  EXPECT_NEAR(line.alpha, a, 1e-9);
  EXPECT_NEAR(line.endpointA.x, low.x(), 1e-9);
  EXPECT_NEAR(line.endpointA.y, low.y(), 1e-9);
  EXPECT_NEAR(line.endpointB.x, high.x(), 1e-9);
  EXPECT_NEAR(line.endpointB.y, high.y(), 1e-9);
}

TEST(DetectLineDetector, NeedsTheMiddleReadingShortest)
{
  // Sensor 0 reads longer than both neighbours: similar ranges, but the surface faces a side
  // beam more directly than the middle one (condition 2 of the paper), so no line.
  const auto ring = synthetic::uniformRing();
  SonarScan scan{ring, std::vector<std::optional<double>>(ring->size())};
  const std::size_t right = *ring->indexOfId(15), middle = *ring->indexOfId(0),
                    left = *ring->indexOfId(1);
  scan.ranges[right] = 1.80;
  scan.ranges[middle] = 1.85;
  scan.ranges[left] = 1.80;
  EXPECT_TRUE(LineDetector(LineDetectorOptions{}).detect(scan).empty());
  scan.ranges[middle] = 1.78;
  EXPECT_EQ(LineDetector(LineDetectorOptions{}).detect(scan).size(), 1u);
}

TEST(DetectLineDetector, DisabledFindsNothing)
{
  const auto ring = synthetic::uniformRing();
  LineDetectorOptions options;
  options.enabled = false;
  EXPECT_TRUE(
      LineDetector(options).detect(synthetic::wallEchoScan(ring, Pose2(0, 0, 0), 2.0, 0.0)).empty());
}

TEST(DetectLineFit, TangentCovarianceIsTheRangeNoisePropagatedThroughTheFit)
{
  // Monte Carlo: the wall x = 2 turned by 3 degrees, read by the three sonars with Gaussian
  // range noise of the given sigmas. The sample covariance of the fitted (rho, alpha) over
  // 4000 trials must match the reported covariance (the first-order propagation, no residual
  // scaling): each variance within 10 % (the sampling error of a variance from 4000 draws is
  // about 2.2 %, the linearisation error far smaller at these noise levels).
  const double alpha = degToRad(3.0), rho = 2.0 * std::cos(alpha);
  const std::vector<double> sigmas{0.012, 0.011, 0.012};
  std::vector<double> exact;
  for (std::size_t k = 0; k < 3; ++k)
    exact.push_back(rho - kCentres[k].x * std::cos(alpha) - kCentres[k].y * std::sin(alpha));
  const auto reported = fitLineTangentToCircles(kCentres, exact, sigmas, 0.0);
  ASSERT_TRUE(reported);
  std::mt19937 rng(42);
  std::normal_distribution<double> unit(0.0, 1.0);
  constexpr int kTrials = 4000;
  std::vector<Eigen::Vector2d> fits;
  for (int trial = 0; trial < kTrials; ++trial)
  {
    std::vector<double> noisy = exact;
    for (std::size_t k = 0; k < 3; ++k) noisy[k] += sigmas[k] * unit(rng);
    const auto line = fitLineTangentToCircles(kCentres, noisy, sigmas, 0.0);
    ASSERT_TRUE(line);
    fits.emplace_back(line->rho, angleDifference(line->alpha, alpha));
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& f : fits) mean += f / kTrials;
  Eigen::Matrix2d sample = Eigen::Matrix2d::Zero();
  for (const auto& f : fits) sample += (f - mean) * (f - mean).transpose() / (kTrials - 1);
  EXPECT_NEAR(sample(0, 0) / reported->covariance(0, 0), 1.0, 0.10);
  EXPECT_NEAR(sample(1, 1) / reported->covariance(1, 1), 1.0, 0.10);
  const double correlation = sample(0, 1) / std::sqrt(sample(0, 0) * sample(1, 1));
  const double reportedCorrelation =
      reported->covariance(0, 1) / std::sqrt(reported->covariance(0, 0) * reported->covariance(1, 1));
  EXPECT_NEAR(correlation, reportedCorrelation, 0.05);
  // Three readings, two parameters: one degree of freedom in the residual.
  EXPECT_EQ(reported->residualDof, 1);
  EXPECT_NEAR(reported->residualChiSquare, 0.0, 1e-12);  // exact ranges
}

TEST(DetectLineDetector, RejectsTripletsThatNoWallExplains)
{
  // Middle 1.80 m, both sides 1.88 m: similar (within 0.1 m + 5 %) and the middle shortest,
  // but a wall facing the middle sonar makes the sides read only 0.015 m longer (0.2 m ring,
  // 22.5 degrees): 6.5 cm too long for both, which no line tangent to the three circles
  // explains (residual chi-square about 23 with 1 dof, above the 99 % quantile 6.63 under the
  // default range noise). With the test off (probability 1) the triplet gives a line.
  const auto ring = synthetic::uniformRing();
  SonarScan scan{ring, std::vector<std::optional<double>>(ring->size())};
  scan.ranges[*ring->indexOfId(15)] = 1.88;
  scan.ranges[*ring->indexOfId(0)] = 1.80;
  scan.ranges[*ring->indexOfId(1)] = 1.88;
  LineDetectorOptions options;
  EXPECT_TRUE(LineDetector(options).detect(scan).empty());
  options.residualChi2Probability = 1.0;
  EXPECT_EQ(LineDetector(options).detect(scan).size(), 1u);
  // A reading pattern a wall does produce passes the test: the sides 0.0152 m longer.
  options.residualChi2Probability = 0.99;
  scan.ranges[*ring->indexOfId(15)] = scan.ranges[*ring->indexOfId(1)] = 1.80 + 0.2 * (1 - std::cos(kSide));
  EXPECT_EQ(LineDetector(options).detect(scan).size(), 1u);
}

TEST(DetectChiSquareQuantiles, TabulatedValuesAreTheDistributionsQuantiles)
{
  // Two degrees of freedom: the chi-square is exponential with mean 2, its p-quantile
  // -2 ln(1 - p); one degree: the square of the normal's (1 + p) / 2 quantile, 2.5758^2.
  const ChiSquareQuantiles q(0.99, 4);
  EXPECT_NEAR(q(2), -2.0 * std::log(0.01), 1e-9);
  EXPECT_NEAR(q(1), 6.634896601021214, 1e-9);
  // Beyond the table the same function answers: 10 dof at 0.99 is 23.209 (tables).
  EXPECT_NEAR(q(10), 23.20925116, 1e-6);
  EXPECT_DOUBLE_EQ(ChiSquareQuantiles(0.99, 16)(10), q(10));
  EXPECT_DOUBLE_EQ(q.probability(), 0.99);
}

TEST(DetectLineDetector, APioneerTripletWhoseDirectionIsNotResolvedIsNoLine)
{
  // The Pioneer's 50 / 30 / 10 degree triplet (ids 1, 2, 3) with the 5 degree normal tolerance
  // of config/pioneer_p3dx.ini, default range noise (2 mm and 0.5 % of the range, independent:
  // sigma = sqrt(0.002^2 + (0.005 d)^2)).
  //  - A corner reflector (a door frame's concave corner) 2.3 m out on the 30 degree axis: each
  //    sonar reads its distance to that point, 2.30954 / 2.3 / 2.31052 m. The sides sit 9-10 mm
  //    behind the middle along the axis, so the middle is shortest, and a tangent line fits the
  //    three circles to within a millimetre: the fit's normal is the point's bearing, 30 deg.
  //  - The fit's direction variance, rho eliminated, is 1 / sum w_k (u_k - u_mean)^2, u_k the
  //    transducers' positions along the line (0.0461, -0.0065, -0.0596 m: 0.106 m across),
  //    w_k = 1 / sigma_k^2 with sigma = sqrt(0.002^2 + 0.0115^2) = 0.01167 m: alpha sigma 8.99
  //    deg (10.39 deg times 0.01167 / 0.0135 when the two parts were summed), past the
  //    tolerance.
  //  - A wall 0.8 m from the middle transducer, normal 30 deg (ranges 0.80894 / 0.8 / 0.80991
  //    m), sigma sqrt(0.002^2 + 0.004^2) = 0.00447 m: alpha sigma 3.46 deg, inside the
  //    tolerance.
  // Without reject_unresolved_normal both are lines; with it only the wall is.
  const auto ring = synthetic::pioneerFrontRing();
  const std::size_t left = *ring->indexOfId(1), middle = *ring->indexOfId(2),
                    right = *ring->indexOfId(3);
  const auto scanOf = [&](double l, double m, double r) {
    SonarScan scan{ring, std::vector<std::optional<double>>(ring->size())};
    scan.ranges[left] = l;
    scan.ranges[middle] = m;
    scan.ranges[right] = r;
    return scan;
  };
  const SonarScan corner = scanOf(2.309541810, 2.3, 2.310523338);
  const SonarScan wall = scanOf(0.808944864, 0.8, 0.809911543);
  LineDetectorOptions options;
  options.maxNormalDeviation = degToRad(5.0);

  const auto cornerLines = LineDetector(options).detect(corner);
  ASSERT_EQ(cornerLines.size(), 1u);  // the phantom: a point reflector taken for a wall
  EXPECT_NEAR(radToDeg(cornerLines[0].alpha), 30.0, 0.1);
  EXPECT_NEAR(radToDeg(std::sqrt(cornerLines[0].covariance(1, 1))), 8.99, 0.01);
  const auto wallLines = LineDetector(options).detect(wall);
  ASSERT_EQ(wallLines.size(), 1u);
  EXPECT_NEAR(radToDeg(wallLines[0].alpha), 30.0, 1e-6);
  EXPECT_NEAR(radToDeg(std::sqrt(wallLines[0].covariance(1, 1))), 3.46, 0.01);

  options.rejectUnresolvedNormal = true;
  EXPECT_TRUE(LineDetector(options).detect(corner).empty());
  EXPECT_EQ(LineDetector(options).detect(wall).size(), 1u);
  // The rule compares with the tolerance in force: at 9.5 degrees the corner's line is back.
  options.maxNormalDeviation = degToRad(9.5);
  EXPECT_EQ(LineDetector(options).detect(corner).size(), 1u);
}

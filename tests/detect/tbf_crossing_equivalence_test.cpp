// The fast crossing test TBF runs (ArcCrossingTest) against the exact computation it replaced
// (intersectArcs, then the theta_t filter), on the arcs of the committed simulated rawlogs:
// every new reading's arc against the arcs of the ten steps before it, as TBF's window pairs
// them. The points must be the same numbers, bit for bit, so that no detection changes.
#include <gtest/gtest.h>
#include <sonarslam/core/angle.h>
#include <sonarslam/core/sonar_ring.h>
#include <sonarslam/detect/arc_intersection.h>
#include <sonarslam/io/rawlog_reader.h>

#include <cstring>
#include <deque>
#include <optional>
#include <string>

using namespace sonarslam;
using namespace sonarslam::detect;

namespace
{
struct Counts
{
  std::size_t pairs = 0, crossings = 0;
};

/// Compares both ways on the first `maxSteps` steps of a committed rawlog; fails the test at
/// the first pair that differs.
Counts compareOn(const std::string& name, std::size_t maxSteps)
{
  const io::Run run =
      io::readRun(std::string(SONARSLAM_SOURCE_DIR) + "/datasets/" + name + ".rawlog");
  const std::optional<double> minAngles[] = {std::nullopt, degToRad(20.0)};
  const ArcCrossingTest tests[] = {ArcCrossingTest(minAngles[0]), ArcCrossingTest(minAngles[1])};
  struct Stored
  {
    SonarArc arc;
    ArcBounds bounds;
  };
  std::deque<std::vector<Stored>> window;  // the arcs of the last ten steps
  Counts counts;
  for (std::size_t k = 0; k < run.steps.size() && k < maxSteps; ++k)
  {
    const Step& step = run.steps[k];
    std::vector<Stored> arcs;
    for (std::size_t i = 0; i < step.scan.ranges.size(); ++i)
      if (step.scan.ranges[i])
      {
        const SonarArc arc = makeArc(step.odometry, *step.scan.ring, i, *step.scan.ranges[i]);
        arcs.push_back({arc, ArcBounds::of(arc)});
      }
    for (const Stored& current : arcs)
      for (const auto& slot : window)
        for (const Stored& past : slot)
          for (int t = 0; t < 2; ++t)
          {
            std::vector<Point2> expected;
            for (const ArcIntersection& c : intersectArcs(current.arc, past.arc))
              if (!minAngles[t] || c.angle > *minAngles[t]) expected.push_back(c.point);
            Point2 got[2];
            const int n =
                tests[t].crossings(current.arc, current.bounds, past.arc, past.bounds, got);
            ++counts.pairs;
            counts.crossings += expected.size();
            EXPECT_EQ(std::size_t(n), expected.size()) << name << " step " << k;
            if (std::size_t(n) != expected.size()) return counts;
            for (int j = 0; j < n; ++j)
              if (std::memcmp(&got[j].x, &expected[j].x, sizeof(double)) != 0 ||
                  std::memcmp(&got[j].y, &expected[j].y, sizeof(double)) != 0)
              {
                ADD_FAILURE() << name << " step " << k << ": crossing " << j << " differs";
                return counts;
              }
          }
    window.push_back(std::move(arcs));
    if (window.size() > 10) window.pop_front();
  }
  return counts;
}
}  // namespace

TEST(DetectTbfCrossings, FastTestEqualsExactOnTheCommittedLogs)
{
  for (const char* name : {"poles", "home_like", "pioneer_office"})
  {
    const Counts counts = compareOn(name, 600);
    // Enough pairs that cross for the comparison to mean something (most pairs of a ring's
    // readings do not: about 1 % of them cross on poles and home_like).
    EXPECT_GT(counts.crossings, 1000u) << name;
    EXPECT_GT(counts.pairs, 100000u) << name;
  }
}

// Each result file's codec reads back what it wrote, and its files' bytes are what the README
// documents (the formats stay those of the earlier writers).
#include "temporary_path.h"

#include "results/csv_table.h"
#include <sonarslam/results/features_csv.h>
#include <sonarslam/results/map_json.h>
#include <sonarslam/results/metrics.h>
#include <sonarslam/results/readings_csv.h>
#include <sonarslam/results/row_file.h>
#include <sonarslam/results/slam_csv.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace sonarslam;
using namespace sonarslam::results;

namespace
{
std::string contents(const std::string& path)
{
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

template <typename Call>
std::string errorOf(Call call)
{
  try
  {
    call();
  }
  catch (const FormatError& e)
  {
    return e.what();
  }
  return "no error";
}

/// Writes a version-1 map.json of one landmark of `type` at (1, 2), unit covariance, with the
/// JSON members `extra` (",\"radius\":0.1", say) after its required ones.
void writeOneLandmarkMap(const std::string& path, const std::string& type, const std::string& extra = "")
{
  std::ofstream(path) << R"({"format":"sonarslam-map","version":1,"landmarks":[{"id":0,"type":")" + type +
                             R"(","params":[1,2],"covariance":[[1,0],[0,1]])" + extra + "}]}";
}

/// The error reading such a map gives ("no error" when it reads).
std::string errorOfOneLandmarkMap(const std::string& path, const std::string& type, const std::string& extra)
{
  writeOneLandmarkMap(path, type, extra);
  return errorOf([&] { readMapJson(path); });
}
}  // namespace

TEST(ResultsCodecs, MapJsonRoundTripKeepsEveryField)
{
  Landmark point;
  point.id = 4;
  point.params = {1.5, -2};
  point.covariance << 0.01, 0.002, 0.002, 0.03;
  point.observations = 7;
  Landmark line;
  line.id = 9;
  line.type = LandmarkType::Line;
  line.params = {2, 0.25};
  line.covariance << 0.04, 0, 0, 0.001;
  line.extent = std::array<Point2, 2>{Point2(0, 1), Point2(3, 1)};
  line.observations = 12;
  const auto path = test_support::temporaryPath("map.json");
  writeMapJson(path, {point, line});
  const auto back = readMapJson(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 4);
  EXPECT_EQ(back[0].type, LandmarkType::Point);
  EXPECT_FALSE(back[0].extent);
  EXPECT_EQ(back[0].covariance, point.covariance);
  EXPECT_EQ(back[1].type, LandmarkType::Line);
  ASSERT_TRUE(back[1].extent);
  EXPECT_EQ((*back[1].extent)[1].x, 3);
  EXPECT_EQ(back[1].observations, 12);
  // A second landmark with id 4 is an error naming the entry.
  point.type = LandmarkType::Point;
  writeMapJson(path, {point, point});
  EXPECT_NE(errorOf([&] { readMapJson(path); }).find("landmarks[1]: duplicate id 4"), std::string::npos);
}

TEST(ResultsCodecs, MapJsonCarriesPointRadiiAndOldMapsHaveNone)
{
  // A cylinder landmark's radius goes out and comes back; a point without "radius" (every
  // map before cylinder landmarks) reads as radius 0; a negative radius or one on a line is
  // an error naming the entry.
  Landmark column;
  column.id = 2;
  column.params = {3, 2.5};
  column.covariance << 1e-4, 0, 0, 1e-4;
  column.radius = 0.1875;
  const auto path = test_support::temporaryPath("radius_map.json");
  writeMapJson(path, {column});
  EXPECT_NE(contents(path).find("\"radius\": 0.1875"), std::string::npos) << contents(path);
  EXPECT_EQ(readMapJson(path).at(0).radius, 0.1875);
  writeOneLandmarkMap(path, "point");
  EXPECT_EQ(readMapJson(path).at(0).radius, 0.0);
  EXPECT_NE(errorOfOneLandmarkMap(path, "point", R"(,"radius":-0.1)").find("landmarks[0]: 'radius' is negative"),
            std::string::npos);
  EXPECT_NE(errorOfOneLandmarkMap(path, "line", R"(,"radius":0.1)").find("landmarks[0]: 'radius' on a line"),
            std::string::npos);
}

TEST(ResultsCodecs, MapJsonCarriesTheSideAWallWasSeenFrom)
{
  // A wall's facing (the unit normal towards the side it was heard from) goes out and comes
  // back; a line without it (every map before session 17) has none, so either side; one on a
  // point or of length other than 1 is an error naming the entry.
  Landmark wall;
  wall.type = LandmarkType::Line;
  wall.params = {2, 0};
  wall.covariance << 1e-4, 0, 0, 1e-4;
  wall.facing = Point2{-1, 0};
  const auto path = test_support::temporaryPath("facing_map.json");
  writeMapJson(path, {wall});
  ASSERT_TRUE(readMapJson(path).at(0).facing.has_value()) << contents(path);
  EXPECT_EQ(readMapJson(path).at(0).facing->x, -1.0);
  EXPECT_EQ(readMapJson(path).at(0).facing->y, 0.0);
  writeOneLandmarkMap(path, "line");
  EXPECT_FALSE(readMapJson(path).at(0).facing.has_value());
  EXPECT_NE(errorOfOneLandmarkMap(path, "line", R"(,"facing":[2,0])").find("landmarks[0]: 'facing' is not a unit vector"),
            std::string::npos);
  EXPECT_NE(errorOfOneLandmarkMap(path, "point", R"(,"facing":[1,0])").find("landmarks[0]: 'facing' on a point"),
            std::string::npos);
}

TEST(ResultsCodecs, MapJsonStartsWithItsFormatAndVersion)
{
  const auto path = test_support::temporaryPath("versioned_map.json");
  writeMapJson(path, {});
  EXPECT_EQ(contents(path), "{\n \"format\": \"sonarslam-map\",\n \"version\": 1,\n \"landmarks\": []\n}\n");
}

TEST(ResultsCodecs, MapJsonOfAnotherVersionOrWithoutOneIsRejectedNamingIt)
{
  const auto path = test_support::temporaryPath("other_map.json");
  const std::string entry =
      R"({"id":0,"type":"point","params":[1,2],"covariance":[[1,0],[0,1]],"observations":3})";
  // Version 2 (a future map frame): the file and the version found.
  std::ofstream(path) << R"({"format":"sonarslam-map","version":2,"landmarks":[)" + entry + "]}";
  std::string message = errorOf([&] { readMapJson(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("map version 2 is not supported"), std::string::npos) << message;
  std::ofstream(path) << R"({"format":"sonarslam-map","version":"1","landmarks":[]})";
  EXPECT_NE(errorOf([&] { readMapJson(path); }).find("'version' is \"1\", not an integer"),
            std::string::npos);
  std::ofstream(path) << R"({"format":"other-map","version":1,"landmarks":[]})";
  EXPECT_NE(errorOf([&] { readMapJson(path); }).find("'format' is \"other-map\""), std::string::npos);
  // No version and not what an earlier sonarslam wrote (an extra key; an entry without the
  // 'observations' every earlier writer wrote): rejected, saying why.
  std::ofstream(path) << R"({"frame":"gps","landmarks":[)" + entry + "]}";
  message = errorOf([&] { readMapJson(path); });
  EXPECT_NE(message.find(path + ": no 'version' field"), std::string::npos) << message;
  EXPECT_NE(message.find("keys other than 'landmarks'"), std::string::npos) << message;
  std::ofstream(path) << R"({"landmarks":[{"id":0,"type":"point","params":[1,2],"covariance":[[1,0],[0,1]]}]})";
  EXPECT_NE(errorOf([&] { readMapJson(path); }).find("landmarks[0] has no 'observations'"),
            std::string::npos);
}

TEST(ResultsCodecs, MapJsonWrittenBeforeVersionsIsStillRead)
{
  // The layout of every map.json sonarslam wrote before the version field (the bytes of
  // writeMapJson then: keys sorted, one-space indent): same frame as version 1, so it reads
  // as it did.
  const auto path = test_support::temporaryPath("unversioned_map.json");
  std::ofstream(path) << R"({
 "landmarks": [
  {"covariance": [[0.01, 0.002], [0.002, 0.03]], "id": 4, "observations": 7,
   "params": [1.5, -2.0], "type": "point"},
  {"covariance": [[0.04, 0.0], [0.0, 0.001]], "extent": [[0.0, 1.0], [3.0, 1.0]], "id": 9,
   "observations": 12, "params": [2.0, 0.25], "type": "line"}
 ]
}
)";
  const auto map = readMapJson(path);
  ASSERT_EQ(map.size(), 2u);
  EXPECT_EQ(map[0].params, Eigen::Vector2d(1.5, -2.0));
  EXPECT_EQ(map[1].observations, 12);
  ASSERT_TRUE(map[1].extent);
  EXPECT_EQ((*map[1].extent)[1].x, 3.0);
}

TEST(ResultsCodecs, AssociationsRowIsTheDocumentedLine)
{
  Association a;
  a.step = 3;
  a.time = 0.25;
  a.landmarkId = 2;
  a.type = LandmarkType::Line;
  a.measurement = {1.5, -0.5};
  a.covariance << 0.01, 0.001, 0.001, 0.02;
  a.initialised = true;
  // 17 significant digits, as short as reads back: 0.25 and 1.5 are exact binary fractions.
  EXPECT_EQ(associationRow(a), "3,0.25,2,line,1.5,-0.5,0.01,0.001,0.02,1\n");
  const auto path = test_support::temporaryPath("associations.csv");
  writeAssociationsCsv(path, {a});
  EXPECT_EQ(contents(path), associationsHeader() + associationRow(a));
  const auto back = readAssociationsCsv(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].measurement, a.measurement);
  EXPECT_EQ(back[0].covariance, a.covariance);
  EXPECT_TRUE(back[0].initialised);
  // A line with a negative rho is not a normalised measurement.
  std::ofstream(path) << associationsHeader() << "3,0.25,2,line,-1.5,-0.5,0.01,0.001,0.02,1\n";
  EXPECT_NE(errorOf([&] { readAssociationsCsv(path); }).find(":2: column 'z0'"), std::string::npos);
}

TEST(ResultsCodecs, InnovationsSetNonFiniteRowsAsideWithTheirLines)
{
  const auto path = test_support::temporaryPath("innovations.csv");
  std::ofstream(path) << innovationsHeader() << "0,0,1,point,0.1,-0.1,0.2,0.2,2,0.1,0.1\n"
                      << "1,0.1,1,point,nan,0.1,0.2,0.2,2,0.1,0.1\n";
  const InnovationLog log = readInnovationsCsv(path);
  ASSERT_EQ(log.rows.size(), 1u);
  EXPECT_EQ(log.rows[0].innovation.y(), -0.1);
  ASSERT_EQ(log.nonFiniteLines.size(), 1u);
  EXPECT_EQ(log.nonFiniteLines[0], 3u);  // header is line 1
}

TEST(ResultsCodecs, InnovationsKeepTheirComponentsAndOldFilesHaveTwo)
{
  // A range reading's row measures one component; a file written before the column existed
  // has two per row.
  const auto path = test_support::temporaryPath("innovations.csv");
  Innovation range;
  range.step = 4;
  range.landmarkId = 2;
  range.innovation = {0.01, 0.0};
  range.bound2Sigma = {0.03, 0.0};
  range.bound2SigmaAlone = {0.01, 0.0};
  range.components = 1;
  writeInnovationsCsv(path, {range});
  const InnovationLog back = readInnovationsCsv(path);
  ASSERT_EQ(back.rows.size(), 1u);
  EXPECT_EQ(back.rows[0].components, 1);
  EXPECT_EQ(back.rows[0].innovation.x(), 0.01);
  EXPECT_EQ(back.rows[0].bound2SigmaAlone, range.bound2SigmaAlone);
  // Before the bounds alone (session 22) they are the bounds; before the components, two.
  std::ofstream(path) << "step,time,landmark_id,type,nu0,nu1,bound0,bound1\n0,0,1,point,0.1,-0.1,0.2,0.3\n";
  EXPECT_EQ(readInnovationsCsv(path).rows.at(0).components, 2);
  EXPECT_EQ(readInnovationsCsv(path).rows.at(0).bound2SigmaAlone, Eigen::Vector2d(0.2, 0.3));
  std::ofstream(path) << innovationsHeader() << "0,0,1,point,0.1,-0.1,0.2,0.2,3,0.1,0.1\n";
  EXPECT_NE(errorOf([&] { readInnovationsCsv(path); }).find("column 'components'"), std::string::npos);
}

TEST(ResultsCodecs, PoseCovarianceRoundTripIsSymmetric)
{
  PoseCovariance p;
  p.step = 1;
  p.time = 0.1;
  p.covariance << 1, 2, 3, 2, 4, 5, 3, 5, 6;
  const auto path = test_support::temporaryPath("ekf_covariance.csv");
  writePoseCovarianceCsv(path, {p});
  EXPECT_EQ(contents(path), "step,time,pxx,pxy,pxt,pyy,pyt,ptt\n1,0.10000000000000001,1,2,3,4,5,6\n");
  EXPECT_EQ(readPoseCovarianceCsv(path)[0].covariance, p.covariance);
}

TEST(ResultsCodecs, FeaturesCsvReadsBackTheWorldPositions)
{
  detect::StepFeatures f;
  f.odometry = Pose2(1, 0, M_PI / 2);  // robot at (1, 0) facing +y: robot (1, 0) is world (1, 1)
  detect::PointFeature p;
  p.position = Point2(1, 0);
  f.points.push_back(p);
  detect::LineFeature l;
  l.rho = 2;
  l.endpointA = Point2(2, -1);
  l.endpointB = Point2(2, 1);
  f.lines.push_back(l);
  const auto path = test_support::temporaryPath("features.csv");
  writeFeaturesCsv(path, {f}, {Step{}});
  const WorldFeatures back = readFeaturesCsv(path);
  ASSERT_EQ(back.points.size(), 1u);
  EXPECT_NEAR(back.points[0].x, 1, 1e-9);
  EXPECT_NEAR(back.points[0].y, 1, 1e-9);
  ASSERT_EQ(back.lines.size(), 1u);
  EXPECT_NEAR(back.lines[0][0].x, 2, 1e-9);  // robot (2, -1) -> world (1 + 1, 0 + 2)
  EXPECT_NEAR(back.lines[0][0].y, 2, 1e-9);
  const WorldFeatures direct = worldFeatures({f});
  EXPECT_NEAR(direct.lines[0][1].x, 0, 1e-9);  // robot (2, 1) -> world (1 - 1, 2)
}

TEST(ResultsCodecs, MetricsMergeKeepsOtherEstimatorsAndRejectsNulls)
{
  const auto path = test_support::temporaryPath("metrics.json");
  std::filesystem::remove(path);
  Metrics metrics;
  eval::TrajectoryFigures ekf;
  ekf.finalError = {1.5, -2, 0.25};
  ekf.ateRmse = 0.125;
  metrics.setTrajectory("ekf", ekf);  // no RPE pairs: no rpe entries
  EXPECT_FALSE(metrics.number({"rpe_per_m", "ekf"}));
  writeMetricsJson(path, metrics);
  mergeIntoMetricsJson(path, {{"ate_rmse_m", {{"smoother", 0.0625}}}});
  const Metrics back = readMetricsJson(path);
  EXPECT_EQ(back.number({"ate_rmse_m", "ekf"}), 0.125);
  EXPECT_EQ(back.number({"ate_rmse_m", "smoother"}), 0.0625);
  EXPECT_EQ(back.trajectory("ekf")->finalError.yMm, -2);
  EXPECT_THROW(mergeIntoMetricsJson(path, {{"ate_rmse_m", nullptr}}), std::invalid_argument);
}

TEST(ResultsCodecs, RowFileIsAbsentUntilCommitted)
{
  const auto path = test_support::temporaryPath("rows.csv");
  std::filesystem::remove(path);
  {
    RowFile abandoned(path);
    abandoned.line("a\n");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  RowFile file(path, true);
  file.line("a\n");
  EXPECT_EQ(contents(file.temporaryPath()), "a\n");  // flushed line by line
  EXPECT_FALSE(std::filesystem::exists(path));
  file.commit();
  EXPECT_EQ(contents(path), "a\n");
}

TEST(ResultsCodecs, MalformedFilesNameFileLineAndField)
{
  const auto map = test_support::temporaryPath("a.json");
  std::ofstream(map) << R"({"format":"sonarslam-map","version":1,"landmarks":[{"id":0,"type":"point","params":[1,2]}]})";
  EXPECT_NE(errorOf([&] { readMapJson(map); }).find("landmarks[0]: missing field 'covariance'"),
            std::string::npos);
  std::ofstream(map) << R"({"landmarks":[{"id":0,)";
  EXPECT_NE(errorOf([&] { readMapJson(map); }).find("not valid JSON"), std::string::npos);
  const auto covariance = test_support::temporaryPath("c.csv");
  std::ofstream(covariance) << "step,time,pxx,pxy,pxt,pyy,pyt\n1,0.5,1,0,0,1,0\n";
  EXPECT_NE(errorOf([&] { readPoseCovarianceCsv(covariance); }).find("'ptt'"), std::string::npos);
  const auto ragged = test_support::temporaryPath("d.csv");
  std::ofstream(ragged) << "a,b\n1,2\n3\n";
  EXPECT_NE(errorOf([&] { CsvTable::read(ragged); }).find("d.csv:3"), std::string::npos);
  // features.csv has one spelling of its columns, the one writeFeaturesCsv writes.
  const auto features = test_support::temporaryPath("features.csv");
  std::ofstream(features) << "step,time,type,world_x,world_y,world_x0,world_y0,world_x1,world_y1\n";
  EXPECT_NE(errorOf([&] { readFeaturesCsv(features); }).find("world_end_a_x"), std::string::npos);
}

TEST(ResultsCodecs, MergesRelabelAssociationsThroughChainsAndRejectBadRows)
{
  // Landmark 5 merged into 3 at step 10, then 3 into 1 at step 20: every association of 5 or 3
  // is one of landmark 1 in the end; landmark 2 was never merged.
  const auto path = test_support::temporaryPath("merges.csv");
  std::ofstream(path) << mergesHeader() << mergeRow({10, 1.0, 5, 3}) << mergeRow({20, 2.0, 3, 1});
  const std::vector<LandmarkMerge> merges = readMergesCsv(path);
  ASSERT_EQ(merges.size(), 2u);
  EXPECT_EQ(merges[1].absorbedId, 3);
  std::vector<Association> rows(4);
  rows[0].landmarkId = 5, rows[1].landmarkId = 3, rows[2].landmarkId = 2, rows[3].landmarkId = 1;
  applyMerges(rows, merges);
  EXPECT_EQ(rows[0].landmarkId, 1);
  EXPECT_EQ(rows[1].landmarkId, 1);
  EXPECT_EQ(rows[2].landmarkId, 2);
  EXPECT_EQ(rows[3].landmarkId, 1);
  std::ofstream(path) << mergesHeader() << "4,0.4,7,7\n";
  EXPECT_NE(errorOf([&] { readMergesCsv(path); }).find("merges.csv:2: column 'into_id'"), std::string::npos);
  std::ofstream(path) << mergesHeader() << "4,0.4,7,6\n3,0.3,6,5\n";
  EXPECT_NE(errorOf([&] { readMergesCsv(path); }).find("step order"), std::string::npos);
}

TEST(ResultsCodecs, ReadingsRoundTripExactlyAndBadRowsAreNamed)
{
  // Numbers that need all 17 digits (1/3, pi/7) come back bit for bit.
  std::vector<ReadingUpdate> rows(2);
  rows[0] = {12, 1.2000000000000002, 4, LandmarkType::Line, Pose2(0.1 / 3, -0.2, 3.14159265358979 / 7),
             2.0 / 3, 0.012345678901234567};
  rows[1] = {13, 1.3, 9, LandmarkType::Point, Pose2(-0.15, 0.1, -1.5), 1.75, 0.02};
  const auto path = test_support::temporaryPath("readings.csv");
  writeReadingsCsv(path, rows);
  EXPECT_EQ(contents(path).substr(0, readingsHeader().size()),
            "step,time,landmark_id,type,sensor_x,sensor_y,sensor_yaw,range,sigma\n");
  const std::vector<ReadingUpdate> back = readReadingsCsv(path);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
  {
    EXPECT_EQ(back[i].step, rows[i].step);
    EXPECT_EQ(back[i].time, rows[i].time);
    EXPECT_EQ(back[i].landmarkId, rows[i].landmarkId);
    EXPECT_EQ(back[i].type, rows[i].type);
    EXPECT_EQ(back[i].transducer.x, rows[i].transducer.x);
    EXPECT_EQ(back[i].transducer.y, rows[i].transducer.y);
    EXPECT_EQ(back[i].transducer.phi, rows[i].transducer.phi);
    EXPECT_EQ(back[i].range, rows[i].range);
    EXPECT_EQ(back[i].sigma, rows[i].sigma);
  }
  // Malformed rows: the file, the line and the column.
  std::ofstream(path) << readingsHeader() << readingRow(rows[0]) << "13,1.3,9,point,-0.15,0.1,-1.5,1.75,0\n";
  EXPECT_NE(errorOf([&] { readReadingsCsv(path); }).find("readings.csv:3: column 'sigma': must be positive"),
            std::string::npos);
  std::ofstream(path) << readingsHeader() << "13,1.3,9,wall,-0.15,0.1,-1.5,1.75,0.02\n";
  EXPECT_NE(errorOf([&] { readReadingsCsv(path); }).find("readings.csv:2: column 'type'"), std::string::npos);
  std::ofstream(path) << readingsHeader() << "13,1.3,9,point,-0.15,x,-1.5,1.75,0.02\n";
  EXPECT_NE(errorOf([&] { readReadingsCsv(path); }).find("readings.csv:2"), std::string::npos);
  std::ofstream(path) << readingsHeader() << "13,1.3,9,point,-0.15,0.1,-1.5,-1.75,0.02\n";
  EXPECT_NE(errorOf([&] { readReadingsCsv(path); }).find("readings.csv:2: column 'range'"), std::string::npos);
  std::ofstream(path) << readingsHeader() << "13,1.3,9,point,-0.15,0.1,-1.5,1.75\n";
  EXPECT_NE(errorOf([&] { readReadingsCsv(path); }).find("readings.csv:2"), std::string::npos);
  std::ofstream(path) << "step,time,landmark_id,type,x,y,yaw,range,sigma\n";
  EXPECT_NE(errorOf([&] { readReadingsCsv(path); }).find("readings.csv:1: expected the header"), std::string::npos);
}

TEST(ResultsCodecs, MergesRelabelReadingsAsTheyDoAssociations)
{
  const std::vector<LandmarkMerge> merges{{10, 1.0, 5, 3}, {20, 2.0, 3, 1}};
  std::vector<ReadingUpdate> rows(3);
  rows[0].landmarkId = 5, rows[1].landmarkId = 3, rows[2].landmarkId = 2;
  applyMerges(rows, merges);
  EXPECT_EQ(rows[0].landmarkId, 1);
  EXPECT_EQ(rows[1].landmarkId, 1);
  EXPECT_EQ(rows[2].landmarkId, 2);
}

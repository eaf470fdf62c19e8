#include "result_folder_fixture.h"

#include <sonarslam/report/result_folder.h>
#include "report/scene_export.h"

#include <gtest/gtest.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CPointCloud.h>
#include <mrpt/opengl/CSetOfLines.h>
#include <mrpt/opengl/CSetOfObjects.h>

using namespace sonarslam;
using namespace sonarslam::report;

// The fixture has the room (4 walls, 4 corners), two maps of 2 points and 2 lines each, three
// estimated trajectories and the truth: grid + 2 world objects + 2 x 3 map objects + 4
// trajectories = 13 objects.
TEST(ReportScene, LoadsBackIntoACOpenGLSceneWithTheExpectedObjects)
{
  const auto dir = test_support::freshReportFolder("scene");
  test_support::writeCompleteResultFolder(dir);
  const ResultFolder folder = readResultFolder(dir);
  const TrueWorld world = test_support::roomWorld();
  const auto names = writeScene(dir + "/scene.3Dscene", folder, &world);
  ASSERT_EQ(names.size(), 13u);

  mrpt::opengl::COpenGLScene scene;
  ASSERT_TRUE(scene.loadFromFile(dir + "/scene.3Dscene"));
  EXPECT_EQ(scene.getViewport()->size(), 13u);
  for (const auto& name : names) EXPECT_TRUE(scene.getByName(name)) << name;

  const auto walls =
      std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(scene.getByName("true_walls"));
  ASSERT_TRUE(walls);
  EXPECT_EQ(walls->size(), 4u);
  const auto points =
      std::dynamic_pointer_cast<mrpt::opengl::CPointCloud>(scene.getByName("ekf_points"));
  ASSERT_TRUE(points);
  EXPECT_EQ(points->size(), 2u);
  const auto ellipses =
      std::dynamic_pointer_cast<mrpt::opengl::CSetOfObjects>(scene.getByName("ekf_point_ellipses"));
  ASSERT_TRUE(ellipses);
  EXPECT_EQ(std::distance(ellipses->begin(), ellipses->end()), 2);
  // 17 poses give a strip of 16 segments.
  const auto ekf =
      std::dynamic_pointer_cast<mrpt::opengl::CSetOfLines>(scene.getByName("trajectory_ekf"));
  ASSERT_TRUE(ekf);
  EXPECT_EQ(ekf->size(), 16u);
}

TEST(ReportScene, WithoutWorldOrMapsOnlyTheGridAndTrajectoriesRemain)
{
  const auto dir = test_support::freshReportFolder("scene_sparse");
  test_support::writeCompleteResultFolder(dir);
  ResultFolder folder = readResultFolder(dir);
  folder.ekfMap.reset();
  folder.smoothedMap.reset();
  const auto names = writeScene(dir + "/scene.3Dscene", folder, nullptr);
  EXPECT_EQ(names, (std::vector<std::string>{"grid", "trajectory_odometry", "trajectory_ekf",
                                             "trajectory_smoother", "trajectory_ground_truth"}));
  mrpt::opengl::COpenGLScene scene;
  ASSERT_TRUE(scene.loadFromFile(dir + "/scene.3Dscene"));
  EXPECT_EQ(scene.getViewport()->size(), 5u);
}

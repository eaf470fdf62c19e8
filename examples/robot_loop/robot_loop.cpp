// A robot's SLAM loop on sonarslam's facade: every entry of a rawlog is handed over as it
// would arrive from the robot's sensors, and the corrected pose is printed after each sonar
// ring, as a TUM line (time x y z qx qy qz qw), the format of `sonarslam slam`'s ekf.tum.
//
//   robot_loop <log.rawlog> [config.ini] [map.json to save]
//
// A sonar driver that publishes one range per ping (ROS sensor_msgs/Range per transducer,
// converted to a CObservationRange listing that sonar) is fine: once an observation of the
// sensor label has listed the whole ring (its geometry), each later one may list only the
// sonars that pinged, and only those are fresh readings of that step. A log of such
// observations (`sonarslam simulate` with [ring_timing] publish = fresh writes one) runs
// through this loop unchanged.

#include <sonarslam/sonarslam.h>

#include <mrpt/config/CConfigFileMemory.h>
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CObservationRange.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace
{
/// One TUM line per pose, with the precision `sonarslam slam` writes.
void printPose(double time, const mrpt::poses::CPosePDFGaussian& pose)
{
  const double phi = pose.mean.phi();
  std::printf("%.9f %.9f %.9f 0 0 0 %.9f %.9f\n", time, pose.mean.x(), pose.mean.y(),
              std::sin(0.5 * phi), std::cos(0.5 * phi));
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2 || argc > 4)
  {
    std::cerr << "usage: robot_loop <log.rawlog> [config.ini] [map.json to save]\n";
    return 2;
  }
  try
  {
    // Without a configuration: the built-in defaults, which equal config/default.ini.
    sonarslam::SonarSlam slam =
        argc >= 3 ? sonarslam::SonarSlam(std::string(argv[2]))
                  : sonarslam::SonarSlam(mrpt::config::CConfigFileMemory());
    mrpt::io::CFileGZInputStream file;
    if (!file.open(argv[1]))
    {
      std::cerr << "robot_loop: cannot open " << argv[1] << "\n";
      return 2;
    }
    auto archive = mrpt::serialization::archiveFrom(file);
    mrpt::obs::CActionCollection::Ptr action;
    for (;;)
    {
      mrpt::serialization::CSerializable::Ptr entry;
      try
      {
        entry = archive.ReadObject();
      }
      catch (const mrpt::serialization::CExceptionEOF&)
      {
        break;
      }
      const std::size_t before = slam.steps();
      double time = 0;
      try
      {
        if (auto a = std::dynamic_pointer_cast<mrpt::obs::CActionCollection>(entry))
          action = a;  // the movement that leads to the next sensory frame
        else if (auto frame = std::dynamic_pointer_cast<mrpt::obs::CSensoryFrame>(entry))
        {
          slam.processActionObservation(action ? *action : mrpt::obs::CActionCollection(), *frame);
          action.reset();
          if (auto ring = frame->getObservationByClass<mrpt::obs::CObservationRange>())
            time = mrpt::Clock::toDouble(ring->timestamp);
        }
        else if (auto obs = std::dynamic_pointer_cast<mrpt::obs::CObservation>(entry))
        {
          slam.processObservation(obs);
          time = mrpt::Clock::toDouble(obs->timestamp);
        }
      }
      catch (const sonarslam::ObservationError& e)
      {
        // A rejected observation changes nothing: the loop goes on with the next one.
        std::cerr << "robot_loop: " << e.what() << "\n";
      }
      if (slam.steps() > before) printPose(time, slam.currentPose());
    }
    const std::size_t merges = slam.finish();  // the merge pass after the last step
    std::cerr << "robot_loop: " << slam.steps() << " steps, " << slam.landmarks().size()
              << " landmarks (" << merges << " merged after the last step)\n";
    // What the filter learnt of the odometry: worth logging, and feeding back into its
    // calibration once it is sure of it.
    const sonarslam::Calibration c = slam.calibration();
    std::cerr << "robot_loop: odometry turn scale error " << c.turnScaleError << " +- "
              << c.turnScaleErrorSigma << ", heading drift " << c.headingDriftRadPerM << " +- "
              << c.headingDriftSigma << " rad/m\n";
    if (argc == 4) slam.saveMap(argv[3]);
  }
  catch (const sonarslam::Error& e)
  {
    std::cerr << "robot_loop: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

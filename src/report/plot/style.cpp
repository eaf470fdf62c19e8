#include "plot/style.h"

#include <string>

namespace sonarslam::report::plot
{
PixelRect panelArea(int width, int height, int index, int count)
{
  const int usable = height - kMarginTop - kMarginBottom - (count - 1) * kPanelGap;
  const int panelHeight = usable / count;
  return {kMarginLeft, kMarginTop + index * (panelHeight + kPanelGap),
          width - kMarginLeft - kMarginRight, panelHeight};
}

cv::Scalar trajectoryColour(const std::string& key)
{
  if (key == "odometry") return kOdometry;
  if (key == "ekf") return kEkf;
  if (key == "smoother") return kSmoother;
  if (key == "smoother_oracle") return kOracle;
  if (key == "output") return kOutputPose;
  return kTruth;
}

}  // namespace sonarslam::report::plot

#include <gtest/gtest.h>
#include "report/estimate_comparison.h"

using sonarslam::report::comparisonVerdict;

namespace
{
bool says(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}
}  // namespace

TEST(ReportComparisonVerdict, NamesEachCaseTheIssueAsksToExplain)
{
  // EKF ATE 16 mm against the optimum's 1.4 mm: about 11 times.
  EXPECT_TRUE(says(comparisonVerdict(0.0161, 0.0014, std::nullopt), "11.50 times the offline optimum's (16.1 mm against 1.4 mm)"));
  // 1.05: within 10 % of the optimum, which the report must explain.
  EXPECT_TRUE(says(comparisonVerdict(0.021, 0.020, std::nullopt), "within 10 %"));
  // Below the optimum: the factors do not describe the run.
  EXPECT_TRUE(says(comparisonVerdict(0.010, 0.020, std::nullopt), "below the smoother"));
}

TEST(ReportComparisonVerdict, OracleSeparatesAssociationFromEstimationErrors)
{
  // The oracle at 0.014 against 0.020: 6 mm of ATE are the EKF's association errors.
  EXPECT_TRUE(says(comparisonVerdict(0.03, 0.020, 0.014), "cost 6.0 mm of ATE"));
  // The oracle no better than the smoother: association costs nothing.
  EXPECT_TRUE(says(comparisonVerdict(0.03, 0.020, 0.0199), "costs nothing"));
}

#pragma once
/// The one error type of the report stage's readers.

#include <stdexcept>

namespace sonarslam::report
{
/// A result file that exists but cannot be used: the message names the file, the entry (line,
/// column or landmark) and the problem. A file that is merely absent is not an error: the
/// report leaves out what needs it and says so.
struct ReportInputError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

}  // namespace sonarslam::report

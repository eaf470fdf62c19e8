// Fuzz target: scenario files (sonarslam::sim::Scenario::fromText).
//
// The bytes are a scenario text. sim::ScenarioError and ConfigError are the documented errors;
// any other exception, a crash or a sanitizer report is a finding. A scenario that parses also
// has its step count computed (it walks the path).
#include "fuzz_support.h"

#include <sonarslam/core/option_reader.h>
#include <sonarslam/sim/scenario.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace sonarslam;
  try
  {
    const sim::Scenario scenario = sim::Scenario::fromText(fuzz::textOf(data, size), "<fuzz>");
    volatile std::size_t steps = scenario.stepCount();
    (void)steps;
  }
  catch (const sim::ScenarioError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  catch (const ConfigError& e)
  {
    sonarslam::fuzz::handled(e);
  }
  return 0;
}

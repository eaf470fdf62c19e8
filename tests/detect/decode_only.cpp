// A process that only decodes a rawlog with MRPT (io::readRun: the entries deserialised and
// the steps assembled, as `sonarslam slam` does first) and prints the step count: the
// reference of issue 9's process-level goal, `sonarslam slam` on home_like <= 2x this
// program's time (/usr/bin/time). Links only the io stage, so it loads only the libraries
// decoding needs. Run: build/bin/decode_only datasets/home_like.rawlog
#include <sonarslam/io/rawlog_reader.h>

#include <cstdio>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: decode_only RAWLOG\n");
    return 2;
  }
  try
  {
    const sonarslam::io::Run run = sonarslam::io::readRun(argv[1]);
    std::printf("%zu steps\n", run.steps.size());
  }
  catch (const sonarslam::io::RawlogError& e)
  {
    std::fprintf(stderr, "decode_only: %s\n", e.what());
    return 2;
  }
  return 0;
}

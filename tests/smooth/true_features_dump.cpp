// The true walls and point reflectors of a scenario, one per line, for
// tools/association_audit.py (not a ctest test):
//
//     build/bin/true_features_dump datasets/scenarios/pioneer_office.ini > world.txt
//
//   wall X0 Y0 X1 Y1 NAME       (a face, reflecting on its left side; World::walls() order)
//   point X Y KIND NAME         (World::pointReflectors() order; KIND as sim::ReflectorKind)
//
// The noise seed does not change the world, so one dump serves every seed of a scenario.
#include <sonarslam/sim/scenario.h>

#include <iostream>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: true_features_dump SCENARIO.ini\n";
    return 2;
  }
  try
  {
    const auto scenario = sonarslam::sim::Scenario::fromFile(argv[1]);
    std::cout.precision(12);
    for (const auto& w : scenario.world().walls())
      std::cout << "wall " << w.from.x << " " << w.from.y << " " << w.to.x << " " << w.to.y << " "
                << w.name << "\n";
    for (const auto& p : scenario.world().pointReflectors())
      std::cout << "point " << p.position.x << " " << p.position.y << " " << int(p.kind) << " "
                << p.name << "\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "true_features_dump: " << argv[1] << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}

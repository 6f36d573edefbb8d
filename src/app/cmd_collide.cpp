// `voxbench collide MAP --box X,Y,Z --poses FILE.csv [--checker fcl|voxel]`: one line per pose,
// 1 when the box at that pose collides with the map, 0 when it is free.
#include <cstdio>
#include <string>

#include "command.hpp"
#include "voxbench/collision/checker.hpp"
#include "voxbench/collision/tools/pose_file.hpp"
#include "voxbench/env/map.hpp"

namespace voxbench::app {

void addCollideCommand(CLI::App& app, int& exitCode) {
  struct Options {
    std::string map, box = "1.5,1.5,0.5", poses, checker = "voxel";
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("collide", "Print 1 (collides) or 0 (free) for each pose of a CSV file");
  cmd->add_option("map", opt->map, "OctoMap file (.bt or .ot)")->required();
  cmd->add_option("--box", opt->box, "Box full extents X,Y,Z in metres")->capture_default_str();
  cmd->add_option("--poses", opt->poses,
                  "CSV file, one pose a line: x,y,z,roll,pitch,yaw (m, rad; box centre)")
      ->required();
  cmd->add_option("--checker", opt->checker, "Collision checker: fcl or voxel")->capture_default_str();
  cmd->callback([opt, &exitCode] {
    exitCode = kExitFailure;
    auto box = collision::parseBoxSize(opt->box);
    if (!box) return (void)std::fprintf(stderr, "error: --box: %s\n", box.error().describe().c_str());
    if (box->x > 100 || box->y > 100 || box->z > 100) {
      return (void)std::fprintf(stderr,
                                "error: --box %s: each extent must be at most 100 m (a ground robot's box)\n",
                                opt->box.c_str());
    }
    auto poses = collision::readPoseFile(opt->poses);
    if (!poses) return (void)std::fprintf(stderr, "error: %s\n", poses.error().describe().c_str());
    env::LoadOptions load;
    load.keepTree = opt->checker != "voxel";  // the voxel checker reads the occupied leaves alone
    auto map = env::loadMap(opt->map, load);
    if (!map) return (void)std::fprintf(stderr, "error: %s\n", map.error().describe().c_str());
    auto checker = collision::makeChecker(opt->checker, map.value(), box.value());
    if (!checker)
      return (void)std::fprintf(stderr, "error: --checker: %s\n", checker.error().describe().c_str());
    std::string out;
    out.reserve(poses->size() * 2);
    for (const core::Pose& p : poses.value()) out += checker.value()->collides(p) ? "1\n" : "0\n";
    std::fputs(out.c_str(), stdout);
    exitCode = kExitOk;
  });
}

}  // namespace voxbench::app

// `voxbench world --seed S --size WxH --resolution R --out FILE.bt`: a procedural outdoor world
// (uneven ground, ramps, houses, lamp posts, rows of plants, trees) written as an OctoMap.
#include <octomap/OcTree.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>

#include "command.hpp"
#include "voxbench/env/map.hpp"
#include "voxbench/env/world.hpp"

namespace voxbench::app {
namespace {

struct WorldOptions {
  env::WorldSpec spec;
  std::string size = "200x100";
  std::string out;
  double maxMemoryMb = 0.0;  // 0: the memory the system has available now
};

bool parseSize(const std::string& text, double& x, double& y) {
  const auto sep = text.find_first_of("xX");
  if (sep == std::string::npos) return false;
  try {
    std::size_t used = 0;
    x = std::stod(text.substr(0, sep), &used);
    if (used != sep) return false;
    const std::string rest = text.substr(sep + 1);
    y = std::stod(rest, &used);
    return used == rest.size();
  } catch (const std::exception&) {
    return false;
  }
}

std::string mib(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f MiB", bytes / (1024.0 * 1024.0));
  return buf;
}

int runWorld(const WorldOptions& o) {
  env::WorldSpec spec = o.spec;
  if (!parseSize(o.size, spec.sizeX, spec.sizeY)) {
    printError("--size: expected WIDTHxHEIGHT in metres (e.g. 200x100), got '" + o.size + "'");
    return kExitFailure;
  }
  const env::WorldEstimate est = env::estimateWorld(spec);
  const double limit =
      o.maxMemoryMb > 0 ? o.maxMemoryMb * 1024.0 * 1024.0 : static_cast<double>(env::availableMemoryBytes());
  if (limit > 0 && static_cast<double>(est.treeBytes) > limit) {
    std::ostringstream m;
    m << "a world of " << spec.sizeX << " x " << spec.sizeY << " m at " << spec.resolution
      << " m needs about " << mib(static_cast<double>(est.treeBytes)) << " of OcTree (" << est.occupiedCells
      << " occupied cells x " << env::kBytesPerOccupiedLeaf << " bytes resident), more than the "
      << (o.maxMemoryMb > 0 ? "--max-memory of " : "memory available, ") << mib(limit)
      << "; choose a smaller --size or a coarser --resolution";
    printError(m.str());
    return kExitFailure;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto world = env::generateWorld(spec);
  if (!world) {
    printError(world.error().describe());
    return kExitFailure;
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!world->tree->writeBinaryConst(o.out)) {
    printError(o.out + ": cannot write the OctoMap");
    return kExitFailure;
  }
  const auto t2 = std::chrono::steady_clock::now();
  int counts[env::kWorldObjectKinds] = {};
  for (const auto& obj : world->objects) ++counts[static_cast<int>(obj.kind)];
  std::printf("world: %s, %g x %g m at %g m, seed %llu\n", o.out.c_str(), spec.sizeX, spec.sizeY,
              spec.resolution, static_cast<unsigned long long>(spec.seed));
  std::printf("objects:");
  for (int k = 0; k < env::kWorldObjectKinds; ++k)
    std::printf(" %s %d", env::kindName(static_cast<env::WorldObjectKind>(k)).data(), counts[k]);
  std::printf("\n");
  std::printf("cells: %zu written, %zu tree nodes, %s tree (estimated %s)\n", world->occupiedCells,
              world->tree->size(), mib(static_cast<double>(world->tree->memoryUsage())).c_str(),
              mib(static_cast<double>(est.treeBytes)).c_str());
  std::printf("time: %.2f s to build, %.2f s to write\n", std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count());
  return kExitOk;
}

}  // namespace

void addWorldCommand(CLI::App& app, int& exitCode) {
  auto o = std::make_shared<WorldOptions>();
  auto* cmd =
      app.add_subcommand("world", "Write a procedural outdoor world (the paper's kind) as an OctoMap");
  cmd->add_option("--seed", o->spec.seed, "Seed of every random choice (same seed, same bytes)");
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT in metres, centred on the origin")->capture_default_str();
  cmd->add_option("--resolution", o->spec.resolution, "Leaf size in metres")->capture_default_str();
  cmd->add_option("--out", o->out, "Output .bt file")->required();
  cmd->add_option("--houses", o->spec.density.houses, "Houses per hectare")->capture_default_str();
  cmd->add_option("--lamps", o->spec.density.lamps, "Lamp posts per hectare")->capture_default_str();
  cmd->add_option("--plants", o->spec.density.plants, "Fields of plant rows per hectare")
      ->capture_default_str();
  cmd->add_option("--trees", o->spec.density.trees, "Trees per hectare")->capture_default_str();
  cmd->add_option("--ramps", o->spec.density.ramps, "Ramped platforms per hectare")->capture_default_str();
  cmd->add_option("--hills", o->spec.hillAmplitude, "Peak height of the ground's relief, m")
      ->capture_default_str();
  cmd->add_option("--hill-wavelength", o->spec.hillWavelength, "Longest wavelength of the relief, m")
      ->capture_default_str();
  cmd->add_option("--max-memory", o->maxMemoryMb,
                  "Refuse worlds whose OcTree would exceed this many MiB "
                  "(default: the memory available now)");
  cmd->callback([o, &exitCode] { exitCode = runWorld(*o); });
}

}  // namespace voxbench::app

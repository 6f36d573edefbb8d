#pragma once
// voxbench::collision text inputs of the `collide` command.
//
// Index:
//   parseBoxSize()  - "X,Y,Z" full extents in metres.
//   readPoseFile()  - one pose a line, "x,y,z,roll,pitch,yaw" (metres, radians, box centre).
#include <filesystem>
#include <string_view>
#include <vector>

#include "voxbench/core/error.hpp"
#include "voxbench/core/geometry.hpp"

namespace voxbench::collision {

/// Parses "X,Y,Z" (three positive finite numbers). Errors quote the text.
[[nodiscard]] core::Result<core::BoxSize> parseBoxSize(std::string_view text);

/// Parses one pose line "x,y,z,roll,pitch,yaw"; R = Rz(yaw) Ry(pitch) Rx(roll). Whitespace around
/// fields is allowed. Errors say what is wrong, without a location.
[[nodiscard]] core::Result<core::Pose> parsePoseLine(std::string_view line);

/// Reads every pose of `path`. Blank lines and lines starting with '#' are skipped. The first bad
/// line is an error naming "file:line".
[[nodiscard]] core::Result<std::vector<core::Pose>> readPoseFile(const std::filesystem::path& path);

}  // namespace voxbench::collision

#include "voxbench/collision/tools/pose_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

namespace voxbench::collision {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits on ',' and parses every field as a finite double.
core::Result<std::vector<double>> parseNumbers(std::string_view text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view field =
        trim(text.substr(start, comma == std::string_view::npos ? text.npos : comma - start));
    double v = 0.0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (field.empty() || ec != std::errc() || end != field.data() + field.size() || !std::isfinite(v)) {
      return core::Error{"field " + std::to_string(out.size() + 1) + " '" + std::string(field) +
                         "' is not a number"};
    }
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

core::Result<core::BoxSize> parseBoxSize(std::string_view text) {
  auto numbers = parseNumbers(text);
  if (!numbers || numbers->size() != 3) {
    return core::Error{"box '" + std::string(text) + "': expected X,Y,Z (three positive numbers, metres)"};
  }
  const auto& v = numbers.value();
  if (v[0] <= 0 || v[1] <= 0 || v[2] <= 0) {
    return core::Error{"box '" + std::string(text) + "': every extent must be positive"};
  }
  return core::BoxSize{v[0], v[1], v[2]};
}

core::Result<core::Pose> parsePoseLine(std::string_view line) {
  auto numbers = parseNumbers(line);
  if (!numbers) return core::Error{numbers.error().message + " (expected x,y,z,roll,pitch,yaw)"};
  if (numbers->size() != 6) {
    return core::Error{"expected 6 comma-separated numbers x,y,z,roll,pitch,yaw, got " +
                       std::to_string(numbers->size())};
  }
  const auto& v = numbers.value();
  return core::Pose{v[0], v[1], v[2], v[3], v[4], v[5]};
}

core::Result<std::vector<core::Pose>> readPoseFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return core::Error{path.string() + ": cannot open the pose file"};
  std::vector<core::Pose> poses;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    auto pose = parsePoseLine(text);
    if (!pose) return core::Error{path.string() + ":" + std::to_string(number) + ": " + pose.error().message};
    poses.push_back(pose.value());
  }
  if (in.bad()) return core::Error{path.string() + ": read error"};
  return poses;
}

}  // namespace voxbench::collision

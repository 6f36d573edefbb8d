// The README stays a user's guide that matches the binary: at most 300 lines, every command of its
// table (and every option the table names) known to `voxbench --help`, every command of the
// binary in the table, every config key in the reference, and no path outside the repository.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "voxbench/config/config.hpp"

namespace voxbench {
namespace {
namespace fs = std::filesystem;

const fs::path kSource = VOXBENCH_SOURCE_DIR;

std::string readme() {
  std::ifstream in(kSource / "README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

// stdout and stderr of `voxbench ARGS`; the exit code must be 0.
std::string help(const std::string& args) {
  const std::string cmd = std::string(VOXBENCH_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return {};
  std::string out;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << out;
  return out;
}

// The names under "Subcommands:" in a CLI11 help text.
std::set<std::string> subcommands(const std::string& helpText) {
  std::set<std::string> names;
  bool in = false;
  for (const std::string& line : lines(helpText)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in = true;
    } else if (in) {
      std::smatch m;
      if (std::regex_search(line, m, std::regex("^  ([a-z][a-z-]*)\\b"))) {
        names.insert(m[1]);
      } else if (!line.empty()) {
        in = false;
      }
    }
  }
  return names;
}

// One row of the README's command table: the command path (`bench collision`) and the options
// written in its first cell.
struct TableRow {
  std::string command;
  std::vector<std::string> options;
};

std::vector<TableRow> commandTable(const std::string& text) {
  std::vector<TableRow> rows;
  bool in = false;
  for (const std::string& line : lines(text)) {
    if (line.rfind("## ", 0) == 0) in = line == "## Commands";
    if (!in || line.rfind("| `voxbench ", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    const std::string cell = line.substr(3, end - 3);  // "voxbench bench collision --map MAP ..."
    TableRow row;
    std::stringstream ss(cell.substr(std::string("voxbench ").size()));
    for (std::string word; ss >> word && std::regex_match(word, std::regex("[a-z][a-z-]*"));) {
      row.command += (row.command.empty() ? "" : " ") + word;
    }
    const std::regex option("--[a-z][a-z-]*");
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), option); it != std::sregex_iterator();
         ++it) {
      row.options.push_back(it->str());
    }
    rows.push_back(row);
  }
  return rows;
}

// Commands that exist only in a build with the renderer (VOXBENCH_BUILD_RENDER).
bool renderOnly(const std::string& command) {
  static const std::set<std::string> kRender = {"render", "scene", "replay", "figures", "bench render"};
  return kRender.count(command) > 0;
}

constexpr bool kWithRender =
#ifdef VOXBENCH_WITH_RENDER
    true;
#else
    false;
#endif

TEST(Readme, IsAtMost300Lines) {
  const std::string text = readme();
  ASSERT_FALSE(text.empty()) << "cannot read " << (kSource / "README.md");
  EXPECT_LE(lines(text).size(), 300u) << "the README is a user's guide: move design to docs/";
}

TEST(Readme, EveryCommandOfItsTableExistsWithTheOptionsItNames) {
  const auto rows = commandTable(readme());
  ASSERT_GE(rows.size(), 5u) << "no command table under '## Commands' (rows start with | `voxbench ...)";
  const std::set<std::string> top = subcommands(help("--help"));
  ASSERT_FALSE(top.empty()) << "no subcommands in voxbench --help";
  for (const TableRow& row : rows) {
    SCOPED_TRACE("README row: voxbench " + row.command);
    ASSERT_FALSE(row.command.empty());
    const std::string first = row.command.substr(0, row.command.find(' '));
    bool exists = top.count(first) > 0;
    if (exists && first != row.command) {
      exists = subcommands(help(first + " --help")).count(row.command.substr(first.size() + 1)) > 0;
    }
    if (!exists && !kWithRender && renderOnly(row.command)) continue;
    EXPECT_TRUE(exists) << "voxbench " << row.command << " is not in voxbench --help";
    if (!exists) continue;
    const std::string commandHelp = help(row.command + " --help");
    for (const std::string& option : row.options) {
      EXPECT_TRUE(std::regex_search(commandHelp, std::regex("(^|[ ,])" + option + "\\b")))
          << "voxbench " << row.command << " has no option " << option << ":\n"
          << commandHelp;
    }
  }
}

TEST(Readme, ItsTableListsEveryCommandOfTheBinary) {
  std::set<std::string> documented;
  for (const TableRow& row : commandTable(readme())) documented.insert(row.command);
  for (const std::string& command : subcommands(help("--help"))) {
    const std::set<std::string> nested = subcommands(help(command + " --help"));
    if (nested.empty()) {
      EXPECT_TRUE(documented.count(command))
          << "voxbench " << command << " is missing from the README's table";
    }
    for (const std::string& sub : nested) {
      EXPECT_TRUE(documented.count(command + " " + sub))
          << "voxbench " << command << " " << sub << " is missing from the README's table";
    }
  }
}

TEST(Readme, TheConfigReferenceNamesEveryKey) {
  const std::string text = readme();
  // toYaml() writes every key of a resolved config.
  const std::string yaml = config::toYaml(config::BenchmarkConfig{});
  int keys = 0;
  for (const std::string& line : lines(yaml)) {
    std::smatch m;
    if (!std::regex_search(line, m, std::regex("^([a-z_]+):"))) continue;
    ++keys;
    std::string quoted = "`";  // built in steps: GCC 12 warns (-Wrestrict) on "`" + m[1].str()
    quoted += m[1].str();
    EXPECT_NE(text.find(quoted), std::string::npos)
        << "config key " << m[1] << " is not in the README's configuration reference";
  }
  EXPECT_GE(keys, 25) << yaml;
}

TEST(Readme, NamesNoPathOutsideTheRepository) {
  const std::string text = readme();
  for (const char* outside : {"../shared", "/work/", "shared/data"}) {
    EXPECT_EQ(text.find(outside), std::string::npos)
        << "the README names " << outside << ": a user who clones the repository has no such path";
  }
}

TEST(Readme, EveryFileItTellsUsersToRunOrReadExists) {
  const std::string text = readme();
  const std::regex path("(?:\\./)?((?:configs|scripts|assets|tests|\\.ci)/[A-Za-z0-9_./-]*[A-Za-z0-9_])");
  int found = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), path); it != std::sregex_iterator(); ++it) {
    ++found;
    const std::string p = (*it)[1];
    EXPECT_TRUE(fs::exists(kSource / p)) << "the README names " << p << ", which is not in the repository";
  }
  EXPECT_GE(found, 5);
}

}  // namespace
}  // namespace voxbench

// The bash completion script and the man page are generated from the
// program (topomatch completion bash | --commands); these tests hold them to
// every option each command's --help lists, so that they cannot drift.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_run.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using testing::CliResult;

CliResult run(const std::string& args, const fs::path& dir) { return testing::run_topomatch(args, dir); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Option names of a --help text: the first word of each line "  -x,--name ...".
std::set<std::string> help_options(const std::string& help) {
  std::set<std::string> names;
  for (const std::string& line : lines_of(help)) {
    if (line.rfind("  -", 0) != 0) continue;
    std::string first = line.substr(2, line.find(' ', 2) - 2);
    std::istringstream parts(first);
    for (std::string name; std::getline(parts, name, ',');) names.insert(name);
  }
  return names;
}

std::vector<std::string> command_paths(const fs::path& dir) {
  CliResult r = run("completion --commands", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return lines_of(r.out);
}

TEST(Completion, EveryOptionOfEveryCommandIsCompleted) {
  const fs::path dir = testing::scratch_dir();
  CliResult script = run("completion bash", dir);
  ASSERT_EQ(script.code, 0) << script.err;
  const std::vector<std::string> paths = command_paths(dir);
  ASSERT_GE(paths.size(), 20u);  // 10 commands, render's 6 kinds, db's 4
  std::vector<std::string> all = paths;
  all.insert(all.begin(), "");
  for (const std::string& path : all) {
    const std::string key = "    '" + path + "') subs='";
    const std::size_t at = script.out.find(key);
    ASSERT_NE(at, std::string::npos) << "no entry for '" << path << "'";
    const std::string entry = script.out.substr(at, script.out.find('\n', at) - at);
    const std::string opts = entry.substr(entry.find("opts='"), entry.find("'; valued") - entry.find("opts='"));
    CliResult help = run(path + " --help", dir);
    ASSERT_EQ(help.code, 0) << path;
    const std::set<std::string> names = help_options(help.out);
    EXPECT_GE(names.size(), 2u) << path;
    for (const std::string& name : names)
      EXPECT_NE((" " + opts.substr(6) + " ").find(" " + name + " "), std::string::npos)
          << "'" << name << "' of `topomatch " << path << " --help` is not completed";
  }
  // The subcommands of the top level and of render are offered.
  EXPECT_NE(script.out.find("'') subs='mrg info compare synth index search matrix eval render serve db';"),
            std::string::npos);
  EXPECT_NE(script.out.find("'render') subs='mu mrg parts sheet matrix pr'"), std::string::npos);
  EXPECT_EQ(script.out.find("'completion')"), std::string::npos);  // the hidden command is not offered
}

TEST(Completion, TheScriptCompletesInBash) {
  const fs::path dir = testing::scratch_dir();
  CliResult script = run("completion bash", dir);
  ASSERT_EQ(script.code, 0);
  std::ofstream(dir / "topomatch.bash") << script.out;
  const std::string probe = "source " + testing::q(dir / "topomatch.bash") +
                            "; COMP_WORDS=(topomatch --threads 2 render m); COMP_CWORD=4; _topomatch; "
                            "echo \"${COMPREPLY[*]}\"; COMP_WORDS=(topomatch eval --matr); COMP_CWORD=2; _topomatch; "
                            "echo \"${COMPREPLY[*]}\"";
  CliResult r = testing::run_shell("bash -c " + testing::q(probe), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "mu mrg matrix\n--matrix --matrix-format\n");
}

#ifdef TOPOMATCH_MAN_PAGE
TEST(Completion, TheManPageHasEveryCommand) {
  const fs::path dir = testing::scratch_dir();
  const std::string page = testing::read_file(TOPOMATCH_MAN_PAGE);
  ASSERT_FALSE(page.empty()) << TOPOMATCH_MAN_PAGE;
  EXPECT_NE(page.find(".TH TOPOMATCH \"1\""), std::string::npos);
  for (const std::string& path : command_paths(dir))
    EXPECT_NE(page.find(".SS \"topomatch " + path + "\""), std::string::npos) << path;
  EXPECT_NE(page.find("--matched-adjacency,--no-matched-adjacency"), std::string::npos);
}
#endif

}  // namespace
}  // namespace topomatch

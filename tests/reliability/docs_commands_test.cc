// The documentation's commands are run: every `drillbond ...` line of a ```sh code block in
// README.md and docs/cli.md (untagged blocks are synopses: grammar with [OPTIONS], not commands).
// The commands of one document run in order in one temporary folder that has `models/` (the
// repository's), `build/app/drillbond` and `drillbond` on PATH, so later commands see what earlier
// ones wrote. Each must exit 0, or the code a trailing `# exit N` comment documents.
// Continuation lines (`\`) are joined; lines that do not start with drillbond (bash scripts/...,
// GNU parallel, #SBATCH) are not drillbond commands and are left out.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "reliability_util.h"

namespace fs = std::filesystem;
using namespace drillbond::reliability;

namespace {

struct DocCommand {
  std::string text;
  int line = 0;
  int exit_code = 0;
};

bool is_drillbond_command(const std::string& line) {
  return line.rfind("drillbond ", 0) == 0 || line.rfind("build/app/drillbond ", 0) == 0;
}

std::vector<DocCommand> sh_block_commands(const std::string& path) {
  std::ifstream in(path);
  std::vector<DocCommand> out;
  std::string line, pending;
  int line_no = 0, pending_line = 0;
  bool in_block = false, runnable = false;
  const std::regex exit_comment(R"(#\s*exit\s+(\d+)\s*$)");
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind("```", 0) == 0) {
      if (!in_block) runnable = line == "```sh";
      in_block = !in_block;
      continue;
    }
    if (!in_block || !runnable) continue;
    if (pending.empty()) pending_line = line_no;
    const bool continued = !line.empty() && line.back() == '\\';
    pending += continued ? line.substr(0, line.size() - 1) : line;
    if (continued) continue;
    std::string cmd = pending;
    pending.clear();
    cmd.erase(0, cmd.find_first_not_of(' '));
    if (!is_drillbond_command(cmd)) continue;
    DocCommand c{cmd, pending_line, 0};
    std::smatch m;
    if (std::regex_search(cmd, m, exit_comment)) c.exit_code = std::stoi(m[1]);
    out.push_back(c);
  }
  return out;
}

// Runs `command` with /bin/sh in `dir` (stdout and stderr together).
RunResult run_shell(const std::string& command, const std::string& dir) {
  const std::string script = dir + "/command.sh";
  std::ofstream(script) << command << "\n";
  const std::string cmd =
      "cd " + quote(dir) + " && PATH=" + quote(dir + "/bin") +
      ":\"$PATH\" SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=2 timeout -s KILL 120 sh command.sh 2>&1 </dev/null";
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.exit_code = 128 + WTERMSIG(status);
  return r;
}

std::string prepared_folder(const std::string& tag) {
  const std::string dir = make_temp_dir(tag);
  fs::create_directories(dir + "/bin");
  fs::create_directories(dir + "/build/app");
  fs::create_symlink(drillbond_binary(), dir + "/bin/drillbond");
  fs::create_symlink(drillbond_binary(), dir + "/build/app/drillbond");
  fs::create_directory_symlink(DRILLBOND_SOURCE_DIR "/models", dir + "/models");
  return dir;
}

void run_document(const std::string& relative, std::size_t at_least) {
  const auto commands = sh_block_commands(DRILLBOND_SOURCE_DIR "/" + relative);
  // The extractor itself is checked: a document whose commands were all missed would pass.
  ASSERT_GE(commands.size(), at_least) << relative << ": fewer drillbond commands found than the document has";
  const std::string dir = prepared_folder("docs");
  bool ok = true;
  for (const auto& c : commands) {
    const auto r = run_shell(c.text, dir);
    EXPECT_EQ(r.exit_code, c.exit_code) << relative << ":" << c.line << ": " << c.text << "\n" << r.output;
    EXPECT_EQ(crash_marker(r), "") << relative << ":" << c.line << ": " << c.text << "\n" << r.output;
    ok = ok && r.exit_code == c.exit_code;
  }
  if (ok) fs::remove_all(dir);
}

TEST(DocsCommands, ExtractorJoinsContinuationsAndReadsExitComments) {
  const std::string dir = make_temp_dir("docs-extract");
  const std::string md = dir + "/x.md";
  std::ofstream(md) << "text\n```\ndrillbond simulate MODEL.xml [-o DIR]\n```\n"
                    << "```sh\n# a comment\ndrillbond sweep a.xml \\\n    --range K=1:2:3 -o s\nbash other.sh\n"
                    << "build/app/drillbond modes x.xml --orders 1.5   # exit 2\n```\n";
  const auto c = sh_block_commands(md);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].text, "drillbond sweep a.xml     --range K=1:2:3 -o s");
  EXPECT_EQ(c[0].line, 7);
  EXPECT_EQ(c[0].exit_code, 0);
  EXPECT_EQ(c[1].exit_code, 2);
  fs::remove_all(dir);
}

std::string section(const std::string& text, const std::string& heading) {
  const auto at = text.find("\n" + heading + "\n");
  if (at == std::string::npos) return {};
  const auto end = text.find("\n## ", at + 1);
  return text.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// Every option `drillbond COMMAND --help` prints appears (short or long form) in the synopsis, the
// first code block of the command's section in docs/cli.md.
TEST(DocsCommands, CliSynopsesListEveryOption) {
  const std::string cli = read_file(DRILLBOND_SOURCE_DIR "/docs/cli.md");
  const std::regex option_line(R"(^\s+(-[A-Za-z],)?(--[a-z][a-z-]*))");
  for (const std::string command :
       {"simulate", "equations", "codegen", "modes", "static", "bha", "upgrade", "dot", "sweep", "merge"}) {
    const std::string sec = section(cli, "## " + command);
    ASSERT_FALSE(sec.empty()) << "docs/cli.md has no section '## " << command << "'";
    const auto open = sec.find("```\n"), close = sec.find("```", open + 4);
    ASSERT_NE(open, std::string::npos) << command;
    const std::string synopsis = sec.substr(open, close - open);
    const auto help = run_drillbond({command, "--help"}, "/tmp");
    ASSERT_EQ(help.exit_code, 0) << help.output;
    std::istringstream lines(help.output);
    int options = 0;
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, option_line) || m[2] == "--help") continue;
      ++options;
      const std::string shortform = m[1].matched ? m[1].str().substr(0, 2) : "";
      const bool listed = synopsis.find(m[2].str()) != std::string::npos ||
                          (!shortform.empty() && (synopsis.find(shortform + " ") != std::string::npos ||
                                                  synopsis.find(shortform + "]") != std::string::npos));
      EXPECT_TRUE(listed) << "drillbond " << command << ": option " << m[2]
                          << " is missing from the synopsis in docs/cli.md";
    }
    EXPECT_GT(options, 0) << command;
  }
}

// Every page under docs/ (and docs/studies/) is linked from README's Documentation list.
TEST(DocsCommands, ReadmeLinksEveryDocPage) {
  const std::string readme = read_file(DRILLBOND_SOURCE_DIR "/README.md");
  int pages = 0;
  for (const auto* sub : {"docs", "docs/studies"})
    for (const auto& f : fs::directory_iterator(fs::path(DRILLBOND_SOURCE_DIR) / sub)) {
      if (f.path().extension() != ".md") continue;
      ++pages;
      const std::string link = std::string(sub) + "/" + f.path().filename().string();
      EXPECT_NE(readme.find("(" + link + ")"), std::string::npos) << "README.md does not link " << link;
    }
  EXPECT_GE(pages, 10);
}

// The <simulation> defaults in docs/xml-reference.md are what a model without <simulation> runs with.
TEST(DocsCommands, XmlReferenceSimulationDefaultsAreTheRunDefaults) {
  const std::string ref = section(read_file(DRILLBOND_SOURCE_DIR "/docs/xml-reference.md"), "## `<simulation>`");
  auto documented = [&](const std::string& attribute) {
    std::smatch m;
    const std::regex row("\\| " + attribute + " \\| ([^ |]+) \\|");
    return std::regex_search(ref, m, row) ? m[1].str() : std::string("(not documented)");
  };
  const std::string dir = make_temp_dir("docs-defaults");
  std::ofstream(dir + "/d.xml") << R"(<model name="d">
  <element id="m" type="I" inertance="1"/><element id="k" type="C" stiffness="1" q0="1"/><element id="j" type="1"/>
  <bond from="j" to="m"/><bond from="j" to="k"/><probe name="x" element="k"/>
</model>
)";
  const auto r = run_drillbond({"simulate", "d.xml", "-o", "out", "-q", "--no-plots"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = read_file(dir + "/out/run.json");
  EXPECT_NE(json.find("\"integrator\": \"" + documented("integrator") + "\""), std::string::npos) << json;
  const auto acc = json.find("\"accuracy\": ");
  ASSERT_NE(acc, std::string::npos);
  EXPECT_DOUBLE_EQ(std::stod(json.substr(acc + 12)), std::stod(documented("accuracy")));
  // Rows at k * dt_out up to t_end: t_end / dt_out + 1 rows after the header, the last at t_end.
  const std::string csv = read_file(dir + "/out/results.csv");
  const double t_end = std::stod(documented("t_end")), dt_out = std::stod(documented("dt_out"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(std::lround(t_end / dt_out)) + 2);
  const auto last = csv.rfind('\n', csv.size() - 2);
  EXPECT_DOUBLE_EQ(std::stod(csv.substr(last + 1)), t_end);
  fs::remove_all(dir);
}

TEST(DocsCommands, ReadmeCommandsRun) { run_document("README.md", 8); }

TEST(DocsCommands, CliReferenceCommandsRun) { run_document("docs/cli.md", 17); }

}  // namespace

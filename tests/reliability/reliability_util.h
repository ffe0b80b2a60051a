#pragma once
// Helpers for the reliability tests: run the drillbond binary, capture output and exit code.
#include <string>
#include <vector>

namespace drillbond::reliability {

struct RunResult {
  int exit_code = -1;  // WEXITSTATUS, or 128 + signal when the process was killed by a signal
  std::string output;  // stdout and stderr, interleaved
  double seconds = 0;
};

// The built binary: DRILLBOND_BINARY_DIR "/app/drillbond".
std::string drillbond_binary();
// Shell-quotes one argument.
std::string quote(const std::string& s);
// Runs `drillbond ARGS...` in folder `cwd` under `timeout -s KILL timeout_s` (a hang shows as 137).
RunResult run_drillbond(const std::vector<std::string>& args, const std::string& cwd, int timeout_s = 60);
// Text that means the program crashed instead of reporting an error ("" if none).
std::string crash_marker(const RunResult& r);
std::string read_file(const std::string& path);
// A fresh empty temporary folder.
std::string make_temp_dir(const std::string& tag);

}  // namespace drillbond::reliability

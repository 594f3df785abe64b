// Running another program, without a shell: the Slurm commands of a sweep, node for a
// robot's xacro. Arguments are passed as given (nothing is interpreted by sh).
#pragma once

#include <string>
#include <vector>

namespace cellplan {

struct ProgramRun {
  int status = -1;     ///< exit status; -1 when it could not be started; 128 + signal when killed
  bool timed_out = false;
  std::string output;  ///< what it wrote on stdout (and stderr, with merge_stderr)
  std::string errors;  ///< what it wrote on stderr (empty with merge_stderr)
};

/// Runs argv[0] (looked up in PATH) with `input` on its stdin and waits for it, at most
/// `timeout_s` seconds (then it is killed: timed_out). What it prints is kept up to
/// `max_output` bytes per stream (the rest is read and dropped).
ProgramRun run_program(const std::vector<std::string>& argv, const std::string& input = "", double timeout_s = 0,
                       bool merge_stderr = false, std::size_t max_output = std::size_t(64) << 20);

}  // namespace cellplan

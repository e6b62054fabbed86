// Submitting sbatch scripts: sbatch runs as a child process (posix_spawnp, arguments passed
// as they are, never through a shell), and its --parsable output gives the job id.
#pragma once

#include <string>
#include <vector>

namespace gibench {

// Whether `program` is an executable file in a folder of $PATH.
bool program_on_path(const std::string& program);

// Runs `sbatch ARGS...` and returns the job id it printed. sbatch's own messages go to our
// stderr; a failure (spawn error, non-zero exit, output that is not an id) throws
// std::runtime_error naming the command.
std::string run_sbatch(const std::vector<std::string>& args);

}  // namespace gibench

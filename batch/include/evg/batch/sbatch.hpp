#pragma once
// Submitting a job-array script with Slurm's sbatch (docs/batch.md).
#include <string>
#include <vector>

namespace evg::batch {

/// The first executable `name` in the folders of $PATH, or "" when there is none.
std::string find_on_path(const std::string& name);

/// Runs `sbatch --parsable [--dependency=afterok:ID:ID...] script` and returns the job id it
/// printed. Throws evg::Error quoting what sbatch wrote on stderr when it refuses (exits
/// non-zero) or prints no job id.
std::string sbatch_submit(const std::string& sbatch, const std::string& script,
                          const std::vector<std::string>& after);

}  // namespace evg::batch

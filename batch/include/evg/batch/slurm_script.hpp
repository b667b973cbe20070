#pragma once
// The Slurm side of `evgrid batch MANIFEST --slurm`: the sbatch scripts of job arrays that run
// the unfinished lines of a manifest, one array task per line, each task running exactly its
// line through `evgrid batch MANIFEST --line N` (docs/batch.md). Text only: the app writes the
// scripts and calls sbatch.
#include <cstddef>
#include <string>
#include <vector>

#include "evg/batch/manifest.hpp"

namespace evg::batch {

struct SlurmOptions {
  std::string partition;       ///< --partition (empty: the cluster's default partition)
  std::string time;            ///< --time limit of each task (empty: the partition's default)
  std::string mem;             ///< --mem of each task, e.g. 4G (empty: the cluster's default)
  int cpus_per_task = 1;       ///< --cpus-per-task; each simulate job gets as many threads
  int max_array_tasks = 1000;  ///< tasks per array at most (Slurm's MaxArraySize is 1001)
};

/// Absolute paths the tasks use; the cluster's nodes see them (a shared file system).
struct SlurmPaths {
  std::string evgrid;    ///< the evgrid binary each task runs
  std::string manifest;  ///< the manifest
  std::string state;     ///< markers, job logs, these scripts and the tasks' output
};

/// One job array: one sbatch script and one submission.
struct SlurmArray {
  int stage = 1;                   ///< 1: inputs ready; n + 1: reads outputs of stage n
  std::vector<int> lines;          ///< manifest line of task 0, 1, ...
  std::string file;                ///< script name inside the state folder: slurm-<k>.sbatch
  std::string script;              ///< the script's text
  std::vector<std::size_t> after;  ///< arrays (indices) it waits for: --dependency=afterok
};

/// Throws evg::InputError naming the option (--partition, --time, --mem, --cpus-per-task,
/// --max-array-tasks) whose value Slurm would refuse or that would break the script's lines.
void check_slurm_options(const SlurmOptions& options);

/// The arrays that run the jobs not `finished` (one flag per job). Stage 1 holds the jobs whose
/// inputs exist or are finished; a job that reads the output of an unfinished job goes one
/// stage after it, and its array waits (afterok) for every array of the stage before. A stage
/// longer than max_array_tasks is split into several arrays. Empty when everything is finished.
/// Throws evg::InputError for paths a script line cannot hold (white space in the state folder)
/// and for jobs that read each other's output in a cycle.
std::vector<SlurmArray> slurm_arrays(const std::vector<ManifestJob>& jobs,
                                     const std::vector<bool>& finished, const SlurmPaths& paths,
                                     const SlurmOptions& options);

/// Lines as ranges for people: {2, 3, 4, 7} -> "2-4,7".
std::string line_ranges(const std::vector<int>& lines);

/// `s` as one word for a POSIX shell, in single quotes.
std::string shell_quote(const std::string& s);

/// The job id in what `sbatch --parsable` printed ("1234" or "1234;cluster"); evg::Error when
/// there is none.
std::string sbatch_job_id(const std::string& parsable_output);

}  // namespace evg::batch

# evg::batch: the manifest of `evgrid batch` (one job per line) and the Slurm job-array script
# that runs it on a cluster (docs/batch.md). The app runs and submits; this only reads and writes
# text.
evg_module(batch
  SOURCES src/manifest.cpp src/slurm_script.cpp src/sbatch.cpp
  PUBLIC evg::core)

# evg::batch: the manifest, the Slurm job-array scripts (their text for a given manifest is
# known) and sbatch submission against a stand-in sbatch.
evg_tests_per_file(batch LIBS evg::batch FILES manifest_test.cpp slurm_script_test.cpp
  sbatch_test.cpp)

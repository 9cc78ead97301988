# experiments/slurm/sweep_array.sbatch under a private single-node Slurm that
# the script starts and stops (its own munged, slurmctld and slurmd, files in
# a temporary folder, ports chosen at run time): 17-29 s here, most of it
# sbatch --wait polling. It exits 77, which CTest reports as skipped, when
# Slurm cannot start (slurm-wlm or munge not installed, a daemon not up in
# time); stderr says why. Not RUN_SERIAL: the daemons take no fixed port or
# path, and two runs at once pass side by side. The sanitize preset runs it
# with its binary (65 s here); the tsan preset, which runs label `parallel`
# only, does not.
add_test(NAME slurm_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh
                 $<TARGET_FILE:coverwalk> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_sweep PROPERTIES
  SKIP_RETURN_CODE 77
  LABELS slurm
  TIMEOUT ${COVERWALK_TEST_TIMEOUT})

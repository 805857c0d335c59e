## Run-level regression tests: the pressdem command line on the small scenes configs/tiny_*.yaml.
## Each test is a Python script (Debian's /usr/bin/python3 with numpy and h5py, as scripts/setup.sh
## installs them) that runs the pressdem binary in a temporary folder; see the docstring at the top of
## each script. All run with OMP_NUM_THREADS=1 unless the test is about threads, each in seconds.
## Label: regression.

find_program(PRESSDEM_REGRESSION_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(PRESSDEM_REGRESSION_PYTHON python3)

# LD_PRELOAD helper: keeps every checkpoint a run writes and can raise a signal right after the k-th
# (checkpoint_spy.c). Built without sanitizers so that it preloads into any build of pressdem.
add_library(checkpoint_spy SHARED checkpoint_spy.c)
target_link_libraries(checkpoint_spy PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(checkpoint_spy PRIVATE -fno-sanitize=all)
target_link_options(checkpoint_spy PRIVATE -fno-sanitize=all)

# LD_PRELOAD helper: a disk that is full after N bytes written under a folder (full_disk_shim.c).
add_library(full_disk_shim SHARED full_disk_shim.c)
target_link_libraries(full_disk_shim PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(full_disk_shim PRIVATE -fno-sanitize=all)
target_link_options(full_disk_shim PRIVATE -fno-sanitize=all)

# `cmake --build build --target regression_tests` builds what these tests need.
add_custom_target(regression_tests DEPENDS pressdem checkpoint_spy full_disk_shim)

set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(common --pressdem $<TARGET_FILE:pressdem> --source ${CMAKE_SOURCE_DIR} --spy $<TARGET_FILE:checkpoint_spy>
           --full-disk $<TARGET_FILE:full_disk_shim>)
set(reference ${CMAKE_CURRENT_BINARY_DIR}/reference_long)

## pressdem_regression_test(NAME SCRIPT [ARGS...] [LABELS ...])
function(pressdem_regression_test name script)
  cmake_parse_arguments(T "" "" "ARGS;LABELS" ${ARGN})
  add_test(NAME ${name} COMMAND ${PRESSDEM_REGRESSION_PYTHON} ${here}/${script} ${common} ${T_ARGS}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS "regression;${T_LABELS}" SKIP_RETURN_CODE 77 TIMEOUT 180
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")
endfunction()

# Restart: N + N steps through a checkpoint equal 2N steps bit for bit (checkpoint, results.h5, summaries).
foreach(scene tiny_press tiny_box tiny_continuous)
  pressdem_regression_test(regression_restart_${scene}_1thread test_restart.py ARGS --scene ${scene}.yaml --threads 1)
  pressdem_regression_test(regression_restart_${scene}_2threads test_restart.py ARGS --scene ${scene}.yaml --threads 2)
endforeach()
# Materials per ball and per wall: check's lines, the snapshots' material, a restart keeps it.
pressdem_regression_test(regression_materials test_materials.py)
# 1 and 2 threads give the same trajectory and results.
pressdem_regression_test(regression_thread_count test_threads.py)

# Kill and signals, against one uninterrupted run of configs/tiny_press_long.yaml (a fixture; each test
# makes its own reference when run alone).
pressdem_regression_test(regression_reference_long make_reference.py ARGS --out ${reference})
set_tests_properties(regression_reference_long PROPERTIES FIXTURES_SETUP regression_long_reference)
pressdem_regression_test(regression_kill test_kill.py ARGS --reference ${reference})
pressdem_regression_test(regression_kill_after_checkpoint test_kill.py ARGS --reference ${reference} --when checkpoint)
pressdem_regression_test(regression_sigint test_signals.py ARGS --reference ${reference} --signal INT)
pressdem_regression_test(regression_sigterm test_signals.py ARGS --reference ${reference} --signal TERM)
# The continued run's results.h5 equals the uninterrupted one's: nothing recorded twice (restart calls
# ResultsFile::truncate_after) and nothing lost (the run flushes results.h5 before each checkpoint).
pressdem_regression_test(regression_kill_exact_results test_kill.py ARGS --reference ${reference} --exact-results)
pressdem_regression_test(regression_kill_after_checkpoint_exact_results test_kill.py
                         ARGS --reference ${reference} --when checkpoint --exact-results)
set_tests_properties(regression_kill regression_kill_after_checkpoint regression_sigint regression_sigterm
                     regression_kill_exact_results regression_kill_after_checkpoint_exact_results
                     PROPERTIES FIXTURES_REQUIRED regression_long_reference)

# A continuous press: exact mass balance, the /flow datasets, the flow figures, lost balls warned about.
pressdem_regression_test(regression_continuous test_continuous.py)

# Invalid scenes: exit status 2, the exact message, no output folder. The strict table holds the cases
# the reader gets wrong today (duplicate keys, suggestions for absent blocks, sweep key paths, ...).
pressdem_regression_test(regression_bad_scenes test_bad_scenes.py)
pressdem_regression_test(regression_bad_scenes_strict test_bad_scenes.py ARGS --table strict)

# `pressdem check` prints the derived quantities and creates nothing.
pressdem_regression_test(regression_check test_check.py)

# Sweeps: per-case results equal lone runs of the cases; the MPI sweep (2 ranks) equals the local one.
pressdem_regression_test(regression_sweep test_sweep.py ARGS --mode local)
pressdem_regression_test(regression_sweep_mpi test_sweep.py ARGS --mode mpi)

# bench/alternate.sh (two builds of a benchmark, run by run in turn): here the same build twice on a
# tiny bed, checked for each round's line and the summary; and its message for a bad round count.
set(alternate bash ${CMAKE_SOURCE_DIR}/bench/alternate.sh)
add_test(NAME regression_bench_alternate
         COMMAND ${alternate} 2 ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR} bed_throughput 4 4 4 1 20 1)
set_tests_properties(regression_bench_alternate PROPERTIES LABELS regression TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=1
  PASS_REGULAR_EXPRESSION "round 2: A [0-9.]+ ns, B [0-9.]+ ns, B / A [0-9.]+\nmedians: A [0-9.]+ ns, B [0-9.]+ ns per particle-step; median B / A [0-9.]+; B faster in [0-2] of 2 rounds")
add_test(NAME regression_bench_alternate_bad_rounds COMMAND ${alternate} 0 ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR} bed_throughput)
set_tests_properties(regression_bench_alternate_bad_rounds PROPERTIES LABELS regression
  PASS_REGULAR_EXPRESSION "alternate.sh: ROUNDS must be a positive whole number, got '0'")

# No scene text reaches a shell: shell syntax in the name, output.directory and --output runs nothing
# when the plots are drawn (after the run and by `pressdem plot`).
pressdem_regression_test(regression_no_shell test_no_shell.py)

# A strict command line (exit 2 and the exact message for every malformed call), and summary.json,
# summary_row.csv and a sweep's summary.csv/summary.h5 that stay valid whatever the names hold.
pressdem_regression_test(regression_cli_strict test_cli_strict.py)

# One run per results folder (FOLDER/run.lock): runs and sweeps on a folder in use are refused and the
# running run's results equal the undisturbed reference run's; stale locks are taken over.
pressdem_regression_test(regression_folder_lock test_folder_lock.py ARGS --reference ${reference})
set_tests_properties(regression_folder_lock PROPERTIES FIXTURES_REQUIRED regression_long_reference)

# Damaged checkpoints (flipped bytes, truncations, the previous format, resealed inconsistent content)
# are refused in status 1 with one line naming the file; none crashes the reader.
pressdem_regression_test(regression_checkpoint_damage test_checkpoint_damage.py)

# No made-up figures: a summary without windows says so (null/nan, a warning), a restart of a finished
# run changes nothing, multi-column datasets name their columns, sectors are counted from 0.
pressdem_regression_test(regression_honest_figures test_honest_figures.py)

# A full disk at any moment: one line "cannot write FILE: No space left on device", status 1, no
# signal, no .tmp left, the previous checkpoint kept and results.h5 still readable (full_disk_shim;
# a small tmpfs where mount is allowed).
pressdem_regression_test(regression_full_disk test_full_disk.py)

# Tests of the shell and Python tools in apps/: the sweep script, the plotting scripts and the replay page.
# Plain CTest tests (bash drivers); exit code 77 = skipped (a tool they need is missing).
set(HROM_VIZ_TMP ${CMAKE_CURRENT_BINARY_DIR})

# viz_sweep_2x2: apps/sweep on a 2x2 grid (--duration 0.3), sweep.csv has 4 rows and the
# swept keys as its first columns, no scratch left; plus the --list/--count and
# --task-index/--gather modes, and --gather refusing parts of another grid or damaged ones.
add_test(NAME viz_sweep_2x2
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.sh ${PROJECT_SOURCE_DIR}/apps $<TARGET_FILE:hrom-walk>
          ${HROM_VIZ_TMP}/sweep_2x2)
set_tests_properties(viz_sweep_2x2 PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "viz")

# viz_sweep_robustness: a folder holding a complete sweep keeps its grid.tsv, results.tsv
# and sweep.csv byte-identical through a sweep with bad input (a misspelt key, a bad value,
# found by hrom-walk --check before any run), a failing run, an extra argument setting a
# swept key, and SIGTERM/SIGHUP; no scratch is left; a second sweep into the folder is
# refused; the same grid run again resumes (reusing the finished runs), --fresh does not;
# an interrupted --task-index leaves no part.
add_test(NAME viz_sweep_robustness
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_robustness.sh ${PROJECT_SOURCE_DIR}/apps $<TARGET_FILE:hrom-walk>
          ${HROM_VIZ_TMP}/sweep_robustness)
set_tests_properties(viz_sweep_robustness PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "viz")

# viz_plot_walk: plot_walk.py on a 0.5 s walk: every PNG exists, is non-empty and is a PNG,
# walk.gif is a GIF; compare_walks.py and plot_sweep.py write their PNGs; a missing
# matplotlib gives exit code 4 and the install hint. Skipped without Debian's matplotlib.
add_test(NAME viz_plot_walk
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_walk.sh ${PROJECT_SOURCE_DIR}/apps $<TARGET_FILE:hrom-walk>
          ${HROM_VIZ_TMP}/plot_walk)
set_tests_properties(viz_plot_walk PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "viz")

# viz_replay: view_walk.py on the default 3.5 s walk at 200 Hz with its plans: a page under
# 3 MB that loads nothing; bad input (a nan cell, another config's hips, a misspelt --set
# key, no three.js) refused with the page untouched; then headless Chromium
# (replay_browser.py): no console errors, nothing fetched, the body, hips, feet, EDF and
# ground reaction forces and the planned body position at three CSV rows and one instant
# between rows within 1e-6 of the CSVs, the clock advancing by wall time at 1x and 0.5x, and
# the robot's pixels around the projections of its body and feet in a screenshot
# (replay.png). Skipped without numpy, libjs-three, chromium, chromium-driver or selenium.
add_test(NAME viz_replay
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_replay.sh ${PROJECT_SOURCE_DIR}/apps $<TARGET_FILE:hrom-walk>
          ${HROM_VIZ_TMP}/replay)
set_tests_properties(viz_replay PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "viz")

# viz_results_args: scripts/results (which regenerates docs/results.md whole) refuses bad
# arguments with exit 2 and a message naming them, before running anything.
add_test(NAME viz_results_args COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_results_args.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(viz_results_args PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS "viz")

# viz_results_robustness: scripts/results's robustness step alone on a tiny grid (pd and mpc,
# one push, beam and seed, 1.2 s walks): --jobs and --robustness-args reach
# scripts/robustness, and the step returns its note, table and figure (a PNG).
add_test(NAME viz_results_robustness
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_results_robustness.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:hrom-walk>
          ${HROM_VIZ_TMP}/results_robustness)
set_tests_properties(viz_results_robustness PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77 LABELS "viz")

# viz_speed_frontier: scripts/speed-frontier on 1.2 s walks, scripted legs on two beams and
# --rates with the free legs, its bad options refused; scripts/results's table of the
# scripted and free legs' frontiers, cell by cell.
add_test(NAME viz_speed_frontier
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_speed_frontier.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:hrom-walk>
          ${HROM_VIZ_TMP}/speed_frontier)
set_tests_properties(viz_speed_frontier PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 LABELS "viz")

find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: fast, independent checks of each kernel (default suite).
add_executable(shearjam_unit_tests
  unit/test_geometry.cpp
  unit/test_contact.cpp
  unit/test_drag.cpp
  unit/test_box.cpp
  unit/test_stress.cpp
  unit/test_neighbor.cpp
  unit/test_block_split.cpp
  unit/test_statistics.cpp
  unit/test_config.cpp
  unit/test_checkpoint.cpp
  unit/test_gsd.cpp
  unit/test_contacts.cpp
  unit/test_render.cpp
  unit/test_fits.cpp
  unit/test_sweep_plan.cpp
  unit/test_trig.cpp
  unit/test_fire.cpp
  unit/test_fire_resume.cpp
  unit/test_velocities.cpp
  unit/test_flow.cpp
  unit/test_threads.cpp
  unit/test_one_sweep.cpp
  unit/test_carry_count.cpp
  unit/test_move_bound.cpp
  unit/test_species.cpp
  unit/test_deferred_turns.cpp
  unit/test_list_count.cpp
  unit/test_two_level_list.cpp
  unit/test_wrap.cpp
  unit/test_reorder.cpp
  unit/test_pure_shear.cpp
  unit/test_line_contacts.cpp
  unit/test_endpoint_contact.cpp
)
target_include_directories(shearjam_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(shearjam_unit_tests PRIVATE
  SHEARJAM_BAD_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.tsv")
target_link_libraries(shearjam_unit_tests PRIVATE shearjam::core shearjam::analysis shearjam_warnings
  GTest::gtest_main PkgConfig::CAIRO)
gtest_discover_tests(shearjam_unit_tests DISCOVERY_TIMEOUT 60)

# Physics validation: whole-dynamics checks (default suite; each finishes in seconds).
add_executable(shearjam_physics_tests
  validation/test_isolated.cpp
  validation/test_dynamics.cpp
  validation/test_oscillatory.cpp
)
target_include_directories(shearjam_physics_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearjam_physics_tests PRIVATE shearjam::core shearjam_warnings GTest::gtest_main)
gtest_discover_tests(shearjam_physics_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS physics)

# Long validations (label "validation", excluded from `make test`; run with `make validation`).
add_executable(shearjam_long_tests validation/test_long.cpp)
target_include_directories(shearjam_long_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearjam_long_tests PRIVATE shearjam::core shearjam_warnings GTest::gtest_main)
gtest_discover_tests(shearjam_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validation)

# The command-line interface, end to end, with read-back of the HDF5 output by Debian's h5py.
add_test(NAME cli.run_and_read_back
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-work)
set_tests_properties(cli.run_and_read_back PROPERTIES LABELS cli)

# Strict input: every row of bad_inputs.tsv through the CLI (exit 2, nothing written).
add_test(NAME cli.bad_input
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-bad
          ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.tsv)
set_tests_properties(cli.bad_input PROPERTIES LABELS cli)

# Interrupt (SIGTERM, SIGINT, kill -9, kills inside checkpoint and trajectory writes) and
# resume: bit-for-bit identical to an uninterrupted run; GSD read-back with python3-gsd.
add_test(NAME cli.resume
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_resume.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-resume)
set_tests_properties(cli.resume PROPERTIES LABELS cli RUN_SERIAL TRUE)

# Rheology analysis end to end on synthetic runs (fits.json keys, figures, bad inputs).
add_test(NAME cli.analyze
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_analyze.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-analyze)
set_tests_properties(cli.analyze PROPERTIES LABELS cli)

# Golden summaries of two fixed short runs, compared exactly.
add_test(NAME cli.golden
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_golden.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-golden
          ${CMAKE_CURRENT_SOURCE_DIR}/golden)
set_tests_properties(cli.golden PROPERTIES LABELS cli)

# The committed studies: the cheapest point of each re-run from its config.toml equals its
# committed summary.json (bit for bit at the same engine version).
add_test(NAME cli.studies
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_studies.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-studies
          ${CMAKE_SOURCE_DIR}/studies)
set_tests_properties(cli.studies PROPERTIES LABELS cli)

# The hostile probe's cases (issue 14): disk full (tmpfs in a private mount namespace), locks,
# SIGHUP and closed stderr, damaged GSD files, absurd input.
add_test(NAME cli.hostile
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_hostile.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-hostile)
set_tests_properties(cli.hostile PROPERTIES LABELS cli RUN_SERIAL TRUE)

# Sweeps: local pool and mpirun -np 2, interruption and restart, bad plans, [init] previous.
add_test(NAME cli.sweep
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sweep.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-sweep)
# Under the sanitizer build, LeakSanitizer reports OpenMPI's own allocations still held at exit
# (from dlopen'ed MCA components it cannot even name), so leak detection is off for this test
# only; address and UB checks stay on, and every other test keeps leak detection.
set_tests_properties(cli.sweep PROPERTIES LABELS cli RUN_SERIAL TRUE
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")

# Compression-driven jamming end to end (summary keys, isostaticity, resume, rate protocol).
add_test(NAME cli.jam
  COMMAND ${CMAKE_COMMAND} -E env SHEARJAM=$<TARGET_FILE:shearjam>
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_jam.sh ${CMAKE_CURRENT_BINARY_DIR}/cli-jam)
set_tests_properties(cli.jam PROPERTIES LABELS cli)

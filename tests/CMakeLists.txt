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
  unit/test_statistics.cpp
  unit/test_config.cpp
)
target_include_directories(shearjam_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shearjam_unit_tests PRIVATE shearjam::core shearjam_warnings GTest::gtest_main)
gtest_discover_tests(shearjam_unit_tests DISCOVERY_TIMEOUT 60)

# Physics validation: whole-dynamics checks (default suite; each finishes in seconds).
add_executable(shearjam_physics_tests
  validation/test_isolated.cpp
  validation/test_dynamics.cpp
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

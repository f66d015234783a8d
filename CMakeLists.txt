cmake_minimum_required(VERSION 3.25)
project(shearjam VERSION 0.3.19 LANGUAGES C CXX)

option(SHEARJAM_BUILD_TESTS "Build the unit and validation tests" ON)
option(SHEARJAM_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(SHEARJAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHEARJAM_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

add_library(shearjam_warnings INTERFACE)
# -ffp-contract=off: no fused multiply-add contraction, so results do not depend on the
# instruction set a binary (or a multiversioned function) was compiled for. A run can then be
# checkpointed on one cluster node and resumed bit for bit on another.
# -fno-math-errno -fno-trapping-math: sqrt needs no errno call and selects over floating-point
# values may be evaluated unconditionally, so the blocked pair kernels vectorise. Both are
# value-safe: no result changes (unlike -ffast-math, nothing is reassociated or approximated).
target_compile_options(shearjam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off
  -fno-math-errno -fno-trapping-math)
if(SHEARJAM_SANITIZE)
  target_compile_options(shearjam_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(shearjam_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(SHEARJAM_NATIVE)
  target_compile_options(shearjam_warnings INTERFACE -march=native)
endif()

find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

configure_file(include/shearjam/version.hpp.in ${CMAKE_BINARY_DIR}/generated/shearjam/version.hpp @ONLY)

add_library(shearjam_core
  src/box.cpp
  src/particles.cpp
  src/species.cpp
  src/reorder.cpp
  src/neighbor_list.cpp
  src/forces.cpp
  src/forces_blocks.cpp
  src/forces_one_sweep.cpp
  src/block_split.cpp
  src/schedule.cpp
  src/oscillatory.cpp
  src/parallel.cpp
  src/trig.cpp
  src/integrator.cpp
  src/heun_loops.cpp
  src/move_bound.cpp
  src/sampler.cpp
  src/fire.cpp
  src/line_contacts.cpp
  src/endpoint_forces.cpp
  src/compression.cpp
  src/jam.cpp
  src/init.cpp
  src/observables.cpp
  src/observable_table.cpp
  src/statistics.cpp
  src/config.cpp
  src/atomic_file.cpp
  src/dir_lock.cpp
  src/timeseries.cpp
  src/summary.cpp
  src/simulation.cpp
  src/progress.cpp
  src/fault.cpp
  src/gsd.cpp
  src/gsd_reader.cpp
  src/checkpoint.cpp
  src/run.cpp
  src/contacts.cpp
  src/angle_histogram.cpp
  src/sweep_plan.cpp
)
add_library(shearjam::core ALIAS shearjam_core)
target_include_directories(shearjam_core PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(shearjam_core
  PUBLIC nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE shearjam_warnings tomlplusplus::tomlplusplus fmt::fmt hdf5::hdf5 ZLIB::ZLIB)

# Analysis and pictures: depends only on the core library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(GSL REQUIRED)
add_library(shearjam_analysis
  src/analysis/render.cpp
  src/analysis/least_squares.cpp
  src/analysis/runs.cpp
  src/analysis/compression.cpp
  src/analysis/rheology.cpp
  src/analysis/fits.cpp
  src/analysis/analysis_config.cpp
  src/analysis/report.cpp
  src/analysis/analyze.cpp
)
add_library(shearjam::analysis ALIAS shearjam_analysis)
target_include_directories(shearjam_analysis PUBLIC include)
target_link_libraries(shearjam_analysis
  PUBLIC shearjam::core
  PRIVATE shearjam_warnings fmt::fmt PkgConfig::CAIRO GSL::gsl tomlplusplus::tomlplusplus)
target_include_directories(shearjam_analysis PRIVATE ${CMAKE_BINARY_DIR}/generated)
# The figure script is compiled into the binary, so `shearjam analyze` works from any directory.
file(READ ${CMAKE_SOURCE_DIR}/scripts/figures.py SHEARJAM_FIGURES_PY)
configure_file(src/analysis/figures_script.hpp.in ${CMAKE_BINARY_DIR}/generated/shearjam/figures_script.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/scripts/figures.py)

find_package(MPI REQUIRED COMPONENTS C)
add_executable(shearjam apps/shearjam.cpp apps/render_command.cpp apps/sweep_command.cpp)
target_link_libraries(shearjam PRIVATE shearjam::core shearjam::analysis shearjam_warnings CLI11::CLI11 fmt::fmt
  MPI::MPI_C)

if(SHEARJAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHEARJAM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

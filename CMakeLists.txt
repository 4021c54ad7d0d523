cmake_minimum_required(VERSION 3.18)
project(biped VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the dynamics are the hot path.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BIPED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BIPED_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(BIPED_NATIVE "Compile for this machine's CPU (-march=native)" OFF)
option(BIPED_MPI "biped sweep over MPI ranks (mpirun/srun -n N biped sweep ...; Debian's OpenMPI)" OFF)

# Dependencies: Debian packages only, found with find_package (scripts/setup.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# Version and git commit, stamped into every output file: written at configure time and
# refreshed at every build (cmake/git_commit.cmake; rewritten only when the commit changes).
set(BIPED_VERSION_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_SOURCE_DIR}/src/version.hpp.in
  -DOUT=${CMAKE_BINARY_DIR}/generated/biped/version.hpp -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${BIPED_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake)
add_custom_target(biped_version ALL
  COMMAND ${CMAKE_COMMAND} ${BIPED_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/biped/version.hpp
  COMMENT "git commit into version.hpp")

set(BIPED_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# The library: every src/<layer>/*.cpp except the command-line front end.
file(GLOB BIPED_LIB_SOURCES CONFIGURE_DEPENDS
  src/model/*.cpp src/plant/*.cpp src/control/*.cpp src/gait/*.cpp
  src/sweep/*.cpp src/store/*.cpp src/analysis/*.cpp src/config/*.cpp)
add_library(biped_core STATIC ${BIPED_LIB_SOURCES})
add_dependencies(biped_core biped_version)
# plant/vector_ops.cpp must round a*x + b*y as written (bit-identical to SUNDIALS' serial
# N_Vector), also with -march=native's FMA
set_source_files_properties(src/plant/vector_ops.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(biped_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_include_directories(biped_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(biped_core PUBLIC
  Eigen3::Eigen
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  yaml-cpp ${HDF5_C_LIBRARIES} OpenMP::OpenMP_CXX fmt::fmt)
target_compile_options(biped_core PRIVATE ${BIPED_WARNINGS})
if(BIPED_NATIVE)
  target_compile_options(biped_core PUBLIC -march=native)
endif()

file(GLOB BIPED_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(biped ${BIPED_APP_SOURCES})
target_link_libraries(biped PRIVATE biped_core CLI11::CLI11)
target_compile_options(biped PRIVATE ${BIPED_WARNINGS})

# MPI sweeps (README "Sweeps over MPI"): src/mpi/ is built only with BIPED_MPI, into its own
# library; the app sees BIPED_WITH_MPI. The default build needs no MPI.
if(BIPED_MPI)
  find_package(MPI REQUIRED COMPONENTS C)  # the C API only (no deprecated C++ bindings)
  file(GLOB BIPED_MPI_SOURCES CONFIGURE_DEPENDS src/mpi/*.cpp)
  add_library(biped_mpi STATIC ${BIPED_MPI_SOURCES})
  target_link_libraries(biped_mpi PUBLIC biped_core MPI::MPI_C)
  target_compile_definitions(biped_mpi PUBLIC BIPED_WITH_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_compile_options(biped_mpi PRIVATE ${BIPED_WARNINGS})
  target_link_libraries(biped PRIVATE biped_mpi)
endif()

if(BIPED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE BIPED_TEST_SOURCES CONFIGURE_DEPENDS tests/*/test_*.cpp)
  add_executable(biped_tests ${BIPED_TEST_SOURCES})
  target_link_libraries(biped_tests PRIVATE biped_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(biped_tests PRIVATE
    BIPED_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BIPED_BINARY="$<TARGET_FILE:biped>")
  add_dependencies(biped_tests biped)
  # Build time (CI builds this target twice, on 2 cores): the test code itself is compiled at
  # -O1 in every build type (the library it tests, biped_core, keeps its build type's flags; GCC
  # takes the last -O given, and target options come after CMAKE_CXX_FLAGS_<CONFIG>). -O1 halves
  # the Release compile of the heaviest test files (test_qp.cpp 46 -> 24 s) and changes no
  # result: no -ffast-math, and without -march=native no FMA contraction at any level.
  target_compile_options(biped_tests PRIVATE -O1)
  # GoogleTest's and Eigen's headers are parsed once, not once per test file (about 1.8 s each).
  target_precompile_headers(biped_tests PRIVATE <gtest/gtest.h> <Eigen/Dense>)
  gtest_discover_tests(biped_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # the figure script on a walking and a passive run (skips without Debian's numpy/h5py/matplotlib)
  add_test(NAME ScriptPlotGait COMMAND bash ${CMAKE_SOURCE_DIR}/tests/scripts/test_plot_gait.sh)
  set_tests_properties(ScriptPlotGait PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 300)
  # scripts/reproduce.py: the report's statuses, and quick runs of two experiments, from their
  # start, the settled walk and two walking starts (about 11 s; under the sanitizers about a
  # minute, hence the timeout; skips without Debian's numpy/h5py)
  add_test(NAME ScriptReproduce COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_reproduce.py)
  set_tests_properties(ScriptReproduce PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 300
                       SKIP_RETURN_CODE 77)
  add_test(NAME ScriptWalkRobustness COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_walk_robustness.py)
  set_tests_properties(ScriptWalkRobustness PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 120)
  # scripts/swing_report.py: its integrals on a synthetic file, then a one-cycle walk (about 2 s)
  add_test(NAME ScriptSwingReport COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_swing_report.py)
  set_tests_properties(ScriptSwingReport PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 120
                       SKIP_RETURN_CODE 77)
  # scripts/move_shares.py: its sums and leg roles on a synthetic debug log, then a one-cycle
  # walk's BIPED_DEBUG=3 shares (about 2 s)
  add_test(NAME ScriptMoveShares COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_move_shares.py)
  set_tests_properties(ScriptMoveShares PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 300)
  # scripts/stride_map.py: finite differences and eigenvalues of known linear maps, then the
  # one-step map of a short walk (53 walks of about one step, about 20 s; minutes under the sanitizers)
  add_test(NAME ScriptStrideMap COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_stride_map.py)
  set_tests_properties(ScriptStrideMap PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 300
                       SKIP_RETURN_CODE 77)
  # scripts/contact_sequence.py: a synthetic walk's contact events, then a one-cycle walk
  add_test(NAME ScriptContactSequence COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_contact_sequence.py)
  set_tests_properties(ScriptContactSequence PROPERTIES ENVIRONMENT "BIPED_BINARY=$<TARGET_FILE:biped>" TIMEOUT 120
                       SKIP_RETURN_CODE 77)
  # scripts/check_includes.py: the precompiled header taken out of a compile command, and a
  # synthetic test file that lacks an include caught (two one-line files, about 1 s)
  add_test(NAME ScriptCheckIncludes COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/scripts/test_check_includes.py)
  set_tests_properties(ScriptCheckIncludes PROPERTIES TIMEOUT 60)
  # the sweep killed 20 times with SIGKILL and resumed (about 40 s; skips without h5py)
  add_test(NAME ScriptKillTrial COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/kill_trial.sh)
  set_tests_properties(ScriptKillTrial PROPERTIES ENVIRONMENT "BIPED=$<TARGET_FILE:biped>" TIMEOUT 300
                       SKIP_RETURN_CODE 77)
  if(BIPED_MPI)
    # mpirun -n 2 against the single-process sweep: the same /points bits, then a rank killed
    # and --resume (tests/mpi/test_mpi_sweep.sh)
    add_test(NAME MpiSweep COMMAND bash ${CMAKE_SOURCE_DIR}/tests/mpi/test_mpi_sweep.sh)
    set_tests_properties(MpiSweep PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 ENVIRONMENT
      "BIPED_BINARY=$<TARGET_FILE:biped>;MPIEXEC=${MPIEXEC_EXECUTABLE};BIPED_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()
endif()

if(BIPED_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB BIPED_BENCH_SOURCES CONFIGURE_DEPENDS tests/bench/bench_*.cpp)
  if(BIPED_BENCH_SOURCES)
    add_executable(biped_bench ${BIPED_BENCH_SOURCES})
    target_link_libraries(biped_bench PRIVATE biped_core benchmark::benchmark benchmark::benchmark_main)
  endif()
endif()

# Sanitizer and fuzzing builds (CMakePresets.json presets `asan` and `fuzz`; see cmake/*.cmake).
option(BIPED_SANITIZE "Build every target with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BIPED_FUZZ "Build the libFuzzer targets fuzz_config, fuzz_sweep (clang only)" OFF)
if(BIPED_SANITIZE)
  include(cmake/sanitize.cmake)
endif()
if(BIPED_FUZZ)
  include(cmake/fuzz.cmake)
endif()

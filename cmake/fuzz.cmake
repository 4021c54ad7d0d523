# BIPED_FUZZ: libFuzzer targets over the strict loaders (CMakePresets.json: preset `fuzz`,
# build-fuzz/; scripts/fuzz.sh builds and runs them; tests/fuzz/fuzz_config.cpp says how).
#   fuzz_config   tests/fuzz/fuzz_config.cpp   the run config (config::load_run_config_text)
#   fuzz_sweep    tests/fuzz/fuzz_sweep.cpp    the sweep file (sweep::load_sweep_text), if present
# Requires clang (libFuzzer ships with it: Debian clang-14 + libclang-rt-14-dev). The library
# is compiled with coverage instrumentation (-fsanitize=fuzzer-no-link) and ASan + UBSan, the
# fuzz executables link libFuzzer's main (-fsanitize=fuzzer). UB aborts, so it is a finding.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BIPED_FUZZ needs clang (libFuzzer); configure with "
                      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 "
                      "(or: cmake --preset fuzz)")
endif()

set(BIPED_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer)
target_compile_options(biped_core PRIVATE -fsanitize=fuzzer-no-link ${BIPED_FUZZ_SANITIZERS})
# whatever links the library links the sanitizer runtimes too (the biped executable, tests)
target_link_options(biped_core INTERFACE ${BIPED_FUZZ_SANITIZERS})

set(_biped_fuzz_targets config)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz_sweep.cpp)
  list(APPEND _biped_fuzz_targets sweep)
endif()
foreach(_f IN LISTS _biped_fuzz_targets)
  add_executable(fuzz_${_f} tests/fuzz/fuzz_${_f}.cpp)
  target_link_libraries(fuzz_${_f} PRIVATE biped_core)
  target_compile_definitions(fuzz_${_f} PRIVATE BIPED_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(fuzz_${_f} PRIVATE -fsanitize=fuzzer ${BIPED_FUZZ_SANITIZERS} ${BIPED_WARNINGS})
  target_link_options(fuzz_${_f} PRIVATE -fsanitize=fuzzer ${BIPED_FUZZ_SANITIZERS})
endforeach()
unset(_biped_fuzz_targets)
message(STATUS "biped: libFuzzer targets (fuzz_*) with ASan + UBSan")

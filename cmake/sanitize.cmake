# BIPED_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on every target of this
# project (CMakePresets.json: preset `asan`, build-asan/, -O1 -g1 with assertions on;
# scripts/test_sanitized.sh runs the fast tests under it). Any UB report aborts the program (-fno-sanitize-recover), so a test
# that triggers one fails. GCC or clang; dependencies (yaml-cpp, SUNDIALS, HDF5, libstdc++)
# stay uninstrumented, their allocations are still checked through ASan's malloc.
#
# Included at the end of CMakeLists.txt, after every target exists: the flags are added to
# each of them here rather than through add_compile_options (which only reaches later targets).
#
# UBSan's `alignment` and `null` checks are left out (-fno-sanitize=alignment,null): they
# instrument every pointer dereference and member access, and in the Eigen-heavy code they
# take 41 % of a file's sanitized compile (tests/control/test_discretize.cpp: 27.6-31.5 against
# 17.0-18.2 CPU s, three runs each); the sanitized build had taken CI past its 20 minutes.
# Most of what they would catch is caught otherwise: a null dereference faults (ASan reports the
# SEGV with its stack, and the test fails), and Eigen's aligned SSE loads fault on a misaligned
# address. What goes unreported: a misaligned scalar access (x86 executes it), and a null
# reference or member call that reads nothing through the pointer. The other
# UBSan checks (signed overflow, shifts, bounds, float casts, vptr, returns, ...) stay.
set(BIPED_SANITIZE_FLAGS
  -fsanitize=address,undefined -fno-sanitize=alignment,null -fno-omit-frame-pointer
  -fno-sanitize-recover=undefined)

get_property(_biped_targets DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTY BUILDSYSTEM_TARGETS)
foreach(_t IN LISTS _biped_targets)
  get_target_property(_type ${_t} TYPE)
  if(_type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
    target_compile_options(${_t} PRIVATE ${BIPED_SANITIZE_FLAGS})
  endif()
  if(_type MATCHES "^(EXECUTABLE|SHARED_LIBRARY|MODULE_LIBRARY)$")
    target_link_options(${_t} PRIVATE ${BIPED_SANITIZE_FLAGS})
  endif()
endforeach()
unset(_biped_targets)
unset(_type)
message(STATUS "biped: AddressSanitizer + UndefinedBehaviorSanitizer on every target")

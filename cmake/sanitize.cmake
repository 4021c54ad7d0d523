# BIPED_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on every target of this
# project (CMakePresets.json: preset `asan`, build-asan/, -O1 -g1 with assertions on;
# scripts/test_sanitized.sh runs the fast tests under it). Any UB report aborts the program (-fno-sanitize-recover), so a test
# that triggers one fails. GCC or clang; dependencies (yaml-cpp, SUNDIALS, HDF5, libstdc++)
# stay uninstrumented, their allocations are still checked through ASan's malloc.
#
# Included at the end of CMakeLists.txt, after every target exists: the flags are added to
# each of them here rather than through add_compile_options (which only reaches later targets).
set(BIPED_SANITIZE_FLAGS
  -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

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

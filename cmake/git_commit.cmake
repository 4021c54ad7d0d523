# Writes the version header with the current git commit (run at every build by the
# biped_version target, so that a commit made after CMake's configure step is the one stamped
# into the output files). configure_file rewrites the header only when its text changes, so
# an unchanged commit recompiles nothing.
#   cmake -DSRC=<source dir> -DIN=<version.hpp.in> -DOUT=<version.hpp> -DPROJECT_VERSION=<v> -P git_commit.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE BIPED_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT BIPED_GIT_COMMIT)
  set(BIPED_GIT_COMMIT "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)

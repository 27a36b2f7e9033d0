# Run at every build (target rbcsph_build_info): writes generated/core/build_info.hpp with the
# current commit (with "-dirty" when tracked files differ from it), so that run.json never
# reports a stale commit. configure_file leaves the header untouched when nothing changed.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE RBCSPH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT RBCSPH_GIT_COMMIT)
  set(RBCSPH_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC}
    OUTPUT_VARIABLE _dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_dirty)
    string(APPEND RBCSPH_GIT_COMMIT "-dirty")
  endif()
endif()
configure_file(${SRC}/src/core/build_info.hpp.in ${OUT} @ONLY)

# Run at every build (core/CMakeLists.txt): writes OUT, a header with the source tree's git
# commit (12 hex digits, with "-dirty" when tracked files differ from it), or "unknown" outside
# a git checkout. OUT is rewritten only when the commit changed, so an
# unchanged tree rebuilds nothing.
#   cmake -DSOURCE_DIR=... -DOUT=... -P BuildCommit.cmake
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE failed ERROR_QUIET)
if(failed OR commit STREQUAL "")
  set(commit "unknown")
else()
  # Tracked files that differ from the commit (untracked ones are not sources of the build).
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT changes STREQUAL "")
    string(APPEND commit "-dirty")
  endif()
endif()
set(text "// Written by cmake/BuildCommit.cmake at build time.\n#define SDFDEM_GIT_COMMIT \"${commit}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()

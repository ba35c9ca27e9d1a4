# sdfdem_warnings: an interface target every sdfdem target links, so that our own code is
# compiled with -Wall -Wextra (and a few more) while third-party headers, included as SYSTEM,
# stay quiet.
add_library(sdfdem_warnings INTERFACE)
target_compile_options(sdfdem_warnings INTERFACE
  # clang has no -Wshadow=local (its -Wshadow also warns on members and globals)
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic>
  $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wnon-virtual-dtor>
  $<$<BOOL:${SDFDEM_WERROR}>:-Werror>)

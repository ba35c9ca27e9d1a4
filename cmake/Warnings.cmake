# sdfdem_warnings: an interface target every sdfdem target links, so that our own code is
# compiled with -Wall -Wextra (and a few more) while third-party headers, included as SYSTEM,
# stay quiet.
add_library(sdfdem_warnings INTERFACE)
target_compile_options(sdfdem_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor>
  $<$<BOOL:${SDFDEM_WERROR}>:-Werror>)

# -DSDFDEM_FUZZ=ON (with clang: CMAKE_CXX_COMPILER=clang++) builds every library with libFuzzer's
# coverage and AddressSanitizer + UndefinedBehaviorSanitizer, and the fuzz targets of fuzz/ as
# libFuzzer programs (scripts/fuzz configures such a build in build-fuzz/). Without it, fuzz/
# builds each target's replay program for the ordinary test suite.
option(SDFDEM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(SDFDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SDFDEM_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++, as scripts/fuzz does")
  endif()
  if(SDFDEM_SANITIZE)
    message(FATAL_ERROR "SDFDEM_FUZZ already builds with address and undefined; drop SDFDEM_SANITIZE")
  endif()
  message(STATUS "sdfdem: fuzzing build (-fsanitize=fuzzer-no-link,address,undefined)")
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

cmake_minimum_required(VERSION 3.22)
project(sdfdem VERSION 0.1.0 LANGUAGES C CXX)

# Release with asserts: -O2 plus -g, and SDFDEM_ASSERT stays on in every build type.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# No RPATH, in the build or installed: every library the programs link is a Debian package in
# the loader's default path (HDF5's link directory hdf5/serial holds only the -dev symlinks),
# so the installed programs are the built ones and `cmake --install` has nothing to rewrite.
set(CMAKE_BUILD_WITH_INSTALL_RPATH ON)
set(CMAKE_SKIP_INSTALL_RPATH ON)

option(SDFDEM_WERROR "Treat warnings in sdfdem's own code as errors" OFF)
option(SDFDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SDFDEM_MPI "Let MPI ranks share a run (mpirun -np P sdfdem run …), when MPI is found" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
include(Warnings)
include(Sanitizers)
include(Simd)
include(Fuzzing)

# ---- dependencies (all Debian packages; scripts/install-deps installs them) ----
find_package(TBB REQUIRED)
find_package(OpenVDB REQUIRED COMPONENTS openvdb)
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)  # header-only; Debian ships its CMake config
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)
if(SDFDEM_MPI)
  find_package(MPI COMPONENTS C)  # optional: without it sdfdem runs as one process
endif()

add_subdirectory(core)
add_subdirectory(cli)
add_subdirectory(sdfgrid)
add_subdirectory(imaging)
add_subdirectory(mesh)
add_subdirectory(tools/mesh2sdf)
add_subdirectory(tools/sdfcheck)
add_subdirectory(solver)
add_subdirectory(bench)

if(SDFDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# After enable_testing(): the ordinary build runs each fuzz target over its seed corpus.
add_subdirectory(fuzz)

# After tests/: make_step, when built, is installed too.
include(Packaging)

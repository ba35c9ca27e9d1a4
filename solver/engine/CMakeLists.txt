# sdfdem_engine: the physics of a step. Particles and their contacts, neighbour lists in
# k-d tree order, the walls (grids and planes, their motion, crease planes), insertion, the
# time-step check, and Simulation, which advances them (docs/design.md, "The step").
# The contact law and its SIMD pair batches are header-only (contact_law.h,
# pair_force_batch.h): an interface library of their own, so that a test can build them at
# another SIMD level than the engine's.
add_library(sdfdem_contact_law INTERFACE)
target_link_libraries(sdfdem_contact_law INTERFACE sdfdem_core Eigen3::Eigen)

set(SDFDEM_ENGINE_SOURCES
  block_exchange.cpp
  block_scheduler.cpp
  contact_table.cpp
  crease_planes.cpp
  halo_exchange.cpp
  insertion.cpp
  neighbor_list.cpp
  particles.cpp
  rank_balance.cpp
  rank_group.cpp
  simulation.cpp
  spatial_order.cpp
  stream_insertion.cpp
  time_step_check.cpp
  wall.cpp
  wall_contact_list.cpp
  wall_motion.cpp
  wall_shape.cpp)
add_library(sdfdem_engine STATIC ${SDFDEM_ENGINE_SOURCES})
target_link_libraries(sdfdem_engine PUBLIC sdfdem_core sdfdem_contact_law sdfdem_scenario sdfdem_sdfgrid
                                    Eigen3::Eigen TBB::tbb sdfdem_simd
                                    PRIVATE OpenVDB::openvdb sdfdem_warnings)

# The same engine once more at the x86-64 baseline (SSE2: each pair batch in two 2-wide
# halves), whatever SDFDEM_SIMD chose for sdfdem_engine, with the same floating-point rule
# (-ffp-contract=off). Only for the tests: tests/determinism_test.cpp checks that both builds
# end a run in the same state hash.
if(SDFDEM_BUILD_TESTS)
  add_library(sdfdem_engine_sse2 STATIC ${SDFDEM_ENGINE_SOURCES})
  target_link_libraries(sdfdem_engine_sse2 PUBLIC sdfdem_core sdfdem_contact_law sdfdem_scenario
                                          sdfdem_sdfgrid Eigen3::Eigen TBB::tbb
                                          PRIVATE OpenVDB::openvdb sdfdem_warnings)
  target_compile_options(sdfdem_engine_sse2 PUBLIC $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
  target_compile_definitions(sdfdem_engine_sse2 PUBLIC SDFDEM_SIMD_LEVEL="SSE2")
endif()

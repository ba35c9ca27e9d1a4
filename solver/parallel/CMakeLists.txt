# sdfdem_parallel: sdfdem on MPI ranks (mpirun -np P sdfdem run …): the MPI session and the
# group of ranks a run is shared between (mpi_rank_group.h). Built when CMake finds MPI
# (Debian: libopenmpi-dev) and SDFDEM_MPI is ON; without it sdfdem runs as one process.
add_library(sdfdem_parallel STATIC mpi_rank_group.cpp)
target_link_libraries(sdfdem_parallel PUBLIC sdfdem_engine PRIVATE MPI::MPI_C sdfdem_core
                                      sdfdem_warnings)
target_compile_definitions(sdfdem_parallel PUBLIC SDFDEM_HAVE_MPI=1)
# The C API from C++: not the deprecated C++ bindings that mpi.h would pull in.
target_compile_definitions(sdfdem_parallel PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)

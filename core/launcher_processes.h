// Whether a program was started as one of several processes by an MPI launcher (mpirun,
// mpiexec, srun), which it cannot yet share the work with.
//
// Launched so, each process would run the whole job on its own and write the same output
// files at the same time. The launchers tell their processes how many they started, in the
// environment, before MPI is initialised: Open MPI as OMPI_COMM_WORLD_SIZE, MPICH's Hydra and
// Slurm's PMI as PMI_SIZE.
//
// Example (cli/program_front.cpp, before a program's work):
//   refuseSeveralLauncherProcesses("sdfdem");   // UsageError under `mpirun -np 2`
#pragma once

#include <string>

namespace sdfdem {

/// The number of processes the launcher started with this one, from OMPI_COMM_WORLD_SIZE or
/// PMI_SIZE (1 when neither is set, or it is not a positive count), and the variable it came
/// from ("" for none).
struct LauncherProcesses {
    int count = 1;
    std::string variable;
};
LauncherProcesses launcherProcesses();

/// Throws UsageError when the launcher started more than one process: what they would do,
/// and to start one instead (the threads of one process use every core).
void refuseSeveralLauncherProcesses(const std::string& program);

}  // namespace sdfdem

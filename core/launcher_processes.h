// Whether a program was started as one of several processes by an MPI launcher (mpirun,
// mpiexec, srun). mesh2sdf and sdfcheck cannot share their work between processes, nor can
// sdfdem built without MPI; sdfdem with MPI can, if the launcher is its MPI library's.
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

/// For a program that shares its work between MPI ranks: throws UsageError when the launcher
/// started another number of processes than the `worldSize` MPI gives this one (the launcher
/// of another MPI library, whose processes each see a world of one), as the processes would
/// then each do the whole job.
void refuseLauncherWorldMismatch(const std::string& program, int worldSize);

}  // namespace sdfdem

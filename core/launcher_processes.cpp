#include "core/launcher_processes.h"

#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

LauncherProcesses launcherProcesses() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
        const char* value = std::getenv(name);
        if (!value) continue;
        char* end = nullptr;
        const long count = std::strtol(value, &end, 10);
        if (end == value || *end != '\0' || count < 1 || count > 1 << 30) continue;
        return {static_cast<int>(count), name};
    }
    return {};
}

void refuseSeveralLauncherProcesses(const std::string& program) {
    const LauncherProcesses p = launcherProcesses();
    if (p.count <= 1) return;
    throw UsageError(
        fmt::format("started as one of {} processes by an MPI launcher ({}={}): {} runs as one "
                    "process, so each would do the whole job and write the same output files",
                    p.count, p.variable, p.count, program),
        "start it without mpirun or srun (or with one process): its threads use every core of "
        "the machine (--threads)");
}

void refuseLauncherWorldMismatch(const std::string& program, int worldSize) {
    const LauncherProcesses p = launcherProcesses();
    if (p.count == worldSize) return;
    throw UsageError(
        fmt::format("started as one of {} processes by an MPI launcher ({}={}), but MPI puts this "
                    "process in a run of {}: the launcher is not of the MPI library {} was built "
                    "with, and each process would do the whole job and write the same files",
                    p.count, p.variable, p.count, worldSize, program),
        fmt::format("start it with the mpirun of the MPI library it was built with (Debian's "
                    "openmpi-bin), or start it without mpirun or srun"));
}

}  // namespace sdfdem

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

}  // namespace sdfdem

// Fuzz target: a snapshot a restart keeps (DIR/snapshots/000000.h5), read back by
// SnapshotWriter::resume to rebuild the ParaView index. Debian's HDF5 is not instrumented
// (docs/reliability.md). A snapshot that cannot be kept must be refused with InputError.
#include <cstdint>
#include <limits>

#include "core/error.h"
#include "fuzz/fuzz_scratch.h"
#include "solver/output/snapshot_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    fuzz::clearScratch();
    fuzz::writeScratchFile("snapshots/000000.h5", data, size);
    try {
        // A checkpoint later than any snapshot: resume keeps (and so reads) the one given.
        SnapshotWriter::resume(fuzz::scratchDirectory(), std::numeric_limits<double>::max(),
                               std::numeric_limits<std::uint64_t>::max(), {}, {"default"});
    } catch (const InputError&) {
    }
    return 0;
}

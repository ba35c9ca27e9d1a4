// Fuzz target: a checkpoint.h5 through readCheckpoint, as `sdfdem run --restart` reads it.
// Debian's HDF5 is not instrumented: the fuzzer sees no coverage inside it, and a damaged file
// can crash HDF5 itself before our code sees a value (docs/reliability.md). Our side: every
// array is read whole and checked against the others before any is indexed, and a bad file
// is refused with InputError.
#include <cstdint>

#include "core/error.h"
#include "fuzz/fuzz_scratch.h"
#include "solver/run/checkpoint.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    const auto path = fuzz::writeScratchFile("checkpoint.h5", data, size);
    try {
        readCheckpoint(path);
    } catch (const InputError&) {
    }
    return 0;
}

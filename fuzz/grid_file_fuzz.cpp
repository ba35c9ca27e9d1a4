// Fuzz target: a .vdb file as sdfdem and sdfcheck get it, through listing, reading and the
// wall-grid validation (docs/grid-contract.md). Debian's OpenVDB is not instrumented: the
// fuzzer sees no coverage inside its reader (docs/reliability.md). What it checks is our side:
// every bad file is refused with InputError (FileError for "not a level set at all"), and a
// grid that passes validation is one the solver can sample.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz/fuzz_scratch.h"
#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    initializeOpenVdb();
    const auto path = fuzz::writeScratchFile("input.vdb", data, size);
    try {
        for (const auto& listing : listGrids(path)) {
            try {
                const WallGrid wall = loadWallGrid(path, listing.name);
                if (!(wall.voxelM > 0.0) || !std::isfinite(wall.voxelM)) std::abort();
                const float background = wall.grid->background();
                if (!std::isfinite(background)) std::abort();  // validation promises a number
            } catch (const InputError&) {
            }
        }
    } catch (const InputError&) {
    }
    return 0;
}

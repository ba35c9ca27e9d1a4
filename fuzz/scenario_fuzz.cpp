// Fuzz target: a scenario file (TOML, docs/scenario.md) through parseScenario, which checks
// every key before a run starts. toml++ is compiled into this target (it is header-only), so
// the fuzzer sees coverage inside the TOML parser as well as in our sections. A bad file may
// only be refused with InputError naming the file, line and key; anything else is a finding.
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_scratch.h"
#include "solver/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        parseScenario(text, fuzz::scratchDirectory() / "input.toml");
    } catch (const InputError&) {
    }
    return 0;
}

// Fuzz target: sdfdem's command line (solver/sdfdem_command_line.h), parsed and resolved as a
// run resolves it before its first step: the scenario read and checked, the overrides applied,
// a checkpoint read for --restart. The simulation is not run (it would only be slow; the
// solver's own tests run it). A command line may end only in one of the documented exit
// codes; 3 is a finding.
#include <cstdint>

#include "fuzz/command_line_input.h"
#include "solver/run/run_config.h"
#include "solver/scenario/scenario.h"
#include "solver/sdfdem_command_line.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    auto words = fuzz::CommandLine::parse("sdfdem", data, size);
    if (!words) return -1;
    const fuzz::FreshScratchWithFixtures scratch;
    CLI::App app{"sdfdem"};
    cli::ProgramFront front("sdfdem", app);
    SdfdemCommandLine line;
    declareSdfdemCommandLine(app, front, line);
    const int code = front.run(words->argc(), words->argv(), [&] {
        if (line.isSweep()) {
            loadScenarioFile(line.sweepOptions().scenario);
        } else {
            resolveRunConfig(line.runOptions(front));
        }
        return 0;
    });
    fuzz::abortOnInternalError(code);
    return 0;
}

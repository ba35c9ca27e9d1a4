// Fuzz target: sdfcheck's command line (tools/sdfcheck/sdfcheck_command_line.h), run whole on
// the fixtures (a 10 mm cube's grid and mesh), since a check of them takes milliseconds. Its
// report and pictures go to the scratch folder. A command line may end only in one of the
// documented exit codes; 3 is a finding.
#include <cstdint>
#include <sstream>

#include "core/progress.h"
#include "fuzz/command_line_input.h"
#include "tools/sdfcheck/sdfcheck_command_line.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    auto words = fuzz::CommandLine::parse("sdfcheck", data, size);
    if (!words) return -1;
    const fuzz::FreshScratchWithFixtures scratch;
    CLI::App app{"sdfcheck"};
    cli::ProgramFront front("sdfcheck", app);
    SdfCheckCommandLine line;
    declareSdfCheckCommandLine(app, front, line);
    const int code = front.run(words->argc(), words->argv(), [&] {
        Progress progress(Progress::Mode::Quiet, "sdfcheck");
        std::ostringstream table;
        return runSdfCheck(line.options(front), progress, table).passed ? 0 : 1;
    });
    fuzz::abortOnInternalError(code);
    return 0;
}

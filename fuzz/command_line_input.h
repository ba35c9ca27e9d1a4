// The input of a command-line fuzz target: bytes split at NUL into the words of a command
// line, run in a scratch folder that holds copies of small real inputs (fuzz/fixtures/: a cube
// mesh, its grid, a scenario), so that the fuzzer can name files that exist.
//
// A word with '/' in it, or "." or "..", is not run: the program would then read or write
// outside the scratch folder, and a fuzzer must not write over the files of the machine it
// runs on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sdfdem::fuzz {

class CommandLine {
  public:
    /// argv[0] is `program`; nullopt when the words cannot be run (see above), or there are
    /// more than 64 of them.
    static std::optional<CommandLine> parse(const std::string& program, const std::uint8_t* data,
                                            std::size_t size);
    int argc() const { return static_cast<int>(words_.size()); }
    /// Pointers into the words, ending with nullptr; valid until the CommandLine moves.
    char** argv();

  private:
    std::vector<std::string> words_;
    std::vector<char*> pointers_;
};

/// Empties the scratch folder, copies the fixtures into it and makes it the working directory
/// until the object is destroyed (libFuzzer reads its corpus by relative paths).
class FreshScratchWithFixtures {
  public:
    FreshScratchWithFixtures();
    ~FreshScratchWithFixtures();
    FreshScratchWithFixtures(const FreshScratchWithFixtures&) = delete;
    FreshScratchWithFixtures& operator=(const FreshScratchWithFixtures&) = delete;

  private:
    std::filesystem::path previous_;
};

/// Aborts (a finding) when a program's exit code says "internal error": a failure that none of
/// the error tiers named, which a user would see as exit 3.
void abortOnInternalError(int exitCode);

}  // namespace sdfdem::fuzz

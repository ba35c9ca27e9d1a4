// Command lines for the fuzz targets (command_line_input.h).
#include "fuzz/command_line_input.h"

#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "fuzz/fuzz_scratch.h"

namespace sdfdem::fuzz {

std::optional<CommandLine> CommandLine::parse(const std::string& program, const std::uint8_t* data,
                                              std::size_t size) {
    CommandLine line;
    line.words_.push_back(program);
    std::string word;
    for (std::size_t i = 0; i <= size; ++i) {
        if (i == size || data[i] == 0) {
            if (word.find('/') != std::string::npos || word == "." || word == "..")
                return std::nullopt;
            line.words_.push_back(word);
            word.clear();
        } else {
            word.push_back(static_cast<char>(data[i]));
        }
    }
    if (line.words_.size() > 65) return std::nullopt;
    return line;
}

char** CommandLine::argv() {
    // Made here, not in parse(): a moved string's characters may move with it (short strings
    // live inside the string object).
    pointers_.clear();
    for (auto& w : words_) pointers_.push_back(w.data());
    pointers_.push_back(nullptr);
    return pointers_.data();
}

FreshScratchWithFixtures::FreshScratchWithFixtures() : previous_(std::filesystem::current_path()) {
    clearScratch();
    for (const auto& e : std::filesystem::directory_iterator(SDFDEM_FUZZ_FIXTURES))
        std::filesystem::copy_file(e.path(), scratchDirectory() / e.path().filename());
    std::filesystem::current_path(scratchDirectory());
}

FreshScratchWithFixtures::~FreshScratchWithFixtures() {
    std::error_code ignored;
    std::filesystem::current_path(previous_, ignored);
}

void abortOnInternalError(int exitCode) {
    if (exitCode == exit_code::kInternal) std::abort();
}

}  // namespace sdfdem::fuzz

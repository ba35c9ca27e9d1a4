// Scratch files for the fuzz targets (fuzz_scratch.h).
#include "fuzz/fuzz_scratch.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace sdfdem::fuzz {

namespace {

struct Scratch {
    std::filesystem::path dir;
    Scratch() {
        const char* tmp = std::getenv("TMPDIR");
        dir = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
              ("sdfdem-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
    }
    ~Scratch() {
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
    }
};

}  // namespace

const std::filesystem::path& scratchDirectory() {
    static const Scratch scratch;
    return scratch.dir;
}

std::filesystem::path writeScratchFile(const std::string& name, const std::uint8_t* data,
                                       std::size_t size) {
    const std::filesystem::path path = scratchDirectory() / name;
    std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    // The harness's own failure, not the code under test's: stop the fuzzer loudly.
    if (!out) throw std::runtime_error("fuzz harness: cannot write " + path.string());
    return path;
}

void clearScratch(std::initializer_list<std::string> keep) {
    for (const auto& entry : std::filesystem::directory_iterator(scratchDirectory())) {
        const std::string name = entry.path().filename().string();
        if (std::find(keep.begin(), keep.end(), name) == keep.end())
            std::filesystem::remove_all(entry.path());
    }
}

}  // namespace sdfdem::fuzz

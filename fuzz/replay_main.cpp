// Runs a fuzz target's LLVMFuzzerTestOneInput over files, without libFuzzer: the ordinary
// build's replay of the seed corpus (ctest fuzz_replay_*), and a way to rerun a crash found
// by scripts/fuzz under gdb or valgrind.
//
//   fuzz_replay_scenario fuzz/corpus/scenario            # every file in the folder
//   fuzz_replay_scenario crash-3f2a...                   # one file
//
// Exit 0 when every input ran. One input runs in this process: one that crashes or lets an
// exception escape the target ends it as it would end the fuzzer (abort), under gdb too.
// Several inputs run each in a child process of its own, as each file is read by a program of
// its own: OpenCASCADE 7.6 sometimes hangs parsing a damaged STEP file after another STEP file
// was read in the same process (docs/reliability.md, "Known limits"). A child that crashes,
// or runs past kSecondsPerInput, fails the replay, naming the file.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr unsigned kSecondsPerInput = 120;

void runHere(const std::vector<char>& bytes) {
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

// True when the input ran to its end in a child process within the time allowed.
bool runInChild(const std::filesystem::path& file, const std::vector<char>& bytes) {
    std::fflush(stderr);
    const pid_t child = fork();
    if (child < 0) {
        std::perror("fork");
        return false;
    }
    if (child == 0) {
        alarm(kSecondsPerInput);  // SIGALRM ends a child that hangs
        runHere(bytes);
        _exit(0);
    }
    int status = 0;
    while (waitpid(child, &status, 0) < 0)
        if (errno != EINTR) return false;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
        std::fprintf(stderr, "%s: ran past %u s\n", file.c_str(), kSecondsPerInput);
    else if (WIFSIGNALED(status))
        std::fprintf(stderr, "%s: ended by signal %d (%s)\n", file.c_str(), WTERMSIG(status),
                     strsignal(WTERMSIG(status)));
    else
        std::fprintf(stderr, "%s: exited with %d\n", file.c_str(), WEXITSTATUS(status));
    return false;
}

std::vector<std::filesystem::path> inputsOf(const std::filesystem::path& arg) {
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(arg)) {
        for (const auto& e : std::filesystem::directory_iterator(arg))
            if (e.is_regular_file()) files.push_back(e.path());
        std::sort(files.begin(), files.end());  // a fixed order: a failure repeats
    } else {
        files.push_back(arg);
    }
    return files;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE_OR_DIR...\n", argv[0]);
        return 2;
    }
    std::vector<std::filesystem::path> files;
    for (int i = 1; i < argc; ++i) {
        if (!std::filesystem::exists(argv[i])) {
            std::fprintf(stderr, "%s: no such file or folder: %s\n", argv[0], argv[i]);
            return 2;
        }
        for (const auto& file : inputsOf(argv[i])) files.push_back(file);
    }
    std::size_t count = 0, failed = 0;
    for (const auto& file : files) {
        std::ifstream in(file, std::ios::binary);
        const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
        std::fprintf(stderr, "replay %s (%zu bytes)\n", file.c_str(), bytes.size());
        if (files.size() == 1)
            runHere(bytes);
        else if (!runInChild(file, bytes))
            ++failed;
        ++count;
    }
    if (failed) {
        std::fprintf(stderr, "%s: %zu of %zu inputs failed\n", argv[0], failed, count);
        return 1;
    }
    std::fprintf(stderr, "%s: %zu inputs ran\n", argv[0], count);
    return count > 0 ? 0 : 1;
}

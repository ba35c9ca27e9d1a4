// Running one of the project's programs as a user would, for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sdfdem::test {

struct ToolRun {
    int code;         ///< exit status
    std::string out;  ///< stdout
    std::string err;  ///< stderr
};

inline std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Runs build/bin/<tool> with `args` (a shell command line), capturing into files in `dir`.
inline ToolRun runTool(const std::string& tool, const std::string& args,
                       const std::filesystem::path& dir) {
    const std::string cmd = std::string(SDFDEM_BIN_DIR) + "/" + tool + " " + args + " >" +
                            (dir / "stdout.txt").string() + " 2>" + (dir / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
}

}  // namespace sdfdem::test

#include "core/build_info.h"

#include "build_commit.h"  // generated: SDFDEM_GIT_COMMIT (cmake/BuildCommit.cmake)

namespace sdfdem {

const char* buildVersion() {
    return SDFDEM_VERSION;
}

const char* buildCommit() {
    return SDFDEM_GIT_COMMIT;
}

std::string versionLine(const std::string& program) {
    return program + " " + buildVersion() + " (commit " + buildCommit() + ")";
}

}  // namespace sdfdem

#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace sdfdem {

void assertionFailed(const char* expr, const char* file, int line, const char* msg) {
    std::fprintf(stderr,
                 "sdfdem internal error: %s\n  assertion '%s' failed at %s:%d\n"
                 "  please report this with the command line that caused it\n",
                 msg, expr, file, line);
    std::abort();
}

}  // namespace sdfdem

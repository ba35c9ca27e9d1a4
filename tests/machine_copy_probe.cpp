// A probe of RankGroup::oneCopyPerMachine under mpirun, for MpiRanks tests: each rank says
// whether it made the bytes, what it got, and whether its view of them is memory shared with
// the machine's other ranks (a shared mapping in /proc/self/maps) rather than a copy of its own.
//
//   mpirun -np 3 machine_copy_probe share   # rank r made 0|1 bytes N sum S facts F shared 0|1
//   mpirun -np 3 machine_copy_probe fail    # the first rank's make throws a UsageError
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/parallel/mpi_rank_group.h"

namespace {

/// True when `address` lies in a mapping of this process that other processes share (the
/// fourth character of its permissions in /proc/self/maps is 's').
bool inSharedMapping(const void* address) {
    const auto a = reinterpret_cast<std::uintptr_t>(address);
    std::ifstream maps("/proc/self/maps");
    std::string line;
    while (std::getline(maps, line)) {
        unsigned long long first = 0, last = 0;
        char perms[5] = {};
        if (std::sscanf(line.c_str(), "%llx-%llx %4s", &first, &last, perms) != 3) continue;
        if (a >= first && a < last) return perms[3] == 's';
    }
    return false;
}

sdfdem::MachineCopy makePattern() {
    auto bytes = std::make_shared<std::vector<char>>(1 << 20);
    for (std::size_t i = 0; i < bytes->size(); ++i) (*bytes)[i] = static_cast<char>(i * 7 + 13);
    sdfdem::MachineCopy copy;
    copy.facts = {'f', 'a', 'c', 't', 's'};
    copy.data = bytes->data();
    copy.size = bytes->size();
    copy.keep = bytes;
    return copy;
}

}  // namespace

int main(int argc, char** argv) {
    std::optional<sdfdem::MpiSession> mpi = sdfdem::MpiSession::startIfLaunched(argc, argv);
    if (!mpi || argc != 2) {
        std::fprintf(stderr, "usage: mpirun -np P machine_copy_probe share|fail\n");
        return 2;
    }
    const sdfdem::RankGroup& ranks = mpi->world();
    const bool fail = std::string(argv[1]) == "fail";
    bool made = false;
    try {
        const sdfdem::MachineCopy copy = ranks.oneCopyPerMachine([&] {
            made = true;
            if (fail) throw sdfdem::UsageError("the probe's grid is broken", "mend the probe");
            return makePattern();
        });
        std::uint64_t sum = 0;
        const auto* p = static_cast<const unsigned char*>(copy.data);
        for (std::size_t i = 0; i < copy.size; ++i) sum = sum * 31 + p[i];
        fmt::print("rank {} made {} bytes {} sum {} facts {} shared {}\n", ranks.rank(),
                   made ? 1 : 0, copy.size, sum, std::string(copy.facts.begin(), copy.facts.end()),
                   inSharedMapping(copy.data) ? 1 : 0);
    } catch (const sdfdem::UsageError& e) {
        fmt::print("rank {} made {} usage error: {} ({})\n", ranks.rank(), made ? 1 : 0, e.what(),
                   e.hint());
        return sdfdem::exit_code::kBadUsage;
    }
    return 0;
}

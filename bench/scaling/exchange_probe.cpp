// The cost of the halo's exchange between two ranks of this machine, by itself: no force pass
// and no imbalance to wait for. Both ranks send each other one message of B bytes through
// RankGroup::exchangeWithPeers (the path of the halo, halo_exchange.h), R times for each size;
// rank 0 prints one JSON line per size with the median seconds of one exchange, from which
// bench/scaling/model.py takes the on-node latency (the smallest size) and rate (the largest).
//
//   mpirun -np 2 --bind-to none build/bin/exchange_probe [--repeats R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

#include "solver/parallel/mpi_rank_group.h"

int main(int argc, char** argv) {
    int repeats = 200;
    CLI::App app("the halo exchange's latency and rate between two ranks of this machine");
    app.add_option("--repeats", repeats, "exchanges of each size (median)")
        ->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);
    std::optional<sdfdem::MpiSession> mpi = sdfdem::MpiSession::startIfLaunched(argc, argv);
    if (!mpi || mpi->world().size() != 2) {
        std::fprintf(stderr, "exchange_probe: run it as two MPI ranks (mpirun -np 2)\n");
        return 2;
    }
    const sdfdem::RankGroup& ranks = mpi->world();
    const int other = 1 - ranks.rank();
    for (const std::size_t bytes :
         {std::size_t{8}, std::size_t{1} << 16, std::size_t{1} << 20, std::size_t{1} << 23}) {
        std::vector<sdfdem::PeerBytes> out{{other, std::vector<char>(bytes, 'x')}};
        std::vector<sdfdem::PeerBytes> in{{other, std::vector<char>(bytes)}};
        std::vector<double> seconds;
        for (int r = 0; r < repeats + 5; ++r) {
            (void)ranks.bitwiseOr(0);  // both ranks start each exchange together
            const auto start = std::chrono::steady_clock::now();
            ranks.exchangeWithPeers(out, in);
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (r >= 5) seconds.push_back(s);  // the first ones set up the connection
        }
        std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
        if (ranks.rank() == 0)
            std::printf("{\"bytes\": %zu, \"median_seconds\": %.9g}\n", bytes,
                        seconds[seconds.size() / 2]);
    }
    return 0;
}

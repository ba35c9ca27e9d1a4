#include "solver/parallel/mpi_rank_group.h"

#include <mpi.h>

#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

#include "core/launcher_processes.h"

namespace sdfdem {

namespace {

/// Throws std::runtime_error (an internal error) when an MPI call failed.
void check(int code, const char* call) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw std::runtime_error(fmt::format("{} failed: {}", call, std::string(text, length)));
}

}  // namespace

class MpiRankGroup final : public RankGroup {
  public:
    MpiRankGroup() {
        check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
        check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
        // The ranks that share this one's memory: a communicator of the node, for its size.
        MPI_Comm node;
        check(
            MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node),
            "MPI_Comm_split_type");
        check(MPI_Comm_size(node, &onNode_), "MPI_Comm_size");
        MPI_Comm_free(&node);
    }
    int ranksOnThisNode() const override { return onNode_; }
    int rank() const override { return rank_; }
    int size() const override { return size_; }

    void allGather(const std::vector<char>& mine, std::vector<char>& all,
                   std::vector<std::size_t>& counts) const override {
        // MPI counts bytes in int: a rank's share of one exchange stays far below 2 GiB (it is
        // its blocks' forces or contacts, tens of bytes a particle).
        if (mine.size() > static_cast<std::size_t>(INT32_MAX))
            throw std::runtime_error(
                fmt::format("rank {} would send {} bytes at once, more than "
                            "MPI's int counts hold",
                            rank_, mine.size()));
        const int count = static_cast<int>(mine.size());
        std::vector<int> each(static_cast<std::size_t>(size_)), offset(each.size());
        check(MPI_Allgather(&count, 1, MPI_INT, each.data(), 1, MPI_INT, MPI_COMM_WORLD),
              "MPI_Allgather");
        std::size_t total = 0;
        counts.resize(each.size());
        for (std::size_t r = 0; r < each.size(); ++r) {
            if (total > static_cast<std::size_t>(INT32_MAX))
                throw std::runtime_error("an exchange of more than 2 GiB between ranks");
            offset[r] = static_cast<int>(total);
            counts[r] = static_cast<std::size_t>(each[r]);
            total += counts[r];
        }
        // resize(), not a new vector: the same size as the last step's zeroes nothing.
        all.resize(total);
        check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), each.data(), offset.data(),
                             MPI_BYTE, MPI_COMM_WORLD),
              "MPI_Allgatherv");
    }

    bool anyOf(bool mine) const override {
        int in = mine ? 1 : 0, out = 0;
        check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD), "MPI_Allreduce");
        return out != 0;
    }

  private:
    int rank_ = 0, size_ = 1, onNode_ = 1;
};

std::optional<MpiSession> MpiSession::startIfLaunched(int& argc, char**& argv) {
    if (launcherProcesses().variable.empty()) return std::nullopt;
    int provided = 0;
    check(MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_SERIALIZED) {
        MPI_Finalize();
        throw std::runtime_error(
            "this MPI library does not let several threads call it one at a time "
            "(MPI_THREAD_SERIALIZED), which sdfdem's threads need");
    }
    // Errors come back as codes (check() throws), not as an abort inside the library.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    return MpiSession();
}

MpiSession::MpiSession() : world_(std::make_unique<MpiRankGroup>()) {}

MpiSession::MpiSession(MpiSession&&) noexcept = default;
MpiSession& MpiSession::operator=(MpiSession&&) noexcept = default;

MpiSession::~MpiSession() {
    if (world_) MPI_Finalize();
}

const RankGroup& MpiSession::world() const {
    return *world_;
}

void MpiSession::abortRun(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);  // MPI_Abort does not return; should it, this rank still ends
}

}  // namespace sdfdem

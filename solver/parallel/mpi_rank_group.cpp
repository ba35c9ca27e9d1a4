#include "solver/parallel/mpi_rank_group.h"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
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

/// A message's size as MPI's int count; a halo of more than 2 GiB is an internal error.
int messageCount(std::size_t bytes) {
    if (bytes > static_cast<std::size_t>(INT32_MAX))
        throw std::runtime_error(
            fmt::format("a message of {} bytes between two ranks, more than MPI's int counts "
                        "hold",
                        bytes));
    return static_cast<int>(bytes);
}

/// Which class of error the first rank of a machine met in oneCopyPerMachine's `make`, so that
/// the others throw the same one (and exit with the same code).
enum class ErrorClass : std::uint64_t { None, Input, File, Usage, Other };

struct CaughtError {
    ErrorClass kind = ErrorClass::None;
    std::string what, hint;
};

CaughtError classify(std::exception_ptr error) {
    try {
        std::rethrow_exception(error);
    } catch (const UsageError& e) {
        return {ErrorClass::Usage, e.what(), e.hint()};
    } catch (const FileError& e) {
        return {ErrorClass::File, e.what(), e.hint()};
    } catch (const InputError& e) {
        return {ErrorClass::Input, e.what(), e.hint()};
    } catch (const std::exception& e) {
        return {ErrorClass::Other, e.what(), {}};
    } catch (...) {
        return {ErrorClass::Other, "an unknown exception", {}};
    }
}

[[noreturn]] void throwAs(const CaughtError& e) {
    switch (e.kind) {
        case ErrorClass::Usage:
            throw UsageError(e.what, e.hint);
        case ErrorClass::File:
            throw FileError(e.what, e.hint);
        case ErrorClass::Input:
            throw InputError(e.what, e.hint);
        default:
            throw std::runtime_error(e.what);
    }
}

/// Collective over `comm`: rank 0's string on every rank.
void broadcast(std::string& text, MPI_Comm comm) {
    std::uint64_t size = text.size();
    check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, comm), "MPI_Bcast");
    text.resize(size);
    check(MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, comm), "MPI_Bcast");
}

/// An MPI-3 shared-memory window. It is freed (a collective over the machine's ranks) when the
/// last holder lets go, unless that happens while an exception unwinds this rank: the other
/// ranks may then be waiting elsewhere, and the job is about to end with MPI_Abort.
struct SharedWindow {
    MPI_Win window = MPI_WIN_NULL;
    ~SharedWindow() {
        if (window != MPI_WIN_NULL && std::uncaught_exceptions() == 0) MPI_Win_free(&window);
    }
};

}  // namespace

class MpiRankGroup final : public RankGroup {
  public:
    MpiRankGroup() {
        check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
        check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
        // The ranks that share this one's memory: a communicator of the node, for its size.
        check(
            MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node_),
            "MPI_Comm_split_type");
        check(MPI_Comm_size(node_, &onNode_), "MPI_Comm_size");
        check(MPI_Comm_rank(node_, &rankOnNode_), "MPI_Comm_rank");
    }
    ~MpiRankGroup() override { MPI_Comm_free(&node_); }
    MpiRankGroup(const MpiRankGroup&) = delete;
    MpiRankGroup& operator=(const MpiRankGroup&) = delete;
    int ranksOnThisNode() const override { return onNode_; }
    int rank() const override { return rank_; }
    int size() const override { return size_; }

    void allGather(const std::vector<char>& mine, std::vector<char>& all,
                   const std::vector<std::size_t>& counts) const override {
        const Clock::time_point start = Clock::now();
        if (counts.size() != static_cast<std::size_t>(size_) ||
            mine.size() != counts[static_cast<std::size_t>(rank_)])
            throw std::logic_error(fmt::format("rank {} would send {} bytes where {} are expected",
                                               rank_, mine.size(),
                                               counts.size() > static_cast<std::size_t>(rank_)
                                                   ? counts[static_cast<std::size_t>(rank_)]
                                                   : 0));
        // MPI counts bytes in int: a rank's share of one exchange stays far below 2 GiB (its
        // blocks' particles, tens of bytes each).
        std::vector<int> each(counts.size()), offset(counts.size());
        std::size_t total = 0;
        for (std::size_t r = 0; r < counts.size(); ++r) {
            each[r] = messageCount(counts[r]);
            offset[r] = messageCount(total);
            total += counts[r];
        }
        messageCount(total);
        // resize(), not a new vector: the same size as the last step's zeroes nothing.
        all.resize(total);
        check(MPI_Allgatherv(mine.data(), each[static_cast<std::size_t>(rank_)], MPI_BYTE,
                             all.data(), each.data(), offset.data(), MPI_BYTE, MPI_COMM_WORLD),
              "MPI_Allgatherv");
        traffic_.collectives += 1;
        traffic_.bytesSent += size_ > 1 ? mine.size() : 0;
        traffic_.bytesReceived += total - mine.size();
        traffic_.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    }

    std::uint32_t bitwiseOr(std::uint32_t mine) const override {
        const Clock::time_point start = Clock::now();
        std::uint32_t out = 0;
        check(MPI_Allreduce(&mine, &out, 1, MPI_UINT32_T, MPI_BOR, MPI_COMM_WORLD),
              "MPI_Allreduce");
        traffic_.collectives += 1;
        traffic_.bytesSent += size_ > 1 ? sizeof mine : 0;
        traffic_.bytesReceived += sizeof mine * static_cast<std::uint64_t>(size_ - 1);
        traffic_.seconds += std::chrono::duration<double>(Clock::now() - start).count();
        return out;
    }

    void startPeerExchange(const std::vector<PeerBytes>& out,
                           std::vector<PeerBytes>& in) const override {
        const Clock::time_point start = Clock::now();
        if (!requests_.empty()) throw std::logic_error("a peer exchange is already under way");
        // Every receive is posted before any send, so no pair of ranks waits on the other;
        // each message is one MPI message of a size both sides know (no probe, no count).
        std::vector<MPI_Request>& requests = requests_;
        requests.reserve(out.size() + in.size());
        constexpr int kTag = 17;
        for (PeerBytes& m : in) {
            requests.emplace_back();
            check(MPI_Irecv(m.bytes.data(), messageCount(m.bytes.size()), MPI_BYTE, m.rank, kTag,
                            MPI_COMM_WORLD, &requests.back()),
                  "MPI_Irecv");
            traffic_.bytesReceived += m.bytes.size();
            traffic_.peerBytesReceived += m.bytes.size();
        }
        for (const PeerBytes& m : out) {
            requests.emplace_back();
            check(MPI_Isend(m.bytes.data(), messageCount(m.bytes.size()), MPI_BYTE, m.rank, kTag,
                            MPI_COMM_WORLD, &requests.back()),
                  "MPI_Isend");
            traffic_.bytesSent += m.bytes.size();
        }
        traffic_.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    }

    void finishPeerExchange() const override {
        const Clock::time_point start = Clock::now();
        check(
            MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE),
            "MPI_Waitall");
        requests_.clear();
        traffic_.collectives += 1;
        traffic_.seconds += std::chrono::duration<double>(Clock::now() - start).count();
    }

    RankTraffic traffic() const override { return traffic_; }

    MachineCopy oneCopyPerMachine(const std::function<MachineCopy()>& make) const override {
        if (onNode_ == 1) return make();  // alone on the machine: its copy is the machine's
        // 1. The machine's first rank makes the bytes; everyone learns their size, or the error.
        const bool first = rankOnNode_ == 0;
        MachineCopy made;
        CaughtError error;
        if (first) {
            try {
                made = make();
            } catch (...) {
                error = classify(std::current_exception());
            }
        }
        std::uint64_t head[3] = {static_cast<std::uint64_t>(error.kind), made.facts.size(),
                                 made.size};
        check(MPI_Bcast(head, 3, MPI_UINT64_T, 0, node_), "MPI_Bcast");
        if (static_cast<ErrorClass>(head[0]) != ErrorClass::None) {
            broadcast(error.what, node_);
            broadcast(error.hint, node_);
            error.kind = static_cast<ErrorClass>(head[0]);
            throwAs(error);
        }
        MachineCopy copy;
        copy.facts.resize(head[1]);
        check(MPI_Bcast(first ? made.facts.data() : copy.facts.data(), static_cast<int>(head[1]),
                        MPI_CHAR, 0, node_),
              "MPI_Bcast");
        if (first) copy.facts = made.facts;
        // 2. One window on the machine, all of it the first rank's; the others map it. Its
        // start need not be aligned (Open MPI keeps its own data in front): it is allocated
        // 63 bytes longer, and the bytes go at the first rank's next 64-byte boundary.
        copy.size = head[2];
        constexpr std::uint64_t kAlign = 64;
        auto window = std::make_shared<SharedWindow>();
        void* base = nullptr;
        check(MPI_Win_allocate_shared(static_cast<MPI_Aint>(first ? copy.size + kAlign - 1 : 0), 1,
                                      MPI_INFO_NULL, node_, &base, &window->window),
              "MPI_Win_allocate_shared");
        MPI_Aint bytes = 0;
        int unit = 0;
        check(MPI_Win_shared_query(window->window, 0, &bytes, &unit, &base),
              "MPI_Win_shared_query");
        std::uint64_t pad = (kAlign - reinterpret_cast<std::uintptr_t>(base) % kAlign) % kAlign;
        check(MPI_Bcast(&pad, 1, MPI_UINT64_T, 0, node_), "MPI_Bcast");
        base = static_cast<char*>(base) + pad;
        if (reinterpret_cast<std::uintptr_t>(base) % kAlign != 0)
            throw std::runtime_error(
                "the ranks of this machine map its shared memory at addresses that differ "
                "modulo 64 bytes");
        // 3. The first rank fills it; a barrier between two syncs (the MPI-3 idiom for loads
        // and stores in a shared window) makes the bytes visible to the others.
        check(MPI_Win_lock_all(MPI_MODE_NOCHECK, window->window), "MPI_Win_lock_all");
        if (first && copy.size > 0) std::memcpy(base, made.data, copy.size);
        made = MachineCopy{};  // its own copy goes now
        check(MPI_Win_sync(window->window), "MPI_Win_sync");
        check(MPI_Barrier(node_), "MPI_Barrier");
        check(MPI_Win_sync(window->window), "MPI_Win_sync");
        check(MPI_Win_unlock_all(window->window), "MPI_Win_unlock_all");
        copy.data = base;
        copy.keep = std::move(window);
        return copy;
    }

  private:
    using Clock = std::chrono::steady_clock;
    mutable RankTraffic traffic_;
    mutable std::vector<MPI_Request> requests_;  ///< of the peer exchange under way    ///< a
                                                 ///< record kept by the const collectives
    MPI_Comm node_ = MPI_COMM_NULL;              ///< the ranks of this machine, in world rank order
    int rank_ = 0, size_ = 1, onNode_ = 1, rankOnNode_ = 0;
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
    if (!world_) return;  // moved from
    world_.reset();       // its communicator is freed before MPI ends
    MPI_Finalize();
}

const RankGroup& MpiSession::world() const {
    return *world_;
}

void MpiSession::abortRun(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);  // MPI_Abort does not return; should it, this rank still ends
}

}  // namespace sdfdem

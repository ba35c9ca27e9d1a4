// Progress of long work, in the manner of OpenVDB's interrupter: algorithms take a Progress&
// and report stages and work done; the program decides how it is shown.
//
// On a terminal a single line is redrawn: "mesh2sdf  distances  [#####.....]  52%  3.1 s".
// Elsewhere (CI logs, pipes) one line per finished stage is printed; with quiet nothing.
// advance() may be called from any worker thread.
//
// Example:
//   Progress progress(Progress::Mode::Auto, "mesh2sdf");
//   progress.beginStage("distances", leafCount);
//   tbb::parallel_for(..., [&](auto r) { ...; progress.advance(r.size()); });
//   progress.endStage();
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace sdfdem {

class Progress {
  public:
    /// Silent: not even warnings, for the ranks of an MPI run but rank 0, whose output says
    /// the same (errors are still printed by the program's front).
    enum class Mode { Auto, Bar, Lines, Quiet, Silent };

    /// @param mode  Auto: a bar when stderr is a terminal, else lines
    /// @param program  the prefix shown before each stage
    explicit Progress(Mode mode = Mode::Quiet, std::string program = "");
    ~Progress();

    void beginStage(const std::string& name, std::uint64_t total);
    void advance(std::uint64_t done = 1);
    void endStage();

    /// Prints a message on its own line without breaking the bar (stderr); not when quiet or
    /// silent.
    void message(const std::string& text);
    /// As message(), also when quiet: --quiet silences progress, not warnings (Silent does).
    void warning(const std::string& text);

    /// Extra text drawn after the bar, e.g. "t = 0.012 s  5400 steps/s  ETA 1m20s".
    void setDetail(const std::string& text);

    Mode mode() const { return mode_; }

    /// True once a stop signal (SIGINT, SIGTERM, SIGHUP) arrived; the program must have
    /// installed the handlers (core/stop_signal.h), or the signal ends it instead.
    bool wasInterrupted() const;

    double stageSeconds() const;

  private:
    void draw(bool final);

    Mode mode_;
    std::string program_;
    std::string stage_;
    std::string detail_;
    std::uint64_t total_ = 0;
    std::atomic<std::uint64_t> done_{0};
    std::chrono::steady_clock::time_point stageStart_;
    std::chrono::steady_clock::time_point lastDraw_;
    std::mutex drawMutex_;
    bool active_ = false;
};

}  // namespace sdfdem

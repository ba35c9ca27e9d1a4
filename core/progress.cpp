#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

#include "core/stop_signal.h"

namespace sdfdem {

Progress::Progress(Mode mode, std::string program) : mode_(mode), program_(std::move(program)) {
    if (mode_ == Mode::Auto) mode_ = ::isatty(STDERR_FILENO) ? Mode::Bar : Mode::Lines;
}

// A stage still open here was left by an error or an interruption: it did not finish, so the
// line says so rather than "done" (and a bar gets its line ended before the error is printed).
Progress::~Progress() {
    if (!active_) return;
    if (mode_ == Mode::Bar) {
        std::lock_guard<std::mutex> lock(drawMutex_);
        std::fprintf(stderr, "\n");
    } else if (mode_ == Mode::Lines) {
        std::fprintf(stderr, "%s: %s stopped after %.2f s\n", program_.c_str(), stage_.c_str(),
                     stageSeconds());
    }
}

bool Progress::wasInterrupted() const {
    return stopRequested();
}

void Progress::beginStage(const std::string& name, std::uint64_t total) {
    if (active_) endStage();
    stage_ = name;
    total_ = total;
    done_ = 0;
    stageStart_ = lastDraw_ = std::chrono::steady_clock::now();
    active_ = true;
    if (mode_ == Mode::Bar) draw(false);
}

void Progress::advance(std::uint64_t done) {
    done_.fetch_add(done, std::memory_order_relaxed);
    if (mode_ != Mode::Bar) return;
    std::unique_lock<std::mutex> lock(drawMutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - lastDraw_ < std::chrono::milliseconds(100)) return;
    lastDraw_ = now;
    draw(false);
}

double Progress::stageSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - stageStart_).count();
}

void Progress::draw(bool final) {
    const double fraction =
        total_ == 0 ? 1.0 : std::min(1.0, static_cast<double>(done_.load()) / total_);
    const int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::string bar(filled, '#');
    bar.append(width - filled, '.');
    std::fprintf(stderr, "\r%s  %-18s [%s] %3d%%  %.1f s  %s\033[K%s", program_.c_str(),
                 stage_.c_str(), bar.c_str(), static_cast<int>(fraction * 100.0 + 0.5),
                 stageSeconds(), detail_.c_str(), final ? "\n" : "");
    std::fflush(stderr);
}

void Progress::endStage() {
    if (!active_) return;
    active_ = false;
    if (mode_ == Mode::Bar) {
        std::lock_guard<std::mutex> lock(drawMutex_);
        done_ = total_;
        draw(true);
    } else if (mode_ == Mode::Lines) {
        std::fprintf(stderr, "%s: %s done in %.2f s\n", program_.c_str(), stage_.c_str(),
                     stageSeconds());
    }
}

void Progress::setDetail(const std::string& text) {
    std::lock_guard<std::mutex> lock(drawMutex_);
    detail_ = text;
}

void Progress::message(const std::string& text) {
    if (mode_ == Mode::Quiet || mode_ == Mode::Silent) return;
    warning(text);
}

void Progress::warning(const std::string& text) {
    if (mode_ == Mode::Silent) return;
    std::lock_guard<std::mutex> lock(drawMutex_);
    if (mode_ == Mode::Bar && active_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s\n", text.c_str());
}

}  // namespace sdfdem

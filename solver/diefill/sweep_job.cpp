#include "solver/diefill/sweep_job.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_paths.h"
#include "solver/diefill/die_fill_pictures.h"
#include "solver/scenario/scenario.h"

extern char** environ;

namespace sdfdem {

namespace {

std::string speedLabel(double v) {
    return fmt::format("v_{:g}", v);
}

/// -o DIR is a directory or can be made one, and neither sweep.csv nor sweep.png there is the
/// scenario or a wall's grid. (Each run checks its own folder, DIR/v_<speed>.)
void checkSweepDestination(const Scenario& scenario, const SweepOptions& o,
                           const std::filesystem::path& dir) {
    checkOutputDirectory(dir, "-o");
    OutputPaths paths;
    paths.addInput(o.scenario, "the scenario");
    for (const WallSpec& w : scenario.walls)
        paths.addInput(w.gridFile, "the grid of wall '" + w.name + "'");
    paths.addOutput(dir / "sweep.csv", "-o");
    paths.addOutput(dir / "sweep.png", "-o");
    paths.checkNoClashes();
}

/// Starts `sdfdem run` for one speed; returns its pid.
pid_t startRun(const SweepOptions& o, double speed, const std::filesystem::path& dir, int threads) {
    std::vector<std::string> args = {"sdfdem",
                                     "run",
                                     o.scenario.string(),
                                     "-q",
                                     "-o",
                                     dir.string(),
                                     "--shoe-speed",
                                     fmt::format("{:.17g}", speed),
                                     "--threads",
                                     std::to_string(threads)};
    if (o.endTime) {
        args.push_back("--end-time");
        args.push_back(fmt::format("{:.17g}", *o.endTime));
    }
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    createOutputDirectory(dir, "-o");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string log = (dir / "run.log").string();
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
        throw UsageError(
            fmt::format("cannot start sdfdem run for {} m/s: {}", speed, std::strerror(rc)));
    return pid;
}

SweepPoint readPoint(double speed, const std::filesystem::path& dir, int status) {
    SweepPoint p;
    p.speed = speed;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream in(dir / "summary.json");
    if (code != 0 || !in) {
        std::ifstream log(dir / "run.log");
        std::stringstream text;
        text << log.rdbuf();
        std::string last = text.str();
        if (last.size() > 400) last = last.substr(last.size() - 400);
        p.message = fmt::format("exit {}: {}", code, last);
        return p;
    }
    const auto j = nlohmann::json::parse(in);
    p.fillRatio = j["die_fill"]["fill_ratio"].get<double>();
    p.dieMass = j["die_fill"]["die_mass_kg"].get<double>();
    p.wallClock = j["total_wall_clock_s"].get<double>();
    p.ok = true;
    return p;
}

}  // namespace

std::vector<double> parseSpeeds(const std::string& text, const std::string& flag) {
    std::vector<double> v;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            std::size_t used = 0;
            const double x = std::stod(item, &used);
            if (used != item.size() || !(x > 0.0) || !std::isfinite(x)) throw std::exception();
            v.push_back(x);
        } catch (const std::exception&) {
            throw UsageError(fmt::format("{} {}: '{}' is not a speed > 0 in m/s", flag, text, item),
                             "e.g. --shoe-speed 0.05,0.1,0.2,0.4");
        }
    }
    if (v.empty()) throw UsageError(fmt::format("{}: no speeds given", flag));
    std::sort(v.begin(), v.end());
    if (std::adjacent_find(v.begin(), v.end()) != v.end())
        throw UsageError(fmt::format("{} {}: a speed is given twice", flag, text));
    return v;
}

SweepResult runSweep(const SweepOptions& o, Progress& progress) {
    // Read the scenario once here, so that a bad file fails before anything starts.
    const Scenario scenario = loadScenarioFile(o.scenario);
    if (!scenario.dieFill.enabled)
        throw UsageError(
            fmt::format("{}: a sweep needs a [die_fill] section (the shoe speed is "
                        "what it varies)",
                        o.scenario.string()));
    SweepResult result;
    result.outputDir = o.outputDir.empty()
                           ? std::filesystem::path("out") / ("sweep_" + scenario.simulation.name)
                           : o.outputDir;
    checkSweepDestination(scenario, o, result.outputDir);
    createOutputDirectory(result.outputDir, "-o");

    const int cores = std::max(1u, std::thread::hardware_concurrency());
    const int jobs = std::clamp(o.jobs > 0 ? o.jobs : cores, 1, static_cast<int>(o.speeds.size()));
    const int threads = std::max(1, cores / jobs);
    progress.message(fmt::format("sweep: {} speeds, {} at a time with {} thread{} each, into {}",
                                 o.speeds.size(), jobs, threads, threads == 1 ? "" : "s",
                                 result.outputDir.string()));
    std::map<pid_t, std::size_t> running;
    std::vector<SweepPoint> points(o.speeds.size());
    std::size_t next = 0, finished = 0;
    progress.beginStage("sweep", o.speeds.size());
    while (finished < o.speeds.size()) {
        while (next < o.speeds.size() && static_cast<int>(running.size()) < jobs) {
            const pid_t pid =
                startRun(o, o.speeds[next], result.outputDir / speedLabel(o.speeds[next]), threads);
            running[pid] = next++;
        }
        int status = 0;
        const pid_t pid = ::waitpid(-1, &status, 0);
        if (pid < 0) break;
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const std::size_t k = it->second;
        running.erase(it);
        points[k] = readPoint(o.speeds[k], result.outputDir / speedLabel(o.speeds[k]), status);
        ++finished;
        progress.advance(1);
        progress.message(
            points[k].ok
                ? fmt::format("  v = {:g} m/s: δ = {:.4f} ({:.0f} s)", points[k].speed,
                              points[k].fillRatio, points[k].wallClock)
                : fmt::format("  v = {:g} m/s: FAILED, {}", points[k].speed, points[k].message));
    }
    progress.endStage();
    result.points = points;

    std::vector<double> v, d;
    for (const SweepPoint& p : points)
        if (p.ok && p.fillRatio > 0.0) {
            v.push_back(p.speed);
            d.push_back(p.fillRatio);
        }
    if (v.size() >= 3) result.fit = fitCriticalVelocity(v, d);

    AtomicFile csv(result.outputDir / "sweep.csv");
    std::string text = "shoe_speed_m_s,fill_ratio,die_mass_kg,wall_clock_s,ok,law_fill_ratio\n";
    for (const SweepPoint& p : points) {
        const double law = result.fit && result.fit->ok()
                               ? criticalVelocityLaw(p.speed, result.fit->vc, result.fit->n)
                               : std::nan("");
        text += fmt::format("{:.17g},{:.17g},{:.17g},{:.3f},{},{:.17g}\n", p.speed, p.fillRatio,
                            p.dieMass, p.wallClock, p.ok ? 1 : 0, law);
    }
    csv.write(text);
    csv.commit();
    writeSweepPlot(result, scenario.simulation.name, result.outputDir / "sweep.png");
    return result;
}

}  // namespace sdfdem

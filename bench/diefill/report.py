#!/usr/bin/env python3
"""The tables of bench/diefill/run from its diefill.csv: medians over the repeats, per code,
core count and phase, and the ratio sdfdem / LIGGGHTS of their throughputs (> 1: sdfdem is
faster)."""
import argparse
import csv
import datetime
import platform
import statistics
import sys


def median(values):
    values = [float(v) for v in values if v != ""]
    return statistics.median(values) if values else None


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("csv")
    ap.add_argument("--variant", required=True)
    ap.add_argument("--stroke-steps", type=int, required=True)
    ap.add_argument("--load", default="")
    ap.add_argument("--cpus", default="")
    a = ap.parse_args()
    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("report.py: no runs in " + a.csv)
    groups = {}
    for r in rows:
        groups.setdefault((r["solver"], int(r["cores"]), r["phase"]), []).append(r)
    phases = [p for p in ("settle", "stroke", "rest") if any(k[2] == p for k in groups)]
    cores = sorted({k[1] for k in groups})
    repeats = max(len(v) for v in groups.values())

    def cell(solver, c, phase, key):
        g = groups.get((solver, c, phase))
        return median(r[key] for r in g) if g else None

    model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    print("## Die fill: sdfdem against LIGGGHTS\n")
    print(f"{datetime.date.today()}, {model}, CPUs {a.cpus}, {platform.system()} {platform.release()}; "
          f"load average {a.load} (before / after).")
    what = ("the whole fill (0.3 s settling, 0.08 m stroke at 0.1 m/s, 0.2 s rest)" if a.variant == "full"
            else f"the short variant: {a.stroke_steps} steps of stroke from the settled bed")
    print(f"22,607 spheres of 1 mm, Δt = 4 µs; {what}; median of {repeats} interleaved runs.")
    print("Loop time: sdfdem summary.json wall_clock_s, LIGGGHTS \"Loop time\"; CPU use: (user + system) /")
    print("wall-clock of the whole process; ratio = sdfdem / LIGGGHTS throughput at equal cores.\n")
    print("| phase | cores | sdfdem loop s | LIGGGHTS loop s | sdfdem particle-steps/s | LIGGGHTS particle-steps/s | ratio |")
    print("|---|---|---|---|---|---|---|")
    for c in cores:
        totals = [0.0, 0.0]
        for p in phases:
            s, l = cell("sdfdem", c, p, "loop_s"), cell("liggghts", c, p, "loop_s")
            sr, lr = cell("sdfdem", c, p, "particle_steps_per_s"), cell("liggghts", c, p, "particle_steps_per_s")
            totals = [totals[0] + (s or 0), totals[1] + (l or 0)]
            ratio = f"{sr / lr:.2f}" if sr and lr else "—"
            fmt = lambda x, d: "—" if x is None else f"{x:,.{d}f}"
            print(f"| {p} | {c} | {fmt(s, 1)} | {fmt(l, 1)} | {fmt(sr, 0)} | {fmt(lr, 0)} | {ratio} |")
        if len(phases) > 1 and totals[0] and totals[1]:
            print(f"| all | {c} | {totals[0]:,.1f} | {totals[1]:,.1f} | | | {totals[1] / totals[0]:.2f} |")
    print("\n| code | cores | CPU use over the run (of the cores) | spheres in the die at the end | spheres left |")
    print("|---|---|---|---|---|")
    last = phases[-1]
    for solver in ("sdfdem", "liggghts"):
        for c in cores:
            g = groups.get((solver, c, last))
            if not g:
                continue
            # CPU use over the run: each process's (user + system) over their wall-clock (sdfdem
            # runs a process per phase, LIGGGHTS one for all).
            uses = []
            for rep in sorted({r["repeat"] for r in rows if r["solver"] == solver and int(r["cores"]) == c}):
                procs = {(r["process_wall_s"], r["cpu_use"]) for r in rows
                         if r["solver"] == solver and int(r["cores"]) == c and r["repeat"] == rep}
                wall = sum(float(w) for w, _ in procs)
                uses.append(sum(float(w) * float(u) for w, u in procs) / wall)
            die = median(r["in_die"] for r in g)
            left = median(r["particles_left"] for r in g)
            print(f"| {solver} | {c} | {statistics.median(uses):.2f} of {c} | {die:.0f} | {left:.0f} |")


if __name__ == "__main__":
    main()

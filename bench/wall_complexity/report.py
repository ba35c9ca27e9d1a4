#!/usr/bin/env python3
"""The table of bench/wall_complexity/run from complexity.csv: per tessellation level, the
triangles, mesh2sdf's time and memory, and each code's median step time, with its change from
the coarsest level; and the plot data (step time against log10 triangles)."""
import argparse
import csv
import datetime
import math
import statistics


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("csv")
    ap.add_argument("--cores", required=True)
    ap.add_argument("--steps", required=True)
    ap.add_argument("--cpus", default="")
    ap.add_argument("--plot-data", required=True)
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv, newline="")))
    levels = sorted({int(r["level"]) for r in rows})

    def med(solver, k, key):
        v = [float(r[key]) for r in rows if r["solver"] == solver and int(r["level"]) == k and r[key] != ""]
        return statistics.median(v) if v else None

    tris = {k: int(next(r["triangles"] for r in rows if int(r["level"]) == k)) for k in levels}
    meta = {k: next((r for r in rows if int(r["level"]) == k and r["mesh2sdf_s"]), None) for k in levels}
    base = {s: med(s, levels[0], "step_ms") for s in ("sdfdem", "liggghts")}
    model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    repeats = max(sum(1 for r in rows if r["solver"] == s and int(r["level"]) == k) for s in ("sdfdem", "liggghts") for k in levels)
    print("## Wall cost against the die table's triangle count\n")
    print(f"{datetime.date.today()}, {model}, CPUs {a.cpus}; {a.cores} cores each, {a.steps} steps, "
          f"median of {repeats}. Step time = loop time / steps; change = against level {levels[0]}.\n")
    print("| level | triangles | mesh2sdf s | mesh2sdf peak MiB | sdfdem ms/step | change | LIGGGHTS ms/step | change | sdfdem / LIGGGHTS speed |")
    print("|---|---|---|---|---|---|---|---|---|")
    with open(a.plot_data, "w") as plot:
        for k in levels:
            s, l = med("sdfdem", k, "step_ms"), med("liggghts", k, "step_ms")
            ch = lambda x, b: "—" if x is None or not b else f"{100 * (x / b - 1):+.1f}%"
            f = lambda x, d=3: "—" if x is None else f"{x:.{d}f}"
            m = meta[k]
            print(f"| {k} | {tris[k]:,} | {m['mesh2sdf_s'] if m else '—'} | {m['mesh2sdf_peak_mib'] if m else '—'} | "
                  f"{f(s)} | {ch(s, base['sdfdem'])} | {f(l)} | {ch(l, base['liggghts'])} | "
                  f"{f(l / s, 2) if s and l else '—'} |")
            for name, v in (("sdfdem (grid)", s), ("LIGGGHTS (mesh)", l)):
                if v is not None:
                    plot.write(f"{name}\tline\t{math.log10(tris[k]):.4f}\t{v:.5f}\n")
    die = {s: [med(s, k, "in_die") for k in levels] for s in ("sdfdem", "liggghts")}
    print("\nSpheres in the die at the end, per level: sdfdem "
          + ", ".join("—" if v is None else f"{v:.0f}" for v in die["sdfdem"])
          + "; LIGGGHTS " + ", ".join("—" if v is None else f"{v:.0f}" for v in die["liggghts"]) + ".")


if __name__ == "__main__":
    main()

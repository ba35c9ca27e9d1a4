#!/usr/bin/env python3
"""The tables of bench/scaling/run from its runs: report.py OUT P1 P2 ..."""
import datetime
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def mib(b):
    return f"{b / 1048576:.0f} MiB"


def main():
    out, ranks = sys.argv[1], [int(p) for p in sys.argv[2:]]
    cores = os.cpu_count()
    runs = os.path.join(out, "runs")
    print(f"bench/scaling/run, {datetime.date.today()}, {cores} cores; "
          f"runs of more ranks than cores are oversubscribed (their times do not count).\n")
    if os.path.exists(os.path.join(runs, f"memory_p{ranks[0]}.memory.json")):
        print("Memory of the gear die fill (two wall grids: the die table and the shoe) on P ranks, 5,000 steps:\n")
        print("| ranks | particles | machine, peak (sum of Pss) | machine, running | "
              "each rank's Rss, peak | each rank's Pss, peak |")
        print("|---|---|---|---|---|---|")
        for p in ranks:
            if not os.path.exists(os.path.join(runs, f"memory_p{p}.memory.json")):
                continue  # this run measured the million case alone
            m = load(os.path.join(runs, f"memory_p{p}.memory.json"))
            s = load(os.path.join(runs, f"memory_p{p}", "summary.json"))
            print(f"| {p} | {s['particles']:,} | {mib(m['peak_machine_pss_bytes'])} | "
                  f"{mib(m['running_machine_pss_bytes'])} | "
                  f"{mib(m['peak_rank_rss_bytes'])} | {mib(m['peak_rank_pss_bytes'])} |")
        print()
    if os.path.exists(os.path.join(runs, f"million_p{ranks[0]}.memory.json")):
        print("1,000,000 parcels settling in a box of planes on P ranks of one thread, 200 steps "
              "(rank 0's collectives):\n")
        print("| ranks | particle-steps/s | collectives a step | bytes received a step | "
              "share of the loop in collectives | ghosts a rank (mean, max) | machine memory | "
              "each rank's Rss |")
        print("|---|---|---|---|---|---|---|---|")
        for p in ranks:
            m = load(os.path.join(runs, f"million_p{p}.memory.json"))
            s = load(os.path.join(runs, f"million_p{p}", "summary.json"))
            r = s["rank_load"]
            flag = " (oversubscribed)" if p > cores else ""
            print(f"| {p}{flag} | {s['particle_steps_per_s']:.3g} | "
                  f"{r['collectives_per_step']:.1f} | {r['bytes_received_per_step'] / 1e6:.1f} MB | "
                  f"{100 * r['share_in_collectives']:.0f} % | "
                  f"{r['mean_ghosts_per_rank']:,.0f}, {r['max_ghosts_per_rank']:,.0f} | "
                  f"{mib(m['peak_machine_pss_bytes'])} | {mib(m['peak_rank_rss_bytes'])} |")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Runs a command and samples the memory of its sdfdem processes (the MPI ranks) until it ends.

    sample_memory.py OUT.json RANKS -- COMMAND ...

Every 0.2 s it reads /proc/PID/smaps_rollup of each descendant process named sdfdem: Rss (what
the process maps, memory it shares with the other ranks counted in full) and Pss (shared pages
divided among the processes that map them, so that the ranks' Pss add up to what the run takes
of the machine). OUT.json gets the peaks: of the sum of the ranks' Pss (the machine's), of
each rank's Rss and Pss, and the command's exit code, which is also this script's.
"""
import json
import os
import subprocess
import sys
import time


def children(pid):
    found = []
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            kids = [int(k) for k in f.read().split()]
    except OSError:
        return found
    for k in kids:
        found.append(k)
        found.extend(children(k))
    return found


def rollup(pid):
    """(Rss, Pss) in bytes, or None when the process is gone or is not sdfdem."""
    try:
        with open(f"/proc/{pid}/comm") as f:
            if f.read().strip() != "sdfdem":
                return None
        values = {}
        with open(f"/proc/{pid}/smaps_rollup") as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 2 and parts[0] in ("Rss:", "Pss:"):
                    values[parts[0][:-1]] = int(parts[1]) * 1024
        return values.get("Rss", 0), values.get("Pss", 0)
    except OSError:
        return None


def median(values):
    values = sorted(values)
    return values[len(values) // 2] if values else 0


def main():
    if len(sys.argv) < 5 or sys.argv[3] != "--":
        sys.exit("usage: sample_memory.py OUT.json RANKS -- COMMAND ...")
    out, expected, command = sys.argv[1], int(sys.argv[2]), sys.argv[4:]
    process = subprocess.Popen(command)
    peak_machine = peak_rss = peak_pss = 0
    ranks = 0
    running = []  # the machine's Pss in the samples that saw every rank
    while process.poll() is None:
        samples = [s for s in (rollup(p) for p in children(process.pid)) if s is not None]
        if samples:
            if len(samples) == expected:
                running.append(sum(pss for _, pss in samples))
            ranks = max(ranks, len(samples))
            peak_machine = max(peak_machine, sum(pss for _, pss in samples))
            peak_rss = max(peak_rss, max(rss for rss, _ in samples))
            peak_pss = max(peak_pss, max(pss for _, pss in samples))
        time.sleep(0.2)
    with open(out, "w") as f:
        json.dump({"exit_code": process.returncode, "ranks_seen": ranks,
                   "peak_machine_pss_bytes": peak_machine, "peak_rank_rss_bytes": peak_rss,
                   "peak_rank_pss_bytes": peak_pss,
                   "running_machine_pss_bytes": median(running[len(running) // 2:])}, f,
                  indent=2)
    sys.exit(process.returncode)


if __name__ == "__main__":
    main()

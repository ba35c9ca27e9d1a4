#!/usr/bin/env python3
"""Projects sdfdem's scaling on a cluster from what bench/scaling/run measured here.

    model.py OUT    (OUT: the folder of bench/scaling/run, default out/bench/scaling)

Measured here, read from OUT/runs/million_pP/summary.json:
  t_c    seconds per particle-step of one rank of one thread (the 1-rank run), the compute;
  g(n)   ghosts of a rank of n particles: the other ranks' particles its force pass reads
         (rank_load.mean_ghosts_per_rank), scaled with the area of its faces: g = c f n^(2/3)
         for f faces shared with other ranks, c fitted on the run whose cut has the most shared
         faces per rank (8 ranks: octants, 3 faces each);
  h      the halo's bytes a ghost: rank_load.mean_halo_bytes_per_rank_per_step over the ghosts
         (72 bytes of x, v and w a ghost; no force travels: both ranks of a cross pair compute it);
  r      the rest of what a rank receives, which grows with the whole run, not with its halo:
         every block's statistics each step and every particle at each rebuild and output
         (bytes_received_per_step less halo_bytes_received_per_step, 2 ranks), per particle of
         the other ranks;
  the on-node latency and rate of the halo's exchange by itself (OUT/exchange.jsonl, from
         exchange_probe: two ranks of this machine sending each other one message, medians;
         the latency of 8 bytes, the rate of 1 MiB, about a rank's halo);
  the imbalance of the force pass (rank_load.mean_imbalance of the 8-rank run), which the
         other ranks wait for;
and the gear die's pour (OUT/runs/memory_p1), a second, cheaper compute per particle-step.
Cited, not measured: a 100 Gb/s network (InfiniBand EDR: 12.5 GB/s per node link; MPI
latency alpha = 2 us, above the adapter's 0.6 us); 64 ranks (cores) a node; the halo's one
exchange a step costing one latency (every message is posted at once) plus its bytes;
allreduces of 2 log2(P) latencies (Thakur, Rabenseifner & Gropp 2005), two a step (the drift
agreement and the stop signal), and for the distributed store a third, of the statistics.
The exchange travels while the rank computes everything that reads no ghost (as built): the
model hides it behind the compute less the ghosts' share of it (g/n of the compute, about the
cross pairs that wait), and counts only what is left. The "halo a step" columns are that
remainder and the wait for the heaviest rank (the imbalance times the compute).
"""
import json
import math
import os
import sys

ALPHA = 2e-6          # s, MPI latency over the network
BETA = 12.5e9         # B/s, a node's 100 Gb/s link
RANKS_PER_NODE = 64
HALO_EXCHANGES = 1    # the ghosts' state after the drift
PARTICLE_BYTES = 1247  # measured peak memory per parcel of the 1M run (bench/million_parcels)


def load(path):
    with open(path) as f:
        return json.load(f)


def summary(out, p):
    return load(os.path.join(out, "runs", f"million_p{p}", "summary.json"))


def allreduce(p):
    return 2 * math.log2(p) * ALPHA if p > 1 else 0.0


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out/bench/scaling"
    one, two, eight = summary(out, 1), summary(out, 2), summary(out, 8)
    measured_ghosts = {p: summary(out, p)["rank_load"]["mean_ghosts_per_rank"] for p in (2, 4, 8)
                       if os.path.exists(os.path.join(out, "runs", f"million_p{p}"))}
    n_total = one["particles"]
    t_c = 1.0 / one["particle_steps_per_s"]
    n8 = n_total / 8
    l8 = eight["rank_load"]
    c = l8["mean_ghosts_per_rank"] / (3 * n8 ** (2 / 3))
    h = l8["mean_halo_bytes_per_rank_per_step"] / l8["mean_ghosts_per_rank"]
    l2 = two["rank_load"]
    rest = (l2["bytes_received_per_step"] - l2["halo_bytes_received_per_step"]) / (n_total / 2)
    probe = {}
    with open(os.path.join(out, "exchange.jsonl")) as f:
        for line in f:
            row = json.loads(line)
            probe[row["bytes"]] = row["median_seconds"]
    node_alpha = probe[8]
    on_node_rate = (1 << 20) / probe[1 << 20]
    imbalance = l8["mean_imbalance"]
    print(f"measured: t_c = {t_c * 1e9:.1f} ns per particle-step; ghosts g = {c:.3f} f n^(2/3) "
          f"(8 ranks: {l8['mean_ghosts_per_rank']:,.0f} at n = {n8:,.0f}); halo {h:.0f} bytes a "
          f"ghost; the rest {rest:.1f} bytes a step for each particle of the other ranks "
          f"({two['rank_load']['state_gathers']} gathers of the whole state in "
          f"{two['steps']} steps); on-node exchange {node_alpha * 1e6:.1f} us + "
          f"{on_node_rate / 1e9:.1f} GB/s; force-pass imbalance {imbalance:.3f}\n")

    def halo(n, p, ghosts=None, overlap=True):
        """Seconds of one step's halo exchange for a rank of n particles on p ranks that the
        compute of what reads no ghost does not hide (all of it without the overlap)."""
        if p == 1:
            return 0.0, 0
        ranks_here = min(p, RANKS_PER_NODE)
        nodes = max(1, p // RANKS_PER_NODE)
        if ghosts is None:  # a cube of a rank, all its faces shared with others
            ghosts = c * 6 * n ** (2 / 3)
        seconds = ghosts * h / on_node_rate + HALO_EXCHANGES * node_alpha
        if nodes > 1:  # the node's own faces cross the network, its ranks sharing the link
            node_faces = 6 if nodes >= 8 else {2: 1, 4: 2}.get(nodes, 3)
            node_ghosts = c * node_faces * (n * ranks_here) ** (2 / 3)
            seconds = max(seconds, node_ghosts * h / BETA + HALO_EXCHANGES * ALPHA)
        hidden = n * t_c * max(0.0, 1.0 - ghosts / n) if overlap else 0.0
        return max(0.0, seconds - hidden), ghosts

    def rest_of_run(n_all, p):
        """Seconds a step of what grows with the whole run: statistics and gathers."""
        if p == 1:
            return 0.0
        received = rest * n_all * (p - 1) / p
        return received / (BETA if p > RANKS_PER_NODE else on_node_rate)

    die = os.path.join(out, "runs", "memory_p1", "summary.json")
    t_die = 1.0 / load(die)["particle_steps_per_s"] if os.path.exists(die) else None

    print("Weak scaling, 100,000 particles a rank, as sdfdem is built (each rank advances its "
          "own particles with a halo, but holds all of them, and gathers all of them at rebuilds "
          "and outputs):\n")
    print("| ranks | particles | halo a step | the rest a step | memory a rank | efficiency |")
    print("|---|---|---|---|---|---|")
    for p in (1, 2, 8, 64, 1024):
        comp = 1e5 * t_c
        comm, _ = halo(1e5, p)
        comm += (imbalance - 1) * comp if p > 1 else 0.0  # the wait for the heaviest rank
        other = rest_of_run(p * 1e5, p) + 2 * allreduce(p)
        print(f"| {p} | {p * 1e5:,.0f} | {comm * 1e3:.2f} ms | {other * 1e3:,.2f} ms | "
              f"{p * 1e5 * PARTICLE_BYTES / 2**30:,.1f} GiB | "
              f"{100 * comp / (comp + comm + other):.1f} % |")

    print("\nWeak scaling, 100,000 particles a rank, with the store distributed as well (not "
          "built: each rank holds its own particles and its halo, migrates them at rebuilds, "
          "and reduces the statistics in one more allreduce); the last column with the compute "
          "per particle-step of the gear die's pour (the first 5,000 steps of "
          "scenarios/diefill_gear.toml on 1 rank here)"
          + (f", {t_die * 1e9:.0f} ns" if t_die else "") + ":\n")
    print("| ranks | nodes | particles | ghosts a rank | compute a step | halo a step | "
          "efficiency | efficiency, halo not overlapped | efficiency, gear pour |")
    print("|---|---|---|---|---|---|---|---|---|")
    for p in (1, 8, 64, 128, 512, 1024):
        comm, ghosts = halo(1e5, p)
        comm += 3 * allreduce(p)
        comp = 1e5 * t_c
        wait = (imbalance - 1) if p > 1 else 0.0  # for the heaviest rank, a share of compute
        exposed = halo(1e5, p, overlap=False)[0] + 3 * allreduce(p) + wait * comp
        die_eff = "–"
        if t_die:
            dcomp = 1e5 * t_die
            die_eff = f"{100 * dcomp / (dcomp * (1 + wait) + comm):.0f} %"
        comm += wait * comp
        print(f"| {p} | {max(1, p // RANKS_PER_NODE)} | {p * 1e5:,.0f} | {ghosts:,.0f} | "
              f"{comp * 1e3:.2f} ms | {comm * 1e3:.2f} ms | {100 * comp / (comp + comm):.0f} % | "
              f"{100 * comp / (comp + exposed):.0f} % | {die_eff} |")

    print(f"\nStrong scaling of the {n_total:,} particles (projected, store distributed; the "
          "ghosts of 2, 4 and 8 ranks are those measured):\n")
    print("| ranks | particles a rank | ghosts a rank | compute a step | halo a step | speed-up | "
          "efficiency |")
    print("|---|---|---|---|---|---|---|")
    serial = n_total * t_c
    for p in (1, 2, 4, 8, 64, 256, 1024):
        n = n_total / p
        comm, ghosts = halo(n, p, ghosts=measured_ghosts.get(p))
        comm += 3 * allreduce(p)
        comp = n * t_c
        comm += (imbalance - 1) * comp if p > 1 else 0.0
        print(f"| {p} | {n:,.0f} | {ghosts:,.0f} | {comp * 1e3:.3f} ms | {comm * 1e3:.3f} ms | "
              f"{serial / (comp + comm):.0f} | {100 * serial / (p * (comp + comm)):.0f} % |")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Projects sdfdem's scaling on a cluster from what bench/scaling/run measured here.

    model.py OUT    (OUT: the folder of bench/scaling/run, default out/bench/scaling)

Measured here, read from OUT/runs/million_pP/summary.json:
  t_c    seconds per particle-step of one rank of one thread (the 1-rank run), the compute;
  g(n)   ghosts of a rank of n particles: the other ranks' particles within cutoff + skin of
         its own (rank_load.mean_ghosts_per_rank of the largest run), scaled with the area of
         its faces: g = c * f * n^(2/3) for f faces shared with other ranks, c fitted here from
         the run whose cut has the most shared faces per rank (8 ranks: octants, 3 faces each);
  the replicated-data exchange: bytes a rank receives a step (rank_load.bytes_received_per_step)
         against 48 bytes for each particle of the other ranks.
and the gear die's pour (OUT/runs/memory_p1), a second, cheaper compute per particle-step.
Cited, not measured: a 100 Gb/s network (InfiniBand EDR: 12.5 GB/s per node link; MPI
latency alpha = 2 us, above the adapter's 0.6 us), 64 ranks (cores) a node, each rank's halo
sent as 6 messages a step (the staged x, y, z exchange of Plimpton 1995) of 88 bytes a ghost
(position, velocity, angular velocity, radius, material and id), and an allreduce of 2 log2(P)
latencies a step (the stop-signal agreement). The on-node copies run at the rate this machine's
collectives moved bytes (measured, 2 ranks). Nothing overlaps communication with compute.
"""
import json
import math
import os
import sys

ALPHA = 2e-6          # s, MPI latency over the network
BETA = 12.5e9         # B/s, a node's 100 Gb/s link
RANKS_PER_NODE = 64
GHOST_BYTES = 88
HALO_MESSAGES = 6
PARTICLE_BYTES = 1247  # measured peak memory per parcel of the 1M run (bench/million_parcels)


def load(path):
    with open(path) as f:
        return json.load(f)


def summary(out, p):
    return load(os.path.join(out, "runs", f"million_p{p}", "summary.json"))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "out/bench/scaling"
    one, two = summary(out, 1), summary(out, 2)
    eight = summary(out, 8)
    measured_ghosts = {p: summary(out, p)["rank_load"]["mean_ghosts_per_rank"] for p in (2, 4, 8)
                       if os.path.exists(os.path.join(out, "runs", f"million_p{p}"))}
    n_total = one["particles"]
    t_c = 1.0 / one["particle_steps_per_s"]
    n8 = n_total / 8
    c = eight["rank_load"]["mean_ghosts_per_rank"] / (3 * n8 ** (2 / 3))
    r2 = two["rank_load"]
    on_node_rate = r2["bytes_received_per_step"] * two["steps"] / r2["seconds_in_collectives"]
    print(f"measured: t_c = {t_c * 1e9:.1f} ns per particle-step; ghosts g = {c:.3f} f n^(2/3) "
          f"(8 ranks: {eight['rank_load']['mean_ghosts_per_rank']:,.0f} at n = {n8:,.0f}); "
          f"on-node collective rate {on_node_rate / 1e9:.2f} GB/s\n")

    def halo_step(n, p, t=t_c, ghosts=None):
        """Seconds of one step's compute and halo of a rank of n particles on p ranks."""
        ranks_here = min(p, RANKS_PER_NODE)
        nodes = max(1, p // RANKS_PER_NODE)
        if ghosts is None:  # a cube of a rank, all its faces shared with others
            ghosts = c * (6 if p > 1 else 0) * n ** (2 / 3)
        intra = ghosts * GHOST_BYTES / on_node_rate
        inter = 0.0
        if nodes > 1:  # the node's own faces cross the network, its ranks sharing the link
            node_faces = 6 if nodes >= 8 else {2: 1, 4: 2}.get(nodes, 3)
            node_ghosts = c * node_faces * (n * ranks_here) ** (2 / 3)
            inter = node_ghosts * GHOST_BYTES / BETA
        latency = HALO_MESSAGES * ALPHA + 2 * math.log2(p) * ALPHA if p > 1 else 0.0
        return n * t, max(intra, inter) + latency, ghosts

    die = os.path.join(out, "runs", "memory_p1", "summary.json")
    t_die = 1.0 / load(die)["particle_steps_per_s"] if os.path.exists(die) else None
    print("Weak scaling, 100,000 particles a rank (projected, spatial decomposition); the last "
          "column with the compute per particle-step of the gear die's pour (the first 5,000 steps "
          "of scenarios/diefill_gear.toml on 1 rank here)"
          + (f", {t_die * 1e9:.0f} ns" if t_die else "") + ":\n")
    print("| ranks | nodes | particles | ghosts a rank | compute a step | halo a step | "
          "efficiency | efficiency, gear pour |")
    print("|---|---|---|---|---|---|---|---|")
    for p in (1, 8, 64, 128, 512, 1024):
        comp, comm, ghosts = halo_step(1e5, p)
        die_eff = "–"
        if t_die:
            dcomp, dcomm, _ = halo_step(1e5, p, t_die)
            die_eff = f"{100 * dcomp / (dcomp + dcomm) if p > 1 else 100:.0f} %"
        print(f"| {p} | {max(1, p // RANKS_PER_NODE)} | {p * 1e5:,.0f} | {ghosts:,.0f} | "
              f"{comp * 1e3:.2f} ms | {comm * 1e3:.2f} ms | {100 * comp / (comp + comm):.0f} % | "
              f"{die_eff} |")

    print(f"\nStrong scaling of the {n_total:,} particles (projected, spatial decomposition; the "
          "ghosts of 2, 4 and 8 ranks are those measured):\n")
    print("| ranks | particles a rank | ghosts a rank | compute a step | halo a step | speed-up | "
          "efficiency |")
    print("|---|---|---|---|---|---|---|")
    serial = n_total * t_c
    for p in (1, 2, 4, 8, 64, 256, 1024):
        n = n_total / p
        comp, comm, ghosts = halo_step(n, p, ghosts=measured_ghosts.get(p))
        print(f"| {p} | {n:,.0f} | {ghosts:,.0f} | {comp * 1e3:.3f} ms | {comm * 1e3:.3f} ms | "
              f"{serial / (comp + comm):.0f} | {100 * serial / (p * (comp + comm)):.0f} % |")

    base = 1e5 * t_c
    print("\nThe replicated data sdfdem runs today, weak scaling at 100,000 a rank "
          "(projected from the measured 48 bytes a particle a step):\n")
    print("| ranks | particles | received a rank a step | its time on the link | memory a rank | "
          "efficiency |")
    print("|---|---|---|---|---|---|")
    for p in (1, 2, 8, 64, 1024):
        n = p * 1e5
        received = 48 * n * (p - 1) / p
        link = received / (BETA if p > RANKS_PER_NODE else on_node_rate)
        # every rank integrates every particle: t_c is mostly the force pass, so count the
        # integration at a fifth of it (the rank profile: 19 % of a step against 41 %)
        step = 1e5 * t_c + (n - 1e5) * t_c * 0.2 + link
        print(f"| {p} | {n:,.0f} | {received / 1e6:,.1f} MB | {link * 1e3:,.1f} ms | "
              f"{n * PARTICLE_BYTES / 2**30:,.1f} GiB | {100 * base / step:.1f} % |")


if __name__ == "__main__":
    main()

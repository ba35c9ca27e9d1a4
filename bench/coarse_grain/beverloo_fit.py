"""Beverloo's law fitted to the silo discharges of bench/coarse_grain/run, at each λ.

W = C ρ_b √g (D − k λ d)^2.5 (Beverloo, Leniger & van de Velde 1961, Chem. Eng. Sci. 15:260)
is linear in D after taking W^(1/2.5): W^0.4 = a (D − k λ d) with a = (C ρ_b √g)^0.4. A
least-squares line through (D, W^0.4) gives a and the intercept −a k λ d, so C and k.

Reads the measurements (one JSON object per run, with D, lam, rate_kg_per_s, bulk_density and
mean_parcel_diameter) on
stdin; prints a Markdown table; --plot-data writes the points and fitted lines as TSV
(series, D, W) for coarse_grain_measure plot-tsv.
"""
import argparse
import json
import statistics
import sys

G = 9.81


def fit(runs):
    """C, k and the mean bulk density of one λ's runs."""
    lam = runs[0]["lam"]
    rho_b = statistics.fmean(r["bulk_density"] for r in runs)
    line = statistics.linear_regression([r["D"] for r in runs],
                                        [r["rate_kg_per_s"] ** 0.4 for r in runs])
    a, b = line.slope, line.intercept
    parcel = statistics.fmean(r["mean_parcel_diameter"] for r in runs)  # λ d
    return {"C": a ** 2.5 / (rho_b * G ** 0.5), "k": -b / (a * parcel),
            "rho_b": rho_b, "a": a, "b": b}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot-data", help="write points and fitted lines here (TSV)")
    args = parser.parse_args()
    runs = [json.loads(line) for line in sys.stdin if line.strip()]
    lambdas = sorted({r["lam"] for r in runs})
    orifices = sorted({r["D"] for r in runs})
    fits = {lam: fit([r for r in runs if r["lam"] == lam]) for lam in lambdas}
    ref = fits[lambdas[0]]
    print()
    print("| λ | " + " | ".join(f"W at D = {d * 1e3:.0f} mm (kg/s)" for d in orifices)
          + " | ρ_b (kg/m³) | C | C / C(λ=1) | k | k / k(λ=1) |")
    print("|---" * (len(orifices) + 6) + "|")
    for lam in lambdas:
        w = {r["D"]: r["rate_kg_per_s"] for r in runs if r["lam"] == lam}
        f = fits[lam]
        print(f"| {lam} | " + " | ".join(f"{w[d]:.4f}" if d in w else "—" for d in orifices)
              + f" | {f['rho_b']:.0f} | {f['C']:.3f} | {f['C'] / ref['C']:.3f} | {f['k']:.2f} |"
              f" {f['k'] / ref['k']:.3f} |")
    if args.plot_data:
        with open(args.plot_data, "w") as out:
            for lam in lambdas:
                for r in (r for r in runs if r["lam"] == lam):
                    out.write(f"λ = {lam}\tpoints\t{r['D'] * 1e3}\t{r['rate_kg_per_s']}\n")
                f = fits[lam]
                for i in range(41):
                    d = orifices[0] * 0.9 + i / 40 * (orifices[-1] * 1.05 - orifices[0] * 0.9)
                    if d > -f["b"] / f["a"]:
                        w = (f["a"] * d + f["b"]) ** 2.5
                        out.write(f"λ = {lam} fit: C = {f['C']:.3f}, k = {f['k']:.2f}\tfit\t"
                                  f"{d * 1e3}\t{w}\n")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""A speed sweep from Python: the Skidträsk bridge (Cantero et al. 2016, seed §3) under ICE 2 as moving
forces at a few speeds, the peak deck acceleration at midspan against speed, and a plot if matplotlib is
there.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/speed_sweep.py [-o speed_sweep.png]

Each speed is one `viaduct simulate` of examples/skidtrask_ice2_moving_forces.json with speed_kmh
changed: the same engine and the same summary.json, without files or processes in between. For the
Eurocode verdicts over the whole speed range (40 m/s to 1.2 x the maximum line speed, EN 1991-2 §6.4.6.2,
with the HSLM trains) run a campaign: viaduct.run, docs/campaign.md.
"""
import argparse
import json
import os

import viaduct

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "..", "skidtrask_ice2_moving_forces.json")

# Deck acceleration limit for ballasted track, EN 1990 A2.4.4.2.1(4)P: 3.5 m/s² (no band filter here: the
# raw FE acceleration, shown for scale only; a campaign applies the filter and the checks).
BALLASTED_DECK_LIMIT_MS2 = 3.5


def peak_midspan_acceleration(summary):
    """The largest |a| of the deck section nearest midspan, m/s²."""
    mid = summary["bridge_length_m"] / 2
    section = min(summary["sections"], key=lambda s: abs(s["x_m"] - mid))
    return section["x_m"], section["max_abs_acceleration_ms2"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="speed_sweep.png", help="the plot (written if matplotlib imports)")
    parser.add_argument("--speeds-kmh", default="200,250,300,350", help="comma-separated speeds, km/h")
    args = parser.parse_args()

    with open(MODEL, encoding="utf-8") as f:
        model = json.load(f)
    model["outputs"]["history_every"] = 50  # only the summary is used: keep the histories small
    model["solver"]["free_vibration_s"] = 0.0

    speeds = [float(v) for v in args.speeds_kmh.split(",")]
    peaks = []
    print(f"{'speed_kmh':>10} {'x_m':>6} {'max|a|_ms2':>11}")
    for v in speeds:
        model["speed_kmh"] = v
        x, a = peak_midspan_acceleration(viaduct.simulate(model, history=False).summary)
        peaks.append(a)
        print(f"{v:10.0f} {x:6.1f} {a:11.4f}")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: no plot")
        return
    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(speeds, peaks, "o-", label="max |a| near midspan (unfiltered)")
    ax.axhline(BALLASTED_DECK_LIMIT_MS2, color="r", ls="--", label="3.5 m/s² (EN 1990 A2.4.4.2.1(4)P, ballasted)")
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel("deck acceleration (m/s²)")
    ax.set_title("Skidträsk bridge, ICE 2 as moving forces")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    print(f"plot: {args.output}")


if __name__ == "__main__":
    main()

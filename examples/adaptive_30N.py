#!/usr/bin/env python3
"""The thesis's adaptive 30 N experiment (section 6.1.5) from Python: load the bundled TALOS
arm, run scenarios/sim-adaptive-30N.yaml, plot the energy L = T + U against the limit L_lim.

    PYTHONPATH=build/python /usr/bin/python3 examples/adaptive_30N.py --out out/adaptive-30N.png
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import ecpd  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=os.path.join(HERE, "..", "scenarios", "sim-adaptive-30N.yaml"))
    parser.add_argument("--out", default="out/adaptive-30N.png", help="the PNG to write")
    args = parser.parse_args()

    arm = ecpd.Model()  # the bundled TALOS right arm, torso_2_link → arm_right_7_link
    q0 = [0, -1, 0, 0, 0, 0, 0]
    print(f"{len(arm.joints)} joints; holding torque at the start pose G(q0) = "
          + ", ".join(f"{g:.2f}" for g in arm.gravity(q0)) + " N·m")

    try:
        run = ecpd.simulate(args.scenario)
    except ecpd.NumericalError as e:  # keep what was computed and say so
        print(f"numerical failure: {e}", file=sys.stderr)
        run = e.result
    s, t, L = run.summary, run.trace["t"], run.trace["L"]
    print(f"{s['scenario']}: peak L {s['peak_energy_J']:.4f} J against L_lim {s['energy_limit_J']:g} J; "
          f"{s['time_over_limit_s']:.3f} s over the limit")

    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    ax.plot(t, L, label="L = T + U (J)", color="tab:blue")
    ax.plot(t, run.trace["T"], label="T, kinetic (J)", color="tab:green", linewidth=0.8)
    ax.axhline(s["energy_limit_J"], color="tab:red", linestyle="--", label=f"L_lim = {s['energy_limit_J']:g} J")
    peak = L.argmax()
    ax.annotate(f"peak {L[peak]:.2f} J at {t[peak]:.2f} s", (t[peak], L[peak]), xytext=(12, -4),
                textcoords="offset points")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("energy (J)")
    ax.set_title(f"{s['scenario']}: the energy L against its limit L_lim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    try:
        main()
    except ValueError as e:  # ecpd's input errors: one line, exit 2 as the command line
        print(f"adaptive_30N.py: {e}", file=sys.stderr)
        sys.exit(2)

"""The paper's run B6-2 from Python: a 30 deg course change with the K1 and K2 faults of B6
and compensator C1, through the SteeringGear, Mariner and RcsController FMUs that ship with the
shipcosim package; plotted as the paper's Fig. 14 with matplotlib.

    .venv/bin/python examples/python/b6_2.py [out.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import shipcosim

RECORDED = ["ship.psi", "rcs.psi_d", "rcs.delta_c", "gear.delta", "rcs.delta_hat", "rcs.c", "rcs.d",
            "ship.r", "rcs.u"]


def main(out: str) -> None:
    b6_2 = shipcosim.experiment("b6-2")
    results = b6_2.simulation("scenario").record(RECORDED).run()
    metrics = results.metrics()
    deg = np.degrees
    t = results.time
    figure, (heading, rudder, compensation) = plt.subplots(3, 1, sharex=True, figsize=(9, 9))
    heading.plot(t, deg(results["ship.psi"]), label="psi")
    heading.plot(t, deg(results["rcs.psi_d"]), "--", label="psi_d")
    heading.set_ylabel("heading (deg)")
    rudder.plot(t, deg(results["rcs.delta_c"]), label="delta_c (command)")
    rudder.plot(t, deg(results["gear.delta"]), label="delta (actual)")
    rudder.plot(t, deg(results["rcs.delta_hat"]), "--", label="delta_hat (ANFIS)")
    rudder.set_ylabel("rudder (deg)")
    compensation.plot(t, deg(results["rcs.c"]), label="c")
    compensation.plot(t, deg(results["rcs.d"]), label="d")
    compensation.set_ylabel("angle (deg)")
    compensation.set_xlabel("time (s)")
    for axes in (heading, rudder, compensation):
        axes.grid(True, alpha=0.3)
        axes.legend(loc="upper right")
    figure.suptitle(
        f"B6-2: K1 and K2 faults, compensator C1 (overshoot {metrics['overshoot_deg']:.2f} deg, "
        f"max |c| {metrics['max_abs_c_deg']:.2f} deg)"
    )
    figure.tight_layout()
    figure.savefig(out, dpi=100)
    print(f"B6-2: overshoot {metrics['overshoot_deg']:.2f} deg, t90 {metrics['t90_s']:.1f} s, "
          f"max |c| {metrics['max_abs_c_deg']:.2f} deg; figure in {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "b6_2.png")

"""Book chapter 6: robust designs against their nominal controllers under the same uncertainty.

For each chapter-6 scenario (Lyapunov redesign §6.1, robust backstepping §6.2, eqs. 6.5-6.64):
the error ``‖q − q_d‖`` of the robust and of the nominal run; and a Monte Carlo study of the
robust backstepping with both uncertainties (perturbed start, ±20 % inertia, reseeded noise).

Usage: python book_6_robust_control.py [OUT_DIR] [--runs N]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import auv  # noqa: E402
import auv.plot  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("out", nargs="?", default="figures", help="output directory")
    parser.add_argument("--runs", type=int, default=40, help="Monte Carlo runs per study")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in [n for n in auv.scenarios() if n.startswith("book-6")]:
        s = auv.Scenario.builtin(name)
        runs = {"robust": auv.simulate(s), "nominal": auv.simulate(s.nominal())}
        fig = auv.plot.error_comparison(runs, title=f"{name}: robust vs nominal, same uncertainty")
        path = out / f"{name.replace('-', '_').replace('.', '_')}_errors.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        print(f"wrote {path}")
    s = auv.Scenario.builtin("book-6.2-robust-backstepping-both")
    spread = [0.1, 0.1, 0.1, 0.05, 0.05, 0.05]
    studies = {
        label: auv.monte_carlo(sc, runs=args.runs, initial_spread=spread, mass_spread=0.2)
        for label, sc in [("robust", s), ("nominal", s.nominal())]
    }
    for label, study in studies.items():
        print(f"{label}: {study.summary()}")
    fig = auv.plot.monte_carlo_errors(studies, title=f"{s.name}: {args.runs} runs each")
    path = out / "book_6_2_monte_carlo_final_errors.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()

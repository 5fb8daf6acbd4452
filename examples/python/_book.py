"""Shared by the book-section scripts: run a built-in scenario and save its figures as PNG."""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import auv  # noqa: E402
import auv.plot  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main(scenario: str, prefix: str, names: Sequence[str], doc: str) -> list[Path]:
    parser = argparse.ArgumentParser(description=doc)
    parser.add_argument("out", nargs="?", default="figures", help="output directory")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    result = auv.simulate(auv.Scenario.builtin(scenario))
    print(f"{result.name}: {result.t.size} samples, {result.stats}, {result.message}")
    written = []
    for name, fig in auv.plot.figures(result, names).items():
        path = out / f"{prefix}_{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
        print(f"wrote {path}")
    return written

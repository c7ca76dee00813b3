"""Regenerate the README's synthesis figure: python docs/make_figures.py"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from linkage_lab import load_curve_csv, synthesize  # noqa: E402

HERE = Path(__file__).parent


def main():
    points = load_curve_csv(HERE.parent / "notebooks" / "data" / "foot_path.csv")
    result = synthesize(points)
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    result.plot(ax=ax)
    ax.set_title(f"synthesize(points): a crank-rocker through {points.size} digitised points\n"
                 f"RMS point error {result.rms_error_relative:.2%} of the curve's RMS radius", fontsize=10)
    fig.savefig(HERE / "figures" / "synthesis.png", dpi=100, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    main()

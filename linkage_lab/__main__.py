"""Command line: ``python -m linkage_lab synthesize CURVE.csv [--method paper|atlas] [--json OUT] [--plot OUT]``."""

from __future__ import annotations

import argparse
import sys

from .errors import LinkageError

EXAMPLE = """example:
  python -m linkage_lab synthesize my_curve.csv --json linkage.json --plot linkage.png

CURVE.csv holds one 'x,y' point per line along a simple closed curve (at least 8 points,
any units); lines starting with # and one header line are allowed. The placed four-bar is
printed as JSON (O2, O4, r2, r3, r4, r5, theta_c, branch in the curve's units and frame).
"""


def _parser():
    parser = argparse.ArgumentParser(prog="python -m linkage_lab",
                                     description="Four-bar linkage synthesis with Fourier descriptors.",
                                     epilog=EXAMPLE, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    syn = commands.add_parser("synthesize", help="find a crank-rocker whose coupler point traces a curve",
                              description="Find a crank-rocker whose coupler point traces the closed curve in CURVE.csv.",
                              epilog=EXAMPLE, formatter_class=argparse.RawDescriptionHelpFormatter)
    syn.add_argument("curve", metavar="CURVE.csv", help="x,y points along a simple closed curve")
    syn.add_argument("--method", choices=("atlas", "paper"), default="atlas",
                     help="atlas: ours, retrieval + refinement + point fit (default); paper: the published pipeline")
    syn.add_argument("--json", metavar="OUT.json", help="write the full result as JSON")
    syn.add_argument("--plot", metavar="OUT.png", help="save a figure of the target and the linkage")
    return parser


def _synthesize(args):
    from .curves import load_curve_csv
    from .synthesis import synthesize

    result = synthesize(load_curve_csv(args.curve), method=args.method)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            fh.write(result.to_json())
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 6))
        result.plot(ax=ax)
        fig.savefig(args.plot, dpi=110, bbox_inches="tight")
        plt.close(fig)
    import json

    summary = {"placed": result.placed.to_dict(), "grashof_type": result.grashof.name,
               "rms_point_error": result.rms_error, "rms_point_error_relative": result.rms_error_relative}
    print(json.dumps(summary, indent=2))


def main(argv=None):
    """Run the command line; returns the exit code (0 success, 1 bad input, 2 usage)."""
    args = _parser().parse_args(argv)
    try:
        _synthesize(args)
    except LinkageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"error: {exc.filename or ''}: {exc.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Compare two trained models on the US-101 sample from Python.

    PYTHONPATH=build/python python3 examples/python/compare.py
    PYTHONPATH=build/python python3 examples/python/compare.py \\
        --model configs/models/cslstm.toml runs/a/checkpoint/best.pt \\
        --model configs/models/giraffe.toml runs/b/checkpoint/best.pt

Without --model it trains V-LSTM and CS-LSTM (their "quick" profiles, a few
minutes on two cores) with `zoo train` into runs/python-compare/ the first
time, and reuses those checkpoints afterwards. For each model it prints the
table `zoo eval` prints for the same checkpoint (the numbers are zoo eval's:
zoo.evaluate runs its evaluation), then plots RMSE against the horizon:
rmse.png with matplotlib, else rmse.svg.
"""

import argparse
import os
import subprocess
import sys

import zoo

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAMPLE = os.path.join(ROOT, "configs", "datasets", "ngsim-us101-sample.toml")
DEFAULTS = [("vlstm", "quick"), ("cslstm", "quick")]


def train_defaults(out):
    """The default models' checkpoints, trained by zoo train where missing."""
    models = []
    for name, profile in DEFAULTS:
        config = os.path.join(ROOT, "configs", "models", f"{name}.toml")
        run = os.path.join(out, name)
        best = os.path.join(run, "checkpoint", "best.pt")
        if not os.path.exists(best):
            print(f"training {name} ({profile} profile) into {run}", file=sys.stderr)
            zoo_bin = os.path.join(ROOT, "build", "bin", "zoo")
            subprocess.run(
                [zoo_bin, "train", config, "--data", SAMPLE, "--profile", profile, "--out", run],
                check=True,
            )
        # The run's config.toml: the model config as trained, profile applied.
        models.append((os.path.join(run, "config.toml"), best))
    return models


def plot(results, out):
    """RMSE against horizon: a PNG with matplotlib, else an SVG of our own."""
    horizons = sorted(int(h) for h in next(iter(results.values()))["rmse"])
    seconds = [h / 10 for h in horizons]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        for name, r in results.items():
            plt.plot(seconds, [r["rmse"][str(h)] for h in horizons], marker="o", label=name)
        plt.xlabel("horizon (s)")
        plt.ylabel("RMSE (m)")
        plt.legend()
        path = os.path.join(out, "rmse.png")
        plt.savefig(path, dpi=120)
        return path
    except ImportError:
        return write_svg(results, horizons, seconds, os.path.join(out, "rmse.svg"))


def write_svg(results, horizons, seconds, path, w=480, h=320, pad=48):
    top = max(r["rmse"][str(k)] for r in results.values() for k in horizons) * 1.1
    x = lambda s: pad + (w - 2 * pad) * s / seconds[-1]  # noqa: E731
    y = lambda v: h - pad - (h - 2 * pad) * v / top  # noqa: E731
    colours = ["#1b6ca8", "#d1495b", "#66a182", "#edae49"]
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
        f'<line x1="{pad}" y1="{h - pad}" x2="{w - pad}" y2="{h - pad}" stroke="black"/>',
        f'<line x1="{pad}" y1="{pad}" x2="{pad}" y2="{h - pad}" stroke="black"/>',
        f'<text x="{w / 2}" y="{h - 12}" text-anchor="middle">horizon (s)</text>',
        f'<text x="14" y="{h / 2}" transform="rotate(-90 14 {h / 2})" text-anchor="middle">RMSE (m)</text>',
    ]
    for s in seconds:
        parts.append(f'<text x="{x(s):.1f}" y="{h - pad + 16}" text-anchor="middle">{s:g}</text>')
    for i, (name, r) in enumerate(results.items()):
        c = colours[i % len(colours)]
        points = " ".join(f"{x(s):.1f},{y(r['rmse'][str(k)]):.1f}" for s, k in zip(seconds, horizons))
        parts.append(f'<polyline points="{points}" fill="none" stroke="{c}" stroke-width="2"/>')
        parts.append(f'<text x="{pad + 8}" y="{pad + 16 * (i + 1)}" fill="{c}">{name}</text>')
    parts.append("</svg>")
    tmp = path + ".part"
    with open(tmp, "w") as f:
        f.write("\n".join(parts) + "\n")
    os.replace(tmp, path)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", nargs=2, action="append", metavar=("CONFIG", "CHECKPOINT"))
    parser.add_argument("--out", default=os.path.join(ROOT, "runs", "python-compare"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    models = args.model or train_defaults(args.out)

    test = zoo.Dataset(SAMPLE, split="test")
    results = {}
    for config, checkpoint in models:
        model = zoo.load_model(config, dataset=test, checkpoint=checkpoint)
        result = zoo.evaluate(model, test)  # what zoo eval --json prints
        print(zoo.metrics.table(result))
        results[model.name] = result
    print(f"figure: {plot(results, args.out)}")


if __name__ == "__main__":
    main()

"""What predicting through Python costs beside zoo's C++ (python/README.md).

    PYTHONPATH=build/python python3 bench/python_overhead.py [MODEL.toml ...]

For each model (default cv, vlstm, giraffe; untrained: the weights do not
change the time) it times model.predict from Python on batches of 1 and 64
US-101 test windows (median of 20 after 3 warm-up calls, one thread), runs
`zoo bench MODEL --batch 1,64 --threads 1 --json` for the same model in C++,
and prints both per window with the difference. Then one pass over the test
split: the Python loop (ds.batches + Evaluation.add) against zoo eval's own
evaluation (zoo.evaluate).
"""

import json
import os
import subprocess
import sys
import time

import torch

import zoo
from timing import median_ms  # bench/timing.py (the script's folder is on sys.path)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLE = os.path.join(ROOT, "configs", "datasets", "ngsim-us101-sample.toml")
ZOO = os.path.join(ROOT, "build", "bin", "zoo")


def cpp_ms_per_window(config):
    out = subprocess.run(
        [ZOO, "bench", config, "--batch", "1,64", "--threads", "1", "--json", "--quiet"],
        capture_output=True, text=True, check=True,
    ).stdout
    return {b["batch"]: b["inference"]["ms_per_window"] for b in json.loads(out)["batches"]}


def main():
    torch.set_num_threads(1)
    names = sys.argv[1:] or ["cv", "vlstm", "giraffe"]
    test = zoo.Dataset(SAMPLE, split="test")
    print("model     batch  python ms/window  C++ ms/window  difference ms/window")
    for name in names:
        config = name if name.endswith(".toml") else os.path.join(ROOT, "configs", "models", f"{name}.toml")
        model = zoo.load_model(config, dataset=test)
        model.eval()
        cpp = cpp_ms_per_window(config)
        for B in (1, 64):
            batch = test.batch(list(range(B)))
            py = median_ms(lambda: model.predict(batch), 20) / B
            print(f"{model.name:9} {B:5}  {py:16.4f}  {cpp[B]:13.4f}  {py - cpp[B]:+20.4f}")
    model = zoo.load_model(os.path.join(ROOT, "configs", "models", "vlstm.toml"), dataset=test)
    start = time.perf_counter()
    evaluation = zoo.Evaluation()
    for batch in test.batches(256):
        evaluation.add(model.predict(batch, target_only=True), batch)
    loop = time.perf_counter() - start
    start = time.perf_counter()
    zoo.evaluate(model, test)
    cli = time.perf_counter() - start
    n = len(test)
    print(f"vlstm, the {n} test windows: Python loop {loop:.2f} s ({n / loop:.0f} windows/s), "
          f"zoo eval's evaluation {cli:.2f} s ({n / cli:.0f} windows/s)")


if __name__ == "__main__":
    main()

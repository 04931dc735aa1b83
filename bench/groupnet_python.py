"""GroupNet's public Python code timed at RHINO's shapes (issue 19's comparison).

    git clone https://github.com/MediaBrain-SJTU/GroupNet /tmp/GroupNet
    python3 bench/groupnet_python.py /tmp/GroupNet [--threads 2]

GroupNet (Xu et al., CVPR 2022) is the multi-scale hypergraph predictor
closest to RHINO; its code is the reference users would otherwise run. It is
built here with RHINO's shapes: 30 history and 50 future frames, hidden
128, hypergraph scales 2, 3, 5 (plus its pairwise and whole-scene ones), a
32-dimensional latent, a learned prior, K 20; with 11 agents a window
where RHINO has 9 slots (its encoders fix the NBA's 11: two teams and the
ball), so its windows hold a fifth more agents. The windows are
random walks (the time does not depend on the values). Printed: parameters,
then ms per window of inference (model.inference, no_grad) at batch 1 and
64 and of a training step (forward with its four losses, backward, Adam) at
batch 64: the median of --repeats after 3 warm-up runs, on Debian's torch
(python3-torch, the same build and OpenBLAS as zoo's LibTorch) and zoo's heap tuning
(--plain-malloc: glibc's default). Compare with
`zoo bench configs/models/rhino.toml --batch 1,64 --threads 2` in the same
session.
"""

import argparse
import ctypes
import os
import sys
import types

import torch

from timing import median_ms  # bench/timing.py (the script's folder is on sys.path)


def windows(batch, agents, past, future):
    walk = torch.randn(batch, agents, past + future, 2).cumsum(2)
    return {"past_traj": walk[:, :, :past].contiguous(), "future_traj": walk[:, :, past:].contiguous()}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("repo", help="a clone of MediaBrain-SJTU/GroupNet")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeats", type=int, default=10)
    p.add_argument("--plain-malloc", action="store_true",
                   help="glibc's default heap instead of zoo's tuning (keep_freed_memory)")
    a = p.parse_args()
    if not os.path.isfile(os.path.join(a.repo, "model", "GroupNet_nba.py")):
        sys.exit(f"{a.repo}: expected a clone of GroupNet (model/GroupNet_nba.py is missing)")
    sys.path.insert(0, a.repo)
    # GroupNet's model files import tkinter (its TRUE) and glob2 without using
    # them; Debian's python3 has neither without more packages: stand-ins.
    for name in ("tkinter", "glob2"):
        try:
            __import__(name)
        except ImportError:
            stand_in = types.ModuleType(name)
            stand_in.TRUE = True
            sys.modules[name] = stand_in
    import model.GroupNet_nba as groupnet  # noqa: E402

    # Its code moves tensors with .cuda() in places: on a machine without a
    # GPU, .cuda() is the identity here (nothing else changes).
    if not torch.cuda.is_available():
        torch.Tensor.cuda = lambda self, *args, **kwargs: self
    GroupNet = groupnet.GroupNet

    torch.set_num_threads(a.threads)
    if not a.plain_malloc:
        # The heap tuning the zoo command applies (zoo::keep_freed_memory):
        # glibc keeps freed blocks instead of mapping fresh pages for each
        # big tensor. M_MMAP_MAX = -4 and M_TRIM_THRESHOLD = -1 (malloc.h).
        libc = ctypes.CDLL("libc.so.6")
        libc.mallopt(-4, 0)
        libc.mallopt(-1, 1 << 30)
    torch.manual_seed(0)
    agents, past, future = 11, 30, 50  # its encoders fix the NBA's 11 agents
    args = types.SimpleNamespace(
        past_length=past, future_length=future, hidden_dim=128, hyper_scales=[2, 3, 5],
        learn_prior=True, min_clip=2.0, num_decompose=2, sample_k=20, zdim=32, ztype="gaussian",
    )
    model = GroupNet(args, torch.device("cpu"))
    print(f"GroupNet at RHINO's shapes: {sum(q.numel() for q in model.parameters()):,} parameters, "
          f"{a.threads} threads, torch {torch.__version__}, "
          f"{'glibc default heap' if a.plain_malloc else 'heap kept (as zoo)'}")
    model.eval()
    for batch in (1, 64):
        data = windows(batch, agents, past, future)
        with torch.no_grad():
            ms = median_ms(lambda: model.inference(data), a.repeats)
        print(f"inference b {batch}: {ms / batch:.3f} ms per window")
    model.train()
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-4)
    data = windows(64, agents, past, future)

    def step():
        optimiser.zero_grad()
        model(data)[0].backward()
        optimiser.step()

    print(f"training step b 64: {median_ms(step, a.repeats) / 64:.3f} ms per window")


if __name__ == "__main__":
    main()

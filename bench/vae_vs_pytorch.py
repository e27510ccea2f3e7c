#!/usr/bin/python3
"""Furrow's VAE training against the same network in PyTorch for Python.

Both sides train the paper's VAE (Fig. 3; nodes/stages/learning/vae_network.cpp) on
the same synthetic maps with the same work per step: batch 6, the edge-aware
L1 of Eq. 8 plus the KL of Eq. 9 (weights 100 and 1), Adam at 1e-4, no
dropout, maps in asinh encoding, the edge weights from the linear encoding,
one loss read back per step. The rate is maps per second, the median of
epochs 2-6 (the first warms caches and allocators up), as
furrow-bench-learning reports it. Python's side is Debian's python3-torch,
which is the same libtorch 1.13 build Furrow links.

Each side trains in a fresh process. Python's runs with glibc's allocator
set as Furrow sets its own (learning_module.cpp: a fixed mmap threshold and
a large trim threshold; without them PyTorch-Python's rate swings with its
allocator's history), so the ratio is the code's, not the allocator's. The
two sides alternate, round after round, so that whatever else the machine
runs weighs on both alike; each side's figure is its median round.

  bench/vae_vs_pytorch.py [BUILD] [--sizes 64,256] [--threads 1] [--rounds 3]
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import time

import torch
import torch.nn as nn


def channels(layer, base=16, top=256):
    c = base
    for _ in range(layer):
        if c >= top:
            break
        c *= 2
    return min(c, top)


class Vae(nn.Module):
    """vae_network.cpp's VaeNetImpl without dropout or the linear path."""

    def __init__(self, size, latent=128):
        super().__init__()
        depth, s = 0, size
        while s > 4:
            s //= 2
            depth += 1
        enc, c_in = [], 1
        for layer in range(depth):
            out = channels(layer)
            enc += [nn.Conv2d(c_in, out, 5, stride=2, padding=2), nn.BatchNorm2d(out), nn.LeakyReLU(0.2)]
            c_in = out
        self.encoder = nn.Sequential(*enc)
        self.bottleneck = c_in
        flat = c_in * 16
        self.to_mu = nn.Linear(flat, latent)
        self.to_logvar = nn.Linear(flat, latent)
        self.from_latent = nn.Linear(latent, flat)
        dec = [nn.BatchNorm2d(c_in), nn.LeakyReLU(0.2)]
        for layer in range(depth - 1, -1, -1):
            out = 1 if layer == 0 else channels(layer - 1)
            dec.append(nn.ConvTranspose2d(c_in, out, 5, stride=2, padding=2, output_padding=1))
            dec += [nn.Tanh()] if layer == 0 else [nn.BatchNorm2d(out), nn.LeakyReLU(0.2)]
            c_in = out
        self.decoder = nn.Sequential(*dec)

    def forward(self, x):
        h = self.encoder(x).flatten(1)
        mu, logvar = self.to_mu(h), self.to_logvar(h).clamp(-30, 20)
        z = mu + torch.exp(0.5 * logvar) * torch.randn_like(mu)
        d = self.from_latent(z).view(z.size(0), self.bottleneck, 4, 4)
        return self.decoder(d), mu, logvar


def mean_over_valid(per_texel, mask):
    sums = (per_texel * mask).sum((1, 2, 3))
    counts = mask.sum((1, 2, 3)).clamp_min(1)
    return (sums / counts).mean()


def edge_weight(truth, mask, alpha):
    """map_losses.cpp's edge_weight (Eq. 8)."""
    gx, gy = torch.zeros_like(truth), torch.zeros_like(truth)
    dx = (truth[..., 1:] - truth[..., :-1]).abs() * mask[..., 1:] * mask[..., :-1]
    dy = (truth[..., 1:, :] - truth[..., :-1, :]).abs() * mask[..., 1:, :] * mask[..., :-1, :]
    gx[..., :-1] = dx
    gy[..., :-1, :] = dy
    return torch.log(alpha * torch.maximum(gx, gy) + 1) * mask


def random_maps(count, size):
    """learning_bench.cpp's random_maps (values differ; the work does not)."""
    g = torch.Generator().manual_seed(1)
    f = 0.1 + 0.3 * torch.rand(count, 1, 1, generator=g)
    p = 6.3 * torch.rand(count, 1, 1, generator=g)
    y = torch.arange(size, dtype=torch.float32).view(1, size, 1)
    x = torch.arange(size, dtype=torch.float32).view(1, 1, size)
    return (0.01 * torch.sin(f * y + p) * torch.cos(0.05 * x)).unsqueeze(1).contiguous()


def maps_for(size):
    return 240 if size <= 64 else 120 if size <= 128 else 60  # as learning_bench.cpp


def python_rate(size, threads, epochs=6, batch=6):
    torch.set_num_threads(threads)
    torch.manual_seed(1)
    maps = random_maps(maps_for(size), size)
    largest = maps.abs().max().item()
    knee = maps.pow(2).mean().sqrt().item()
    net = Vae(size)
    opt = torch.optim.Adam(net.parameters(), lr=1e-4)
    n, rates = maps.size(0), []
    for epoch in range(epochs):
        t0 = time.perf_counter()
        net.train()
        order = torch.randperm(n)
        seen = 0
        for b in range(0, n, batch):
            idx = order[b:b + batch]
            if idx.numel() < 2:
                continue
            m = maps[idx]
            mb = torch.ones_like(m)
            xb = torch.asinh(m / knee) / math.asinh(largest / knee) * mb
            recon, mu, logvar = net(xb)
            w = edge_weight(m / largest * mb, mb, 1000.0)
            rec = mean_over_valid(w * (recon - xb).abs(), mb)
            kl = (0.5 * (logvar.exp() + mu.pow(2) - logvar - 1)).sum(1).mean()
            total = 100 * rec + kl
            loss = total.item()
            if not math.isfinite(loss):
                raise RuntimeError("loss is not finite")
            opt.zero_grad()
            total.backward()
            opt.step()
            seen += idx.numel()
        rates.append(seen / (time.perf_counter() - t0))
    return statistics.median(rates[1:])


# What learning_module.cpp sets with mallopt when these are not set.
FURROW_ALLOCATOR = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20), "MALLOC_TRIM_THRESHOLD_": str(512 << 20)}


def python_rate_in_child(size, threads):
    env = dict(os.environ, **FURROW_ALLOCATOR)
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--python-rate", str(size), str(threads)], env=env,
                         check=True, capture_output=True, text=True).stdout
    return float(out.split()[-1])


def furrow_rate(build, size, threads):
    exe = os.path.join(build, "bin", "furrow-bench-learning")
    out = subprocess.run([exe, "--vae-rate", str(size), str(threads)], check=True, capture_output=True, text=True).stdout
    return float(out.split()[-1])


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--python-rate":
        print(f"{python_rate(int(sys.argv[2]), int(sys.argv[3])):.2f}")
        return
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build", nargs="?", default=os.path.join(here, "..", "build"))
    ap.add_argument("--sizes", default="64,256")
    ap.add_argument("--threads", default="1", help="libtorch intra-op threads, e.g. 1,2")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    print(f"VAE training, maps/s (median of epochs 2-6; median of {a.rounds} alternating rounds); "
          f"torch {torch.__version__} for Python, Furrow on the same libtorch")
    print(f"{'size':>6} {'threads':>8} {'Furrow':>10} {'PyTorch':>10} {'ratio':>7}   rounds (Furrow / PyTorch)")
    for size in [int(s) for s in a.sizes.split(",")]:
        # The same network: the same parameter count, or no comparison.
        exe = os.path.join(a.build, "bin", "furrow-bench-learning")
        ours_n = int(subprocess.run([exe, "--vae-parameters", str(size)], check=True, capture_output=True, text=True).stdout)
        theirs_n = sum(p.numel() for p in Vae(size).parameters())
        if ours_n != theirs_n:
            sys.exit(f"{size}²: Furrow's VAE has {ours_n} parameters, the Python one {theirs_n}: not the same network")
        print(f"{size:>5}²  {ours_n:,} parameters on both sides")
        for threads in [int(t) for t in a.threads.split(",")]:
            ours, theirs = [], []
            for _ in range(a.rounds):
                ours.append(furrow_rate(a.build, size, threads))
                theirs.append(python_rate_in_child(size, threads))
            f, p = statistics.median(ours), statistics.median(theirs)
            rounds = " ".join(f"{x:.1f}/{y:.1f}" for x, y in zip(ours, theirs))
            print(f"{size:>5}² {threads:>8} {f:>10.1f} {p:>10.1f} {f / p:>7.2f}   {rounds}")
            sys.stdout.flush()


if __name__ == "__main__":
    main()

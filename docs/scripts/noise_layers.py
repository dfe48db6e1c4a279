#!/usr/bin/env python3
"""Where a run's particle noise lives: the noise of `energy.csv`'s `fluid_noise`
(crates/sph-sim/src/noise.rs) computed again from the run's VTU files and averaged per particle
over layers: the surface row (within 1.5 dx of the highest particle of its column), the rows
below it to 6 dx, the bulk, and the bed rows (z < 3 dx above the lowest fluid row's bed at z0).

    python3 docs/scripts/noise_layers.py RUN_DIR DX H_FACTOR [X0,X1] [--every N] [--z0 Z]

The noise of particle i is 1/2 m_i |u_i - c0|^2, c0 the value at x_i of the weighted
least-squares linear fit of its fluid neighbours' velocities (itself left out; weights the
Wendland C2 kernel of h = H_FACTOR dx), as in the solver. Needs numpy and scipy. Prints one
line per VTU file (every N-th): the fluid's kinetic energy and noise (J/m) in [X0, X1) and
the mean noise per particle (uJ/m) in each layer.
"""
import base64
import glob
import re
import sys

import numpy as np
from scipy.spatial import cKDTree

TYPES = {"Float64": "<f8", "UInt8": "u1", "UInt32": "<u4", "UInt16": "<u2", "UInt64": "<u8"}


def read_vtu(path):
    """The arrays of one of the solver's binary VTU files (UInt64 headers, no compression)."""
    s = open(path).read()
    out = {"t": float(re.search(r'Name="TimeValue"[^>]*>([^<]+)<', s).group(1))}
    pattern = (r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d+)")? '
               r'format="binary"[^>]*>([^<]*)<')
    for typ, name, nc, data in re.findall(pattern, s):
        raw = base64.b64decode(data.strip())
        n = int(np.frombuffer(raw[:8], "<u8")[0])
        a = np.frombuffer(raw[8:8 + n], TYPES[typ])
        out[name] = a.reshape(-1, int(nc)) if nc else a
    return out


def wendland(q):
    return np.where(q < 2, (1 - q / 2) ** 4 * (2 * q + 1), 0.0)


def noise(d, dx, hf, xr):
    h = hf * dx
    fl = d["kind"] == 0
    if xr:
        fl &= (d["Points"][:, 0] >= xr[0]) & (d["Points"][:, 0] < xr[1])
    x, u = d["Points"][fl][:, :2], d["velocity"][fl][:, :2]
    m, rho = d["mass"][fl], d["density"][fl]
    p = cKDTree(x).query_pairs(2 * h, output_type="ndarray")
    i, j = np.concatenate([p[:, 0], p[:, 1]]), np.concatenate([p[:, 1], p[:, 0]])
    r = x[j] - x[i]
    w = m[j] / rho[j] * wendland(np.linalg.norm(r, axis=1) / h)
    basis = np.stack([np.ones(len(i)), r[:, 0] / h, r[:, 1] / h], 1)
    mom = np.zeros((len(x), 3, 3))
    rhs = np.zeros((len(x), 3, 2))
    np.add.at(mom, i, w[:, None, None] * basis[:, :, None] * basis[:, None, :])
    np.add.at(rhs, i, w[:, None, None] * basis[:, :, None] * u[j][:, None, :])
    fit = np.linalg.solve(mom + 1e-12 * np.eye(3), rhs)[:, 0, :]
    return x, 0.5 * m * ((u - fit) ** 2).sum(1), 0.5 * m * (u ** 2).sum(1)


def main():
    args = sys.argv[1:]
    every, z0 = 1, 0.0
    if "--every" in args:
        k = args.index("--every")
        every = int(args[k + 1])
        del args[k:k + 2]
    if "--z0" in args:
        k = args.index("--z0")
        z0 = float(args[k + 1])
        del args[k:k + 2]
    run, dx, hf = args[0], float(args[1]), float(args[2])
    xr = tuple(map(float, args[3].split(","))) if len(args) > 3 else None
    for f in sorted(glob.glob(f"{run}/vtu/*.vtu"))[::every]:
        d = read_vtu(f)
        x, e, ek = noise(d, dx, hf, xr)
        col = np.floor(x[:, 0] / dx).astype(int)
        top = {}
        for c, z in zip(col, x[:, 1]):
            top[c] = max(top.get(c, -1e9), z)
        depth = np.array([top[c] - z for c, z in zip(col, x[:, 1])])
        bed = x[:, 1] < z0 + 3 * dx
        layers = [("surface", (depth < 1.5 * dx) & ~bed),
                  ("below", (depth >= 1.5 * dx) & (depth < 6 * dx) & ~bed),
                  ("bulk", (depth >= 6 * dx) & ~bed), ("bed", bed)]
        cells = " ".join(f"{n} {1e6 * e[k].mean():7.2f}" if k.any() else f"{n} -"
                         for n, k in layers)
        print(f"t = {d['t']:6.2f} s  kinetic {ek.sum():9.4f}  noise {e.sum():8.5f} J/m  "
              f"per particle (uJ/m): {cells}")


if __name__ == "__main__":
    main()

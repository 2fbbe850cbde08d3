#!/usr/bin/env python3
"""The FEM bodies of a model, each cut open along a plane through its centre (docs/scene-format.md,
"FEM bodies"): the exterior faces of the elements on one side of the cut, drawn in 3D, one panel a
body, so that the mesh through a wall or across a cross-section can be seen.

python3 mesh_view.py model.h5 -o mesh.png [--axis y] [--elevation 15] [--azimuth -75]
"""

import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

# The six faces of a VTK_HEXAHEDRON, outward.
FACES = np.array(((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)))


def exterior(faces):
    """The faces (rows of node indices) that only one of the given elements holds."""
    _, inverse, count = np.unique(np.sort(faces, axis=1), axis=0, return_inverse=True, return_counts=True)
    return faces[count[inverse.reshape(-1)] == 1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", help="a shard HDF5 file with /mesh (model.h5 or any stage's output)")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    parser.add_argument("--axis", choices="xyz", default="y", help="normal of the cut (default y)")
    parser.add_argument("--elevation", type=float, default=15.0)
    parser.add_argument("--azimuth", type=float, default=-75.0)
    args = parser.parse_args()
    with h5py.File(args.model, "r") as f:
        if "mesh" not in f or "hex8" not in f["mesh"]:
            raise SystemExit(f"{args.model}: no /mesh/hex8 (a model without FEM bodies?)")
        x = np.asarray(f["mesh/node_position"]) * 1e3  # mm
        hexes = np.asarray(f["mesh/hex8"])
        body = np.asarray(f["mesh/element_body"])
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["bodies"].attrs["order"]]
    axis = "xyz".index(args.axis)
    centre = x[hexes].mean(axis=1)
    shown = np.unique(body)
    fig = plt.figure(figsize=(3.8 * len(shown), 4))
    for k, b in enumerate(shown):
        mine = body == b
        cut = np.median(centre[mine, axis])
        kept = np.flatnonzero(mine & (centre[:, axis] >= cut - 1e-12))
        poly = x[exterior(hexes[kept][:, FACES].reshape(-1, 4))]
        ax = fig.add_subplot(1, len(shown), k + 1, projection="3d")
        ax.add_collection3d(Poly3DCollection(poly, facecolor="#9ecae1", edgecolor="k", linewidth=0.3))
        lo, hi = poly.reshape(-1, 3).min(0), poly.reshape(-1, 3).max(0)
        mid, half = (lo + hi) / 2, (hi - lo).max() / 2
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        ax.set_title(f"{names[b]}: {int(mine.sum())} elements", fontsize=9)
        ax.set_axis_off()
        ax.view_init(args.elevation, args.azimuth)
    fig.tight_layout()
    fig.savefig(args.output, dpi=110)


if __name__ == "__main__":
    main()

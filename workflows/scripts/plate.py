#!/usr/bin/env python3
"""The witness plate's damage as numbers and a map (docs/workflows.md, "Plate report").

From a shard-plate output: the /damage metrics (perforations, craters, eroded mass, D_99,
D_RH), the energy ledger's hourglass share of the internal energy, the debris that reached the
plate (with the fragments file the plate started from: the points whose velocity changed, since
nothing but the plate acts on them) and what became of its energy and momentum, the run's cost, the
empirical anchors of the case (the bumper hole-diameter equation and the Whipple-shield
ballistic limit, scripts/anchors.py) against the plate's perforation, and the plate's front
face seen along the impact axis, each element coloured by its damage (plastic strain over the
erosion strain, 1 when eroded) with the D_99 and D_RH circles drawn.

Run by Snakemake through `script:` (input: plate.h5; output: markdown, figure), or by hand:
python3 plate.py plate.h5 [--debris fragments.h5] -o out_dir
"""

import argparse
import os
import sys

import h5py
import matplotlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import anchors as empirical  # noqa: E402
from runinfo import step_bounds  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402


def read(path):
    with h5py.File(path, "r") as f:
        if "damage" not in f:
            raise SystemExit(f"{path}: missing group '/damage' (not an output of shard-plate?)")
        d = f["damage"]
        damage = {k: d.attrs[k] for k in d.attrs}
        damage["element"] = np.asarray(d["element_damage"])
        mesh = {k: np.asarray(f["mesh"][k]) for k in ("node_position", "hex8", "eroded")}
        h = f["history"]
        last = {c: float(h[c][-1]) for c in h.attrs["columns"]}
        run = {k: f["run"].attrs[k] for k in f["run"].attrs}
        time = float(f.attrs.get("time", np.nan))
    return damage, mesh, last, run, time


def arrivals(plate_path, debris_path, axis):
    """The debris points that met the plate: between the bumper and the plate nothing acts on a
    mass point but the plate's contact, so a point whose velocity differs from the debris file's
    has touched it. Their mass, kinetic energy and axial momentum before and at the end."""
    with h5py.File(plate_path, "r") as f:
        whole = "--whole-fragments" in str(f.attrs.get("command", ""))
        body = np.asarray(f["particles/body"])
        order = [str(n) for n in f["bodies"].attrs["order"]]
        masspoints = [k for k, n in enumerate(order) if f["bodies"][n].attrs["method"] == "masspoints"]
        v1 = np.asarray(f["particles/velocity"])
    with h5py.File(debris_path, "r") as f:
        if "masspoints" not in f:
            raise SystemExit(f"{debris_path}: missing group '/masspoints' (not an output of shard-fragments?)")
        v0 = np.asarray(f["masspoints/velocity"])
        m = np.asarray(f["masspoints/mass"])
        if whole:
            # As shard-plate --whole-fragments built them: the resolved fragments, then the
            # particles of the others.
            resolved = np.asarray(f["fragments/resolved"]).astype(bool)
            spray = ~resolved[np.asarray(f["masspoints/fragment"])]
            v0 = np.concatenate([np.asarray(f["fragments/velocity"])[resolved], v0[spray]])
            m = np.concatenate([np.asarray(f["fragments/mass"])[resolved], m[spray]])
    points = np.flatnonzero(np.isin(body, masspoints))
    if len(points) != len(v0):
        raise SystemExit(f"{plate_path}: {len(points)} debris points, {debris_path}: {len(v0)} mass points")
    v1 = v1[points]
    hit = np.any(v1 != v0, axis=1)
    kinetic = lambda v: float(0.5 * np.sum(m[hit] * np.sum(v[hit] ** 2, axis=1)))  # noqa: E731
    along = lambda v: float(np.sum(m[hit] * (v[hit] @ axis)))  # noqa: E731
    return {"count": int(hit.sum()), "total": len(m), "mass": float(m[hit].sum()), "debris_mass": float(m.sum()),
            "kinetic_before": kinetic(v0), "kinetic_after": kinetic(v1), "debris_kinetic": float(0.5 * np.sum(m * np.sum(v0 ** 2, axis=1))),
            "momentum_before": along(v0), "momentum_after": along(v1)}


def arrival_rows(a, last):
    if a is None:
        return []
    transferred = a["momentum_before"] - a["momentum_after"]
    share = lambda x: f"{x / a['kinetic_before']:.1%}" if a["kinetic_before"] > 0 else "–"  # noqa: E731
    return [("debris that reached the plate", f"{a['count']} of {a['total']} points, {a['mass'] * 1e3:.3g} g of "
                                              f"{a['debris_mass'] * 1e3:.3g} g"),
            ("its kinetic energy on arrival / at the end", f"{a['kinetic_before']:.3g} J / {a['kinetic_after']:.3g} J "
                                                           f"(of {a['debris_kinetic']:.3g} J in all the debris)"),
            ("dissipated in the impacts (masspoint_impact) / of it heating the plate (impact_heat) / "
             "plate internal energy",
             f"{last.get('masspoint_impact', 0.0) + last.get('impact_heat', 0.0):.3g} J "
             f"({share(last.get('masspoint_impact', 0.0) + last.get('impact_heat', 0.0))}) / "
             f"{last.get('impact_heat', 0.0):.3g} J / "
             f"{last.get('internal_energy', 0.0):.3g} J ({share(last.get('internal_energy', 0.0))})"),
            ("axial momentum given to the plate", f"{transferred:.3g} N s "
                                                  f"({transferred / a['momentum_before']:.2f} of the arriving debris')"
             if a["momentum_before"] != 0 else "–")]


def front_faces(mesh, axis):
    """Each element's face that looks against the impact axis, as polygons in the plane."""
    x = mesh["node_position"]
    hexes = mesh["hex8"]
    e1 = np.cross(axis, [0.0, 1.0, 0.0] if abs(axis[1]) < 0.9 else [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    # Each element's front face: of its six faces, the one shared with no other element
    # (by the connectivity, so a dished or bulged plate keeps it) lying farthest uprange; the
    # elements whose such face lies ahead of their centre and faces along the axis form the
    # front layer.
    local = np.array(((0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)))
    faces = hexes[:, local]                                   # [E, 6, 4] node indices
    _, inverse, count = np.unique(np.sort(faces.reshape(-1, 4), axis=1), axis=0, return_inverse=True,
                                  return_counts=True)
    exterior = (count[inverse.reshape(-1)] == 1).reshape(faces.shape[:2])
    along = x[faces] @ axis                                   # [E, 6, 4]
    depth = np.where(exterior, along.mean(axis=2), np.inf)
    best = np.argmin(depth, axis=1)
    corners = faces[np.arange(len(hexes)), best]
    # Ahead of the element's centre and facing along the axis (not a side face of the rim).
    normal = np.cross(x[corners[:, 2]] - x[corners[:, 0]], x[corners[:, 3]] - x[corners[:, 1]])
    facing = np.abs(normal @ axis) > 0.5 * np.linalg.norm(normal, axis=1)
    layer = (depth[np.arange(len(hexes)), best] < (x[hexes] @ axis).mean(axis=1)) & facing
    pts = np.stack([x[corners] @ e1, x[corners] @ e2], axis=-1) * 1e3
    # Order each quadrilateral's corners by angle about its centre.
    middle = pts.mean(axis=1, keepdims=True)
    angle = np.arctan2(pts[..., 1] - middle[..., 1], pts[..., 0] - middle[..., 0])
    pts = np.take_along_axis(pts, np.argsort(angle, axis=1)[..., None], axis=1)
    return pts, layer, e1, e2


def plot(damage, mesh, path):
    axis = np.asarray(damage["axis_direction"], float)
    axis /= np.linalg.norm(axis)
    pts, layer, e1, e2 = front_faces(mesh, axis)
    # Per column of elements through the thickness, the worst damage shows on the front face.
    value = damage["element"]
    # An eroded element's nodes fly on freely when no live element holds them: its face would be
    # drawn stretched across the plate. Faces far larger than the front layer's median are left
    # out (they show as holes).
    area = 0.5 * np.abs(np.sum(pts[..., 0] * np.roll(pts[..., 1], -1, axis=1)
                               - np.roll(pts[..., 0], -1, axis=1) * pts[..., 1], axis=1))
    if layer.any():
        layer = layer & (area < 4.0 * np.median(area[layer]))
    fig, ax = plt.subplots(figsize=(5.6, 5.0))
    polys = PolyCollection(pts[layer], array=value[layer], cmap="magma_r", clim=(0, 1), edgecolors="none")
    ax.add_collection(polys)
    fig.colorbar(polys, ax=ax, label="damage: plastic strain / erosion strain (1: eroded)")
    centre = np.asarray(damage["axis_point"], float)
    c = np.array([centre @ e1, centre @ e2]) * 1e3
    for key, style, name in (("d99", "-", "$D_{99}$"), ("drh", "--", "$D_{RH}$")):
        d = float(damage[key]) * 1e3
        if d > 0:
            ax.add_patch(plt.Circle(c, d / 2, fill=False, color="tab:blue", ls=style, lw=1.2, label=f"{name} = {d:.1f} mm"))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("mm")
    ax.set_ylabel("mm")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(frameon=False, loc="upper right", fontsize=8)
    ax.set_title("witness plate, front face", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=170)
    plt.close(fig)


def anchor_rows(plate_path, damage):
    """The empirical anchors for a scene of a projectile, a bumper and a witness plate; none
    for other scenes."""
    try:
        case = empirical.read_case(plate_path)
    except (KeyError, StopIteration, ValueError, TypeError):
        return []
    a = empirical.anchors(case)
    verdict = "perforated" if a["perforated"] else "not perforated"
    shard = "perforated" if int(damage["perforations"]) > 0 else "not perforated"
    return [("bumper hole, Maiden et al. (1963)", f"{a['hole_diameter'] * 1e3:.1f} mm (t_b/d {a['t_b_over_d']:.3f})"),
            ("Whipple BLE (Christiansen 1993), critical diameter",
             f"{a['critical_diameter'] * 1e3:.2f} mm against d = {case['d'] * 1e3:.2f} mm: rear wall {verdict}"),
            ("witness plate here", shard)]


def markdown(damage, last, run, time, figure, label, anchors=(), arrived=()):
    internal = last.get("internal_energy", 0.0)
    hourglass = last.get("hourglass", 0.0)
    share = f"{hourglass / internal:.2f}" if internal > 0 else "–"
    rows = [("perforations / craters", f"{int(damage['perforations'])} / {int(damage['craters'])}"),
            ("D_99 / D_RH", f"{float(damage['d99']) * 1e3:.1f} mm / {float(damage['drh']) * 1e3:.1f} mm"),
            ("eroded elements / mass", f"{int(damage['eroded_elements'])} / {float(damage['eroded_mass']) * 1e3:.3g} g"),
            ("damaged / perforated area", f"{float(damage['damaged_area']) * 1e4:.2f} / "
                                          f"{float(damage['perforated_area']) * 1e4:.2f} cm²"),
            ("internal energy / hourglass energy", f"{internal:.3g} J / {hourglass:.3g} J (hourglass / internal {share})"),
            ("ledger balance", f"{last.get('balance', 0.0):.3g} J"),
            ("steps, wall time", f"{int(run['steps'])}, {float(run['wall_seconds']):.1f} s"),
            ("time step set by", step_bounds(run)),
            ("time by effect", ", ".join(f"{n.decode() if isinstance(n, bytes) else n} {float(t):.1f} s" for n, t in
                                         zip(np.atleast_1d(run.get("effects", [])), np.atleast_1d(run.get("effect_seconds", []))))
             or "–")]
    rows += list(arrived)
    rows += list(anchors)
    lines = [f"## Witness plate of `{label}` at t = {time * 1e6:.3g} µs", "", "| quantity | value |", "|---|---|"]
    lines += [f"| {a} | {b} |" for a, b in rows]
    lines += ["", f"![Witness plate damage]({figure})", ""]
    return "\n".join(lines)


def make(plate_path, out_dir, markdown_path=None, figure_path=None, label=None, debris_path=None):
    os.makedirs(out_dir, exist_ok=True)
    damage, mesh, last, run, time = read(plate_path)
    axis = np.asarray(damage["axis_direction"], float)
    arrived = arrivals(plate_path, debris_path, axis / np.linalg.norm(axis)) if debris_path else None
    figure_path = figure_path or os.path.join(out_dir, "damage.png")
    markdown_path = markdown_path or os.path.join(out_dir, "plate.md")
    plot(damage, mesh, figure_path)
    label = label or os.path.basename(os.path.dirname(os.path.abspath(plate_path)))
    with open(markdown_path, "w", encoding="utf-8") as out:
        out.write(markdown(damage, last, run, time, os.path.relpath(figure_path, os.path.dirname(markdown_path)), label,
                           anchor_rows(plate_path, damage), arrival_rows(arrived, last)))
    return markdown_path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("plate", help="plate.h5 written by shard-plate")
    parser.add_argument("--debris", help="the fragments file the plate started from (the debris that reached it)")
    parser.add_argument("-o", "--output", required=True, help="directory for plate.md and damage.png")
    args = parser.parse_args(argv)
    print(make(args.plate, args.output, debris_path=args.debris))


if __name__ == "__main__":
    if "snakemake" in globals():
        sm = globals()["snakemake"]
        if len(sm.log):
            sys.stderr = sys.stdout = open(sm.log[0], "w", encoding="utf-8")
        make(sm.input.plate, os.path.dirname(sm.output.markdown) or ".", markdown_path=sm.output.markdown,
             figure_path=sm.output.figure, label=sm.wildcards.run, debris_path=sm.input.debris)
    else:
        main()

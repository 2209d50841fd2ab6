"""Draw a world state as a PNG, or a lifetime as an animated GIF (matplotlib + pillow).

Input is a plain dict, so the world can feed it directly:
    step            int
    robot_xy        (n, 2) metres        robot_heading (n,) radians
    carrying        (n,) block index or -1
    light_setting   (n,) 0 off, 1 A, 2 B (the robot's type, I-9a; optional)
    block_xy        (Q, 2) metres        block_type (Q,) 0 = A, 1 = B
    block_state     (Q,) 0 free, 1 carried, 2 placed
    structures      list, one per structure: its grid cells (i, j, type) relative to
                    ``structure_anchors[s]`` (x, y) metres, cell side ``block_size``; without
                    anchors (the world's abstract grid) they are spread along the zone with
                    cells of zone_size/25 (or ``cell_size``); or {"anchor": (x, y), "cells":
                    [...]}; or {"xy": (k, 3) world (x, y, type)} (what a WorldState gives)
    optional        zone_centre (5, 5), zone_size 1, arena 10, block_size 0.01,
                    robot_radius 0.0275, env, epoch, seed, fitness
``world_state_from_msg`` turns a gacc_msgs/WorldState into this form.

The robots (5.5 cm) and blocks (1 cm) are invisible at arena scale, so the left panel draws
them as fixed-size markers and the right panel shows the construction zone to scale.
"""

from __future__ import annotations

import io
from typing import Iterable

import matplotlib

matplotlib.use("Agg")  # files only; never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

from gacc_ros.errors import GaccError  # noqa: E402
from gacc_ros.io.atomic import write_atomic  # noqa: E402

TYPE_COLOURS = ("#e69f00", "#0072b2")  # A orange, B blue (colour-blind safe)
ROBOT_COLOURS = ("#cccccc", "#f5d59a", "#9cc3e0")  # light sensors off, set for A, set for B (lighter)
STRUCTURE_ZOOM = 4  # 1 cm blocks are a pixel wide in a 1.2 m view
DEFAULTS = {"zone_centre": (5.0, 5.0), "zone_size": 1.0, "arena": 10.0, "block_size": 0.01,
            "robot_radius": 0.0275}


def normalise(state: dict) -> dict:
    """Arrays with checked shapes, defaults filled, structures as world (x, y, type) arrays."""
    s = {**DEFAULTS, **state}
    n_rob = len(np.asarray(s.get("robot_xy", np.zeros((0, 2)))).reshape(-1, 2))
    out = dict(s)
    out["robot_xy"] = np.asarray(s.get("robot_xy", np.zeros((0, 2))), float).reshape(-1, 2)
    out["robot_heading"] = np.asarray(s.get("robot_heading", np.zeros(n_rob)), float).reshape(-1)
    out["carrying"] = np.asarray(s.get("carrying", -np.ones(n_rob)), int).reshape(-1)
    out["light_setting"] = np.asarray(s.get("light_setting", np.zeros(n_rob)), int).reshape(-1)
    out["block_xy"] = np.asarray(s.get("block_xy", np.zeros((0, 2))), float).reshape(-1, 2)
    q = len(out["block_xy"])
    out["block_type"] = np.asarray(s.get("block_type", np.zeros(q)), int).reshape(-1)
    out["block_state"] = np.asarray(s.get("block_state", np.zeros(q)), int).reshape(-1)
    if not (len(out["robot_heading"]) == len(out["carrying"]) == len(out["light_setting"]) == n_rob):
        raise GaccError("world state: robot_xy, robot_heading, carrying and light_setting disagree in length")
    if not (len(out["block_type"]) == len(out["block_state"]) == q):
        raise GaccError("world state: block_xy, block_type and block_state disagree in length")
    anchors = s.get("structure_anchors")
    n_st = len(s.get("structures") or [])
    structures, cell_sizes = [], []
    for k, st in enumerate(s.get("structures") or []):
        if isinstance(st, dict) and "xy" in st:  # already world (x, y, type)
            structures.append(np.asarray(st["xy"], float).reshape(-1, 3))
            cell_sizes.append(s["block_size"])
            continue
        # an abstract grid (the world's structures have no anchor): spread them along the
        # zone's middle row, with cells big enough to see
        spread = (s["zone_centre"][0] - s["zone_size"] / 2 + s["zone_size"] * (k + 1) / (n_st + 1),
                  s["zone_centre"][1])
        if isinstance(st, dict):
            anchor, cells = st.get("anchor", spread), st.get("cells", [])
        else:
            anchor, cells = (anchors[k] if anchors is not None else spread), st
        cell = s.get("cell_size") or (s["block_size"] if anchors is not None or isinstance(st, dict)
                                      else s["zone_size"] / 25)
        cells = np.asarray(cells, float)
        cells = cells.reshape(-1, cells.shape[-1] if cells.size else 3)[:, :3]  # grid (i, j, type) from the anchor
        structures.append(np.column_stack([anchor[0] + cells[:, 0] * cell,
                                           anchor[1] + cells[:, 1] * cell, cells[:, 2]]))
        cell_sizes.append(cell)
    out["structures"] = structures
    out["structure_cell"] = cell_sizes
    return out


def world_state_from_msg(msg) -> dict:
    """gacc_msgs/WorldState (rclpy or mcap-decoded) -> the dict form above."""
    robots, blocks = list(msg.robots), list(msg.blocks)
    index = {int(b.block_id): i for i, b in enumerate(blocks)}
    block_xy = np.array([(b.pose.x, b.pose.y) for b in blocks], float).reshape(-1, 2)
    block_type = np.array([int(b.type) - 1 for b in blocks], int)  # TYPE_A=1 -> 0
    block_state = np.array([2 if b.placed else (1 if b.carried_by >= 0 else 0) for b in blocks], int)
    structures = []
    for st in msg.structures:
        ids = [index[int(i)] for i in st.block_ids if int(i) in index]
        xy = np.column_stack([block_xy[ids], block_type[ids]]) if ids else np.zeros((0, 3))
        structures.append({"xy": xy})
    return {
        "step": int(msg.step), "env": str(msg.env), "seed": int(msg.seed), "epoch": int(msg.epoch),
        "fitness": float(msg.fitness),
        "robot_xy": np.array([(r.pose.x, r.pose.y) for r in robots], float).reshape(-1, 2),
        "robot_heading": np.array([r.pose.theta for r in robots], float),
        "carrying": np.array([index.get(int(r.carried_block), -1) if r.carried_block >= 0 else -1
                              for r in robots], int),
        "light_setting": np.array([int(r.light_setting) for r in robots], int),
        "block_xy": block_xy, "block_type": block_type, "block_state": block_state,
        "structures": structures,
    }


def _draw(fig, s: dict, title: str | None = None) -> None:
    fig.clear()
    arena, zc, zs, bs = s["arena"], s["zone_centre"], s["zone_size"], s["block_size"]
    ax_arena, ax_zone = fig.subplots(1, 2)
    free = s["block_state"] == 0
    placed = s["block_state"] == 2
    for ax, scale in ((ax_arena, False), (ax_zone, True)):
        ax.set_aspect("equal")
        ax.add_patch(Rectangle((zc[0] - zs / 2, zc[1] - zs / 2), zs, zs, facecolor="#f0f0f0",
                               edgecolor="k", lw=1.0, ls="--", zorder=0))
        in_structures = scale and len(s["structures"]) > 0  # the zone panel draws them magnified
        for t in (0, 1):
            for mask, edge in ((free, "none"), (placed & ~in_structures, "k")):
                xy = s["block_xy"][mask & (s["block_type"] == t)]
                if scale:
                    for x, y in xy:
                        ax.add_patch(Rectangle((x - bs / 2, y - bs / 2), bs, bs, facecolor=TYPE_COLOURS[t],
                                               edgecolor=edge, lw=0.4, zorder=2))
                elif len(xy):
                    ax.scatter(xy[:, 0], xy[:, 1], s=10, marker="s", c=TYPE_COLOURS[t],
                               edgecolors=edge, linewidths=0.4, zorder=2)
        for k, cells in enumerate(s["structures"] if scale else []):  # too small at arena scale
            c = s["structure_cell"][k] * STRUCTURE_ZOOM
            if len(cells):  # magnified about the structure's first block, so 1 cm blocks show
                cells = cells.copy()
                cells[:, :2] = cells[0, :2] + STRUCTURE_ZOOM * (cells[:, :2] - cells[0, :2])
            for x, y, t in cells:
                ax.add_patch(Rectangle((x - c / 2, y - c / 2), c, c, facecolor=TYPE_COLOURS[int(t)],
                                       edgecolor="k", lw=0.4, zorder=3))
            if len(cells):
                lo = cells[:, :2].min(axis=0) - c
                hi = cells[:, :2].max(axis=0) + c
                ax.add_patch(Rectangle(lo, *(hi - lo), fill=False, edgecolor="#009e73", lw=1.2, zorder=3))
                ax.annotate(f"S{k}", hi, fontsize=7, color="#009e73", zorder=5)
        for i, ((x, y), th) in enumerate(zip(s["robot_xy"], s["robot_heading"])):
            r = s["robot_radius"] if scale else arena * 0.012
            face = ROBOT_COLOURS[s["light_setting"][i]] if 0 <= s["light_setting"][i] < 3 else ROBOT_COLOURS[0]
            ax.add_patch(Circle((x, y), r, facecolor=face, edgecolor="k", lw=0.8, zorder=4))
            ax.plot([x, x + r * np.cos(th)], [y, y + r * np.sin(th)], "k-", lw=0.8, zorder=5)
            b = s["carrying"][i]
            if 0 <= b < len(s["block_type"]):  # carried block drawn at the gripper, in front
                g = r * 1.3
                side = bs if scale else r * 0.8
                ax.add_patch(Rectangle((x + g * np.cos(th) - side / 2, y + g * np.sin(th) - side / 2),
                                       side, side, facecolor=TYPE_COLOURS[s["block_type"][b]],
                                       edgecolor="k", lw=0.5, zorder=5))
        ax.tick_params(labelsize=7)
    ax_arena.set_xlim(0, arena)
    ax_arena.set_ylim(0, arena)
    ax_arena.set_title("arena (markers not to scale)", fontsize=9)
    m = zs * 0.6
    ax_zone.set_xlim(zc[0] - m, zc[0] + m)
    ax_zone.set_ylim(zc[1] - m, zc[1] + m)
    ax_zone.set_title(f"construction zone; structures magnified {STRUCTURE_ZOOM}x about their first block",
                      fontsize=9)
    handles = [Rectangle((0, 0), 1, 1, color=TYPE_COLOURS[0], label="block A"),
               Rectangle((0, 0), 1, 1, color=TYPE_COLOURS[1], label="block B"),
               Circle((0, 0), 1, facecolor=ROBOT_COLOURS[1], edgecolor="k", label="robot, type A"),
               Circle((0, 0), 1, facecolor=ROBOT_COLOURS[2], edgecolor="k", label="robot, type B"),
               Rectangle((0, 0), 1, 1, fill=False, edgecolor="#009e73", label="structure")]
    ax_zone.legend(handles=handles, fontsize=7, loc="upper right")
    parts = [f"step {s.get('step', 0)}"]
    for key in ("env", "epoch", "seed"):
        if s.get(key) not in (None, ""):
            parts.append(f"{key} {s[key]}")
    if s.get("fitness") is not None:
        parts.append(f"fitness {float(s['fitness']):.2f}")
    parts.append(f"placed {int(placed.sum())}/{len(placed)}")
    fig.suptitle(title or "   ".join(parts), fontsize=10)


def _figure():
    return plt.figure(figsize=(10, 5.2), dpi=100)


def render_png(state: dict, path, title: str | None = None) -> None:
    fig = _figure()
    try:
        _draw(fig, normalise(state), title)
        write_atomic(path, lambda fh: fig.savefig(fh, format="png"))  # never half a picture
    finally:
        plt.close(fig)


def render_gif(states: Iterable[dict], path, fps: float = 10.0, dpi: int = 60) -> int:
    """Animate the states (in order) into an animated GIF; returns the frame count."""
    from PIL import Image

    fig = _figure()
    frames = []
    try:
        for state in states:
            _draw(fig, normalise(state))
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=dpi)
            frames.append(Image.open(buf).convert("P", palette=Image.ADAPTIVE))
    finally:
        plt.close(fig)
    if not frames:
        raise GaccError(f"{path}: no world states to animate")
    write_atomic(path, lambda fh: frames[0].save(fh, format="GIF", save_all=True, append_images=frames[1:],
                                                 duration=max(20, int(1000 / fps)), loop=0))
    return len(frames)

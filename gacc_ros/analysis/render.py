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
                    [...]}; or {"xy": (k, 3) world (x, y, type)} (what a WorldState gives);
                    a dict may add "positions": the schema position each block took
                    (task/assembly.py's cells[:, 3]), else they are inferred (`schema_positions`)
    optional        zone_centre (5, 5), zone_size 1, arena 10, block_size 0.01,
                    robot_radius 0.0275, env, epoch, seed, fitness
``world_state_from_msg`` turns a gacc_msgs/WorldState into this form.

The robots (5.5 cm) and blocks (1 cm) are invisible at arena scale, so the left panel draws
them as fixed-size markers and the right panel shows the construction zone to scale.
"""

from __future__ import annotations

import io
from typing import Callable, Sequence

import matplotlib

matplotlib.use("Agg")  # files only; never needs a display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from gacc_ros.errors import GaccError  # noqa: E402
from gacc_ros.io.atomic import write_atomic  # noqa: E402

TYPE_COLOURS = ("#e69f00", "#0072b2")  # A orange, B blue (colour-blind safe)
ROBOT_COLOURS = ("#cccccc", "#f5d59a", "#9cc3e0")  # light sensors off, set for A, set for B (lighter)
SHOWN_SEEDS = 10**6  # a grid's 19-digit run seeds say nothing in a title; they are in the run's files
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
    structures, cell_sizes, positions = [], [], []
    for k, st in enumerate(s.get("structures") or []):
        known = st.get("positions") if isinstance(st, dict) else None
        positions.append(None if known is None else [int(p) for p in known])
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
    out["structure_positions"] = positions
    return out


def world_of(state, b: int, cfg) -> dict:
    """World b of a batch world state (world/state.py) in the dict form above, each structure
    with the schema position each of its blocks took (task/assembly.py's cells[:, 3])."""
    world = state.world(b, cfg)
    for k, st in enumerate(world["structures"]):
        st["positions"] = state.cells[b, k, : state.sizes[b, k], 3].tolist()
    return world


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


def _schema(env) -> tuple[int, list[int]] | None:
    """(structures, schema block types in order) of a known environment, else None."""
    from gacc_ros.task import environments

    try:
        spec = environments.get(str(env).removeprefix("env"))
    except GaccError:
        return None
    return int(spec.structures), [int(t) for t, _ in spec.schema]


def schema_positions(types: Sequence[int], order: Sequence[int]) -> list[int]:
    """The schema position of each block of a structure (types in placement order) built by the
    sequence rule (task/assembly.py, I-3b) where only the types are known (a bag records no
    positions): a structure starts at the first position its first block's type may take and
    grows one position a block. That start is the first position of that type, or position 0
    when substitution let the block take it; of the two, the one its blocks match best."""
    if not types:
        return []
    first = next((k for k, t in enumerate(order) if t == types[0]), 0)
    fits = lambda start: sum(start + c < len(order) and order[start + c] == t for c, t in enumerate(types))  # noqa: E731
    start = first if fits(first) >= fits(0) else 0
    return [start + c for c in range(len(types))]


def _placed_at(s: dict, k: int, types: list[int], order: list[int]) -> list[int] | None:
    """Structure k's blocks' schema positions: given, or inferred under the sequence rule (the
    state's 'assembly_rule', default 1); else None: drawn in placement order."""
    given = s["structure_positions"][k] if k < len(s["structure_positions"]) else None
    if given is not None:
        return given if all(p >= 0 for p in given) else None
    if not order or int(s.get("assembly_rule", 1)) != 1:  # grown at either end, or local pairs: not from types
        return None
    return schema_positions(types, order)


def _draw_arena(ax, s: dict, placed) -> None:
    """The whole arena to scale (axes in metres); robots and blocks as fixed-size markers."""
    arena, zc, zs = s["arena"], s["zone_centre"], s["zone_size"]
    ax.set_aspect("equal")
    ax.add_patch(Rectangle((0, 0), arena, arena, fill=False, edgecolor="k", lw=1.0, zorder=0))
    ax.add_patch(Rectangle((zc[0] - zs / 2, zc[1] - zs / 2), zs, zs, facecolor="#f0f0f0",
                           edgecolor="k", lw=1.0, ls="--", zorder=0))
    free = s["block_state"] == 0
    for t in (0, 1):
        xy = s["block_xy"][free & (s["block_type"] == t)]
        if len(xy):
            ax.scatter(xy[:, 0], xy[:, 1], s=14, marker="s", c=TYPE_COLOURS[t], edgecolors="none", zorder=2)
    _draw_placed(ax, s, placed)
    xy, th = s["robot_xy"], s["robot_heading"]
    light = np.where((s["light_setting"] >= 0) & (s["light_setting"] < 3), s["light_setting"], 0)
    r = arena * 0.012  # drawn radius; the real 2.75 cm would be a pixel
    if len(xy):
        ax.scatter(xy[:, 0], xy[:, 1], s=60, c=[ROBOT_COLOURS[k] for k in light], edgecolors="k",
                   linewidths=0.8, zorder=4)
        tip = xy + r * np.column_stack([np.cos(th), np.sin(th)])
        ax.add_collection(LineCollection(np.stack([xy, tip], axis=1), colors="k", linewidths=0.9, zorder=5))
        carried = [(i, b) for i, b in enumerate(s["carrying"]) if 0 <= b < len(s["block_type"])]
        for t in (0, 1):  # a carried block at its robot's gripper, in front
            held = [i for i, b in carried if s["block_type"][b] == t]
            if held:
                at = xy[held] + 1.6 * r * np.column_stack([np.cos(th[held]), np.sin(th[held])])
                ax.scatter(at[:, 0], at[:, 1], s=16, marker="s", c=TYPE_COLOURS[t], edgecolors="k",
                           linewidths=0.6, zorder=5)
    pad = arena * 0.03  # a robot on the wall stays whole
    ax.set_xlim(-pad, arena + pad)
    ax.set_ylim(-pad, arena + pad)
    ax.set_xlabel("x [m]", fontsize=9)
    ax.set_ylabel("y [m]", fontsize=9)
    ax.set_title(f"arena, {arena:g} m x {arena:g} m (robots and blocks not to scale)", fontsize=10)


def _draw_placed(ax, s: dict, placed) -> None:
    """Placed blocks, one marker per structure at its site with its block count: a structure's
    1 cm blocks at arena scale would all fall on one marker."""
    sites = [(cells[:, :2].mean(axis=0), len(cells)) for cells in s["structures"] if len(cells)]
    if not sites and placed.any():  # no structures given: the placed blocks themselves
        xy = s["block_xy"][placed]
        sites = [(xy.mean(axis=0), int(placed.sum()))]
    for (x, y), count in sites:
        ax.scatter([x], [y], s=40, marker="s", c="#777777", edgecolors="k", linewidths=0.8, zorder=4.5)
        ax.annotate(str(count), (x, y), xytext=(4, 4), textcoords="offset points", fontsize=7, zorder=6,
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})


def _draw_structures(ax, s: dict) -> None:
    """Each structure of the environment as a row of its schema's cells, in schema order: a
    faint cell is a block still needed, a solid one the block placed at that schema position
    (its colour its type, the letter the type the schema asks for there)."""
    known = _schema(s.get("env"))
    built = [[int(t) for t in cells[:, 2]] for cells in s["structures"]]
    n, order = known if known is not None else (len(built), [])
    n = max(n, len(built), 1)
    width = max([len(order)] + [len(b) for b in built] + [1])
    for k in range(n):
        y = n - 1 - k
        types = built[k] if k < len(built) else []
        at = _placed_at(s, k, types, order) if types else []
        cells = dict(zip(at if at is not None else range(len(types)), types))
        width = max([width] + [j + 1 for j in cells])
        for j in range(width):
            want = order[j] if j < len(order) else None
            if j in cells:
                ax.add_patch(Rectangle((j, y + 0.1), 0.9, 0.8, facecolor=TYPE_COLOURS[cells[j]], edgecolor="k", lw=0.8))
            elif want is not None:
                ax.add_patch(Rectangle((j, y + 0.1), 0.9, 0.8, facecolor=TYPE_COLOURS[want], alpha=0.25,
                                       edgecolor="#888888", lw=0.6))
            if want is not None:
                ax.text(j + 0.45, y + 0.5, "AB"[want], ha="center", va="center", fontsize=7,
                        color="k" if j in cells else "#555555")
        done = types
        total = f"/{len(order)}" if order else ""
        ax.text(-0.3, y + 0.5, f"S{k + 1}  {len(done)}{total}", ha="right", va="center", fontsize=9)
    ax.set_xlim(-3.2, width + 0.2)
    ax.set_ylim(-0.2, n + 0.2)
    ax.set_axis_off()
    where = f"environment {s['env']}'s {n} structures" if known is not None else f"{n} structure(s)"
    ax.set_title(f"{where}, in schema order (blocks placed / needed)", fontsize=10)


def _legend(fig) -> None:
    def square(face, edge="none", alpha=1.0, size=7):
        return Line2D([], [], ls="none", marker="s", markersize=size, markerfacecolor=face, markeredgecolor=edge,
                      alpha=alpha)

    def robot(face):
        return Line2D([], [], ls="none", marker="o", markersize=8, markerfacecolor=face, markeredgecolor="k")

    entries = [(square(TYPE_COLOURS[0]), "free block A"), (square(TYPE_COLOURS[1]), "free block B"),
               (square("#777777", "k", size=8), "a structure (its blocks placed)"),
               (square(TYPE_COLOURS[1], "k", size=5), "carried block (at a robot's front)"),
               (robot(ROBOT_COLOURS[0]), "robot, lights off"), (robot(ROBOT_COLOURS[1]), "robot, type A"),
               (robot(ROBOT_COLOURS[2]), "robot, type B"), (Line2D([], [], color="k", lw=1), "robot's heading"),
               (Rectangle((0, 0), 1, 1, facecolor="#f0f0f0", edgecolor="k", ls="--"), "construction zone"),
               (square(TYPE_COLOURS[0], "#888888", alpha=0.3, size=8), "block a structure still needs")]
    fig.legend(*zip(*entries), loc="lower center", ncol=5, fontsize=8, frameon=False)


def _draw(fig, s: dict, title: str | None = None) -> None:
    fig.clear()
    placed = s["block_state"] == 2
    ax_arena = fig.add_axes([0.07, 0.15, 0.36, 0.67])
    ax_zone = fig.add_axes([0.5, 0.15, 0.48, 0.67])
    _draw_arena(ax_arena, s, placed)
    _draw_structures(ax_zone, s)
    ax_arena.tick_params(labelsize=8)
    _legend(fig)
    parts = [f"step {s.get('step', 0)}"]
    for key in ("env", "epoch", "seed"):
        if s.get(key) not in (None, "") and not (key == "seed" and int(s[key]) >= SHOWN_SEEDS):
            parts.append(f"{key} {s[key]}")
    if s.get("fitness") is not None:
        parts.append(f"fitness {float(s['fitness']):.2f}")
    parts.append(f"placed {int(placed.sum())}/{len(placed)}")
    line = "   ".join(parts)
    fig.suptitle(f"{title}\n{line}" if title else line, fontsize=11)


def _figure():
    return plt.figure(figsize=(10, 6), dpi=100)


def render_png(state: dict, path, title: str | None = None) -> None:
    fig = _figure()
    try:
        _draw(fig, normalise(state), title)
        write_atomic(path, lambda fh: fig.savefig(fh, format="png"))  # never half a picture
    finally:
        plt.close(fig)


def render_gif(states: Sequence[dict], path, fps: float = 10.0, dpi: int = 100, title: str | None = None,
               on_frame: Callable[[int, int], None] | None = None) -> int:
    """Animate the states (in order) into an animated GIF, 1000 px wide at the default dpi;
    on_frame(done, total) after each frame; returns the frame count."""
    from PIL import Image

    fig = _figure()
    frames = []
    try:
        for state in states:
            _draw(fig, normalise(state), title)
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=dpi)
            frames.append(Image.open(buf).convert("P", palette=Image.ADAPTIVE))
            if on_frame is not None:
                on_frame(len(frames), len(states))
    finally:
        plt.close(fig)
    if not frames:
        raise GaccError(f"{path}: no world states to animate")
    write_atomic(path, lambda fh: frames[0].save(fh, format="GIF", save_all=True, append_images=frames[1:],
                                                 duration=max(20, int(1000 / fps)), loop=0))
    return len(frames)

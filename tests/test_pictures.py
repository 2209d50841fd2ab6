"""The pictures show the truth: each drawing's structure panel puts every placed block at the
schema position it took (task/assembly.py's cells[:, 3]), so that its colour (its type) and
its letter (the type the schema asks for there) agree; one structure of each drawing (a world
state, as `simulate --png` draws it; a bag's WorldState, as `render` and the demo draw it) is
checked against its schema positions."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_hex

from gacc_ros import params as P
from gacc_ros.analysis import render
from gacc_ros.core import layout
from gacc_ros.task import environments
from gacc_ros.task.assembly import Structures

pytestmark = [pytest.mark.fast]

SAMPLE = Path(__file__).resolve().parents[1] / "bags" / "sample"


def _drawn(state: dict) -> list[dict[int, str]]:
    """Per structure row (top first): schema position -> the colour of the solid cell drawn there."""
    fig = plt.figure()
    try:
        render._draw(fig, render.normalise(state))
        zone = fig.axes[1]
        rows: dict[int, dict[int, str]] = {}
        for p in zone.patches:
            if p.get_alpha() is None:  # solid: a placed block (faint cells are still needed)
                rows.setdefault(int(round(p.get_y() - 0.1)), {})[int(round(p.get_x()))] = to_hex(p.get_facecolor())
        return [rows.get(y, {}) for y in sorted(rows, reverse=True)]
    finally:
        plt.close(fig)


def _colours(types) -> list[str]:
    return [render.TYPE_COLOURS[int(t)] for t in types]


def test_a_structure_started_at_a_later_position_is_inferred_there():
    env = environments.get("4")
    order = [int(t) for t, _ in env.schema]  # B A A B ...
    held = Structures(env.rule, 4, len(order), counts=(20, 20))
    placed = [0, 0, 1, 0]  # an A first: the first A position, 1
    for t in placed:
        held.place(t)
    assert held.positions(0) == [1, 2, 3, 4]
    assert render.schema_positions(placed, order) == held.positions(0)


def test_a_world_states_structures_are_drawn_at_their_schema_positions():
    """simulate --png's drawing: the batch world's final state, positions from the world."""
    from gacc_ros.evaluation import make_evaluator

    params = P.load(epochs=1, iterations=1000)
    ev = make_evaluator("4", 20, params, kind="batch")
    final = {}
    ev.evaluate(np.zeros((1, 20, 4, 24)), np.array([0]), kinds=layout.CONTROLLER_KINDS["heuristic"],
                on_epoch=lambda e, start, rec: final.update(state=rec.final))
    world = render.world_of(final["state"], 0, ev.cfg)
    starts = [st["positions"][0] for st in world["structures"]]
    assert max(starts) > 0, starts  # seed 0: a structure that starts at a later position, the case to check
    rows = _drawn({**world, "env": "4"})
    for st, row in zip(world["structures"], rows):
        want = dict(zip(st["positions"], _colours(st["xy"][:, 2])))
        assert row == want


def test_a_bags_structures_are_drawn_at_their_schema_positions():
    """render's and the demo's drawing: a recorded WorldState (types only, positions inferred)."""
    from gacc_ros.interface.topics import STATE
    from gacc_ros.io.bag_reader import read_messages

    last = {}
    for _, _, _, msg in read_messages(SAMPLE, topics=[STATE]):
        last[int(msg.seed)] = msg
    state = render.world_state_from_msg(list(last.values())[-1])  # its one structure: a lone A block
    types = [int(t) for t in state["structures"][0]["xy"][:, 2]]
    assert types == [0]
    assert _drawn(state)[0] == {1: render.TYPE_COLOURS[0]}  # at the schema's first A, not at its first cell (a B)


def test_titles_carry_no_long_seeds_and_no_command_hints():
    from gacc_ros.cli.render import describe, pick_lifetime, world_topic

    topic = world_topic(SAMPLE, None)
    states, index, count = pick_lifetime(SAMPLE, topic, None)
    title = describe(SAMPLE, states, index, count, False)
    assert "--" not in title, title
    seed = int(states[-1]["seed"])
    assert seed >= render.SHOWN_SEEDS  # the sample's seeds are a grid's 19-digit ones
    fig = plt.figure()
    try:
        render._draw(fig, render.normalise(states[-1]), title)
        assert str(seed) not in fig._suptitle.get_text() and "epoch 0" in fig._suptitle.get_text()
    finally:
        plt.close(fig)


def test_a_bag_of_another_assembly_rule_is_drawn_in_placement_order():
    from gacc_ros.cli.render import assembly_rule
    from gacc_ros.interface.topics import STATE
    from gacc_ros.io.bag_reader import read_messages

    assert assembly_rule(SAMPLE) == 1  # the sample records its settings: the sequence rule
    msg = list(read_messages(SAMPLE, topics=[STATE]))[-1][3]
    state = {**render.world_state_from_msg(msg), "assembly_rule": 0}  # local pairs: positions are not types'
    assert _drawn(state)[0] == {0: render.TYPE_COLOURS[0]}

"""`gacc replay --verify`: re-simulate every lifetime recorded in a bag and compare.

Bags from both paths carry the same topics (gacc_ros.interface.topics): the run
settings (/gacc/run: params, world), each lifetime's team (/evolution/team, one
ControllerWeights per robot, robot 0 first), its trajectory (/world/state) and its result
(/evolution/lifetime: seed, generation, team_index). `gacc evolve` records one showcase
lifetime per selected generation (its team_index 0); the graph's evolution_manager records
every lifetime it evaluates (team_index counts the generation's lifetimes in order).

The bag is read in order and cut into *segments*: a segment starts at a team's robot-0
weights and holds that team and the world states that follow it. The k-th segment of
generation g is the lifetime (g, team_index k). We run the same team from the same seed in
the world named in the settings (`batch`, or `pymunk` for the graph) and require every
recorded pose, action and the fitness to match exactly.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from gacc_ros import params as P
from gacc_ros.errors import BagError
from gacc_ros.evaluation import make_evaluator
from gacc_ros.interface.topics import LIFETIME, RUN, STATE, TEAM
from gacc_ros.io.bag_reader import read_messages


@dataclass
class Segment:
    generation: int
    team: dict = field(default_factory=dict)  # robot_id -> (H, 24)
    states: list = field(default_factory=list)


def _load(path, allow_truncated: bool = False):
    run, lifetimes = None, []
    segments: dict[tuple[int, int], Segment] = {}
    per_generation: dict[int, int] = {}
    current: Segment | None = None
    for topic, _, _, msg in read_messages(path, allow_truncated=allow_truncated):
        if topic == RUN:
            run = json.loads(msg.data)
        elif topic == TEAM:
            if msg.robot_id == 0 or current is None or current.generation != msg.generation:
                k = per_generation.get(msg.generation, 0)
                per_generation[msg.generation] = k + 1
                current = segments[(msg.generation, k)] = Segment(msg.generation)
            current.team[msg.robot_id] = np.asarray(msg.data, dtype=np.float64).reshape(msg.shape)
        elif topic == LIFETIME:
            lifetimes.append(msg)
        elif topic == STATE and current is not None:
            current.states.append(msg)
    if run is None:
        raise BagError(f"{path}: no /gacc/run settings; not a gacc_ros evolution bag")
    return run, segments, lifetimes


def _compare(life, seg: Segment, recs) -> str | None:
    """None when the segment's recorded states are the re-simulation's, else why not."""
    where = f"generation {life.generation}"
    if len(seg.states) > sum(rec.pose.shape[1] for _, rec in recs):
        return f"{where}: {len(seg.states)} world states recorded, more than the re-simulation's steps"
    by_epoch = dict(recs)
    if seg.states:  # a trajectory was recorded: each epoch's last step must be in it
        ends = {(m.epoch, m.step) for m in seg.states}
        for e, rec in recs:
            if (e, rec.pose.shape[1] - 1) not in ends:
                return f"{where}: epoch {e} has no recorded final world state"
    for msg in seg.states:
        rec = by_epoch.get(msg.epoch)
        if rec is None or msg.step >= rec.pose.shape[1] or msg.seed != life.seed:
            return f"{where}: a world state (epoch {msg.epoch}, step {msg.step}) the re-simulation never reaches"
        e, t = msg.epoch, msg.step
        pose = np.array([[r.pose.x, r.pose.y, r.pose.theta] for r in msg.robots])
        if not np.array_equal(pose, rec.pose[0, t]):
            bad = int(np.argmax(np.abs(pose - rec.pose[0, t]).max(axis=1))) if pose.shape == rec.pose[0, t].shape else -1
            return f"{where}, epoch {e}, step {t}: robot {bad} pose differs from the re-simulation"
        if t > 0 and not np.array_equal([r.last_action for r in msg.robots], rec.actions[0, t - 1]):
            return f"{where}, epoch {e}, step {t}: actions differ"
    return None


def verify_bag(path, allow_truncated: bool = False, progress=None) -> tuple[bool, str]:
    """(ok, message): whether every recorded lifetime re-simulates to the same trajectory
    (allow_truncated: of a killed recorder's bag, those in its complete chunks). progress(line),
    where given, hears each lifetime as it is re-simulated (once the bag is read and checked: a
    bad bag stays one line)."""
    say = progress or (lambda line: None)
    run, segments, lifetimes = _load(path, allow_truncated)
    if not lifetimes:
        return False, f"{path}: no recorded lifetimes to verify"
    params = P.recorded(run["lifetime_params"], f"{path}: recorded parameters")
    world = str(run.get("world", "batch"))
    checked = 0
    for k, life in enumerate(lifetimes, 1):
        say(f"re-simulating recorded lifetime {k}/{len(lifetimes)} (generation {life.generation}, "
            f"{life.robots} robots) ...")
        seg = segments.get((life.generation, life.team_index))
        parts = seg.team if seg is not None else {}
        if len(parts) != life.robots:
            return False, f"generation {life.generation}: the bag holds {len(parts)} of {life.robots} genotypes"
        faults = list(getattr(life, "faults", ()))  # older bags have no faults field
        if any(faults):
            return False, (f"generation {life.generation}, lifetime {life.team_index}: robots missed "
                           f"{sum(faults)} command(s), so it cannot re-simulate")
        team = np.stack([parts[i] for i in range(life.robots)])
        recs = []
        result = make_evaluator(life.env, life.robots, params, kind=world).evaluate(
            team[None], np.array([life.seed]), on_epoch=lambda e, s, rec: recs.append((e, rec)))
        why = _compare(life, seg, recs)
        if why is not None:
            return False, why
        if float(result.fitness[0]) != life.fitness:
            return False, f"generation {life.generation}: fitness {life.fitness} recorded, {result.fitness[0]} simulated"
        checked += 1
    return True, f"{checked} recorded lifetime(s) re-simulate exactly ({path})"

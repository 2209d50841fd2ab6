"""`gacc replay --verify`: re-simulate every lifetime recorded in a bag and compare (issue 7).

A bag from gacc_ros.recording.recorder holds the run settings (/gacc/run), each recorded lifetime's
team (/evolution/team, by generation) and result (/evolution/lifetime: seed, generation), and
its trajectory (/world/state, /robot_<i>/motor_cmd). We run the same team from the same seed
in the world named in the settings and require every pose, action and output to match exactly.
"""

from __future__ import annotations

import json
from collections import defaultdict

import numpy as np

from gacc_ros import params as P

from gacc_ros.errors import BagError
from gacc_ros.evaluation import BatchEvaluator
from gacc_ros.io.bag_reader import read_messages
from gacc_ros.interface.topics import LIFETIME, RUN, STATE, TEAM


def _load(path, allow_truncated: bool = False):
    run, teams, lifetimes = None, defaultdict(dict), []
    states = defaultdict(list)  # seed -> WorldState messages in order
    for topic, _, _, msg in read_messages(path, allow_truncated=allow_truncated):
        if topic == RUN:
            run = json.loads(msg.data)
        elif topic == TEAM:
            teams[msg.generation][msg.robot_id] = np.asarray(msg.data, dtype=np.float64).reshape(msg.shape)
        elif topic == LIFETIME:
            lifetimes.append(msg)
        elif topic == STATE:
            states[msg.seed].append(msg)
    if run is None:
        raise BagError(f"{path}: no /gacc/run settings; not a gacc_ros evolution bag")
    return run, teams, lifetimes, states


def verify_bag(path, allow_truncated: bool = False) -> tuple[bool, str]:
    """(ok, message): whether every recorded lifetime re-simulates to the same trajectory
    (allow_truncated: of a killed recorder's bag, those in its complete chunks)."""
    run, teams, lifetimes, states = _load(path, allow_truncated)
    if not lifetimes:
        return False, f"{path}: no recorded lifetimes to verify"
    params = P.recorded(run["lifetime_params"], f"{path}: recorded parameters")
    checked = 0
    for life in lifetimes:
        team_parts = teams.get(life.generation, {})
        if len(team_parts) != life.robots:
            return False, f"generation {life.generation}: the bag holds {len(team_parts)} of {life.robots} genotypes"
        team = np.stack([team_parts[i] for i in range(life.robots)])
        ev = BatchEvaluator(life.env, life.robots, params)
        recs = []
        result = ev.evaluate(team[None], np.array([life.seed]), on_epoch=lambda e, s, rec: recs.append((e, rec)))
        recorded = states.get(life.seed, [])
        expected = sum(rec.pose.shape[1] for _, rec in recs)
        if len(recorded) != expected:
            return False, f"generation {life.generation}: {len(recorded)} world states recorded, {expected} simulated"
        k = 0
        for e, rec in recs:
            for t in range(rec.pose.shape[1]):
                msg = recorded[k]
                k += 1
                pose = np.array([[r.pose.x, r.pose.y, r.pose.theta] for r in msg.robots])
                if msg.epoch != e or msg.step != t or not np.array_equal(pose, rec.pose[0, t]):
                    bad = int(np.argmax(np.abs(pose - rec.pose[0, t]).max(axis=1))) if pose.shape == rec.pose[0, t].shape else -1
                    return False, (f"generation {life.generation}, epoch {e}, step {t}: robot {bad} pose differs "
                                   f"from the re-simulation")
                if t > 0:
                    actions = np.array([r.last_action for r in msg.robots])
                    if not np.array_equal(actions, rec.actions[0, t - 1]):
                        return False, f"generation {life.generation}, epoch {e}, step {t}: actions differ"
        if float(result.fitness[0]) != life.fitness:
            return False, f"generation {life.generation}: fitness {life.fitness} recorded, {result.fitness[0]} simulated"
        checked += 1
    return True, f"{checked} recorded lifetime(s) re-simulate exactly ({path})"

"""The reference strategies (control/policies.py KIND_DROPPER, KIND_FETCHER, KIND_WAITER), the
wanted-type flags they read (world/actuators.wanted_types) and `gacc study --reference-only`."""

import csv

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.analysis.studies import world_study as ws
from gacc_ros.cli import main
from gacc_ros.core import layout as F
from gacc_ros.task import assembly
from gacc_ros.task import environments
from gacc_ros.world import actuators
from gacc_ros.world.state import Assembly, Tally
from gacc_ros.world.step import after_contacts, before_contacts, scratch_shape
from worlds import Bench

pytestmark = [pytest.mark.fast]

CENTRE = 5.0  # the zone is [4.5, 5.5] in both axes with the default arena


def _iterate(bench, kind, weights=None):
    """One iteration of the bench world with every robot of controller `kind` (no contacts:
    the robots are far apart); networks get weights (n, 4, 24), default zeros."""
    s, cfg = bench.s, bench.cfg
    n, Q = s.rf.shape[1], s.bf.shape[1]
    s.ri[0, :, F.KIND] = kind
    si = np.zeros(scratch_shape(cfg, n, Q), dtype=np.int64)
    sf, outputs, actions = np.zeros((n, 16)), np.zeros((n, 4)), np.zeros(n, dtype=np.int64)
    weights = np.zeros((n, 4, 24)) if weights is None else weights
    before_contacts(s.rf[0], s.ri[0], s.bf[0], s.bi[0], s.btype, cfg, weights, s.keys[0], bench.t, si,
                    sf, outputs, actions, Tally(bench.behaviour, bench.switches, bench.stats),
                    s.assembly(bench.env.rule, 0))
    after_contacts(s.rf[0], s.ri[0], s.bf[0], s.bi[0], s.btype, cfg, s.assembly(bench.env.rule, 0), bench.stats)
    bench.t += 1
    return actions.copy()


def _start_structure(bench):
    """Environment 1's one structure (schema A B B ... B A) started with its A: the next block
    must be B, and no new structure may start. remaining: the bench's own blocks."""
    s = bench.s
    counts = s.remaining[0].copy()
    assert assembly.try_place(s.cells[0], s.sizes[0], s.n_structures[0], bench.env.rule, 0, np.array([1, 1]), True,
                              assembly.SEQUENCE) == 0
    s.remaining[0] = counts


def _wanted(bench):
    s = bench.s
    out = np.zeros(2, dtype=np.int64)
    actuators.wanted_types(s.assembly(bench.env.rule, 0), bench.cfg, out)
    return out.tolist()


def _refused_carrier():
    """A robot in the zone carrying an A block (block 0) that the structure refuses; a B block
    (block 1) far outside keeps B wanted and substitution off."""
    bench = Bench([(CENTRE + 0.1, CENTRE + 0.1)], [(CENTRE + 0.1, CENTRE + 0.1), (1.0, 1.0)], [0, 1])
    _start_structure(bench)
    bench.s.ri[0, 0, F.CARRY] = 0
    bench.s.bi[0, 0, F.BSTATE] = F.CARRIED
    bench.rf[0, F.WANDER] = np.pi / 4  # the heading it wanders on after a drop
    return bench


@pytest.mark.parametrize("type_choice", [1, 0])
def test_a_refused_carrier_in_the_zone_drops_under_the_dropper_and_holds_under_the_heuristic(type_choice):
    held = _refused_carrier()
    held.cfg[F.C_TYPE_CHOICE] = type_choice
    dropped = _refused_carrier()
    dropped.cfg[F.C_TYPE_CHOICE] = type_choice
    assert _wanted(held) == [0, 1]
    for _ in range(3):
        _iterate(held, F.KIND_HEURISTIC)
    assert held.ri[0, F.CARRY] == 0 and held.stats[F.ST_DROPS] == 0
    assert held.stats[F.ST_ATTEMPTS] == 3 and held.stats[F.ST_PLACED] == 0  # refused three times
    assert _iterate(dropped, F.KIND_DROPPER)[0] == 2  # the gripper action, at once
    assert dropped.ri[0, F.CARRY] == -1 and dropped.stats[F.ST_DROPS] == 1
    assert dropped.s.bi[0, 0, F.BSTATE] == F.FREE
    np.testing.assert_allclose(dropped.s.bf[0, 0], (CENTRE + 0.1, CENTRE + 0.1))  # where it stood
    for _ in range(40):  # then it wanders on out of the zone without re-gripping the block
        _iterate(dropped, F.KIND_DROPPER)
    x, y = dropped.rf[0, F.X], dropped.rf[0, F.Y]
    assert dropped.ri[0, F.CARRY] == -1 and dropped.stats[F.ST_DROPS] == 1
    assert not (4.5 <= x <= 5.5 and 4.5 <= y <= 5.5) and x > CENTRE and y > CENTRE


def test_the_drop_reflex_drops_a_refused_block_and_is_the_network_everywhere_else():
    """KIND_NETWORK_DROPPER: the probe of scripts/measure_tiled_teams.py."""
    held, dropped = _refused_carrier(), _refused_carrier()
    for _ in range(3):
        assert _iterate(held, F.KIND_NETWORK)[0] == 0  # zero weights: outputs tie, the first (move) wins
    assert held.ri[0, F.CARRY] == 0 and held.stats[F.ST_ATTEMPTS] == 3 and held.stats[F.ST_DROPS] == 0
    assert _iterate(dropped, F.KIND_NETWORK_DROPPER)[0] == 2
    assert dropped.ri[0, F.CARRY] == -1 and dropped.stats[F.ST_DROPS] == 1
    gripping = np.zeros((1, 4, 24))
    gripping[0, :, 22] = 2.0  # every hidden neuron drives MO-2: the network always grips
    for _ in range(5):  # in the zone with nothing in hand the reflex keeps the gripper shut ...
        assert _iterate(dropped, F.KIND_NETWORK_DROPPER, gripping)[0] in (0, 1)
    assert dropped.ri[0, F.CARRY] == -1
    _iterate(dropped, F.KIND_NETWORK, gripping)  # ... where the network alone takes the block back
    assert dropped.ri[0, F.CARRY] == 0
    weights = np.random.default_rng(3).uniform(-1, 1, (1, 4, 24))
    for carrying in (False, True):  # outside the zone, with and without a block: the network's steps
        a = Bench([(1.5, 1.5)], [(1.5, 1.5), (8.0, 8.0)], [0, 1])
        b = Bench([(1.5, 1.5)], [(1.5, 1.5), (8.0, 8.0)], [0, 1])
        for bench in (a, b) if carrying else ():
            bench.s.ri[0, 0, F.CARRY] = 0
            bench.s.bi[0, 0, F.BSTATE] = F.CARRIED
        for _ in range(20):
            assert _iterate(a, F.KIND_NETWORK, weights)[0] == _iterate(b, F.KIND_NETWORK_DROPPER, weights)[0]
        np.testing.assert_array_equal(a.s.rf, b.s.rf)
        others = [c for c in range(F.RI) if c != F.KIND]
        np.testing.assert_array_equal(a.s.ri[..., others], b.s.ri[..., others])
        assert a.stats[F.ST_DROPS] == b.stats[F.ST_DROPS]


def _zone_blocks(types):
    """A free robot just right of the zone's centre, a block to its left (0.17 m) and one to its
    upper right (0.3 m), both in the zone, off the robot's way out (+x), and a B block far
    outside (so that A may not substitute for B); the structure wants B."""
    bench = Bench([(CENTRE + 0.02, CENTRE)], [(CENTRE - 0.15, CENTRE), (CENTRE + 0.25, CENTRE + 0.2), (1.0, 1.0)],
                  list(types) + [1])
    _start_structure(bench)
    bench.rf[0, F.WANDER] = 0.0  # +x, when it wanders
    return bench


@pytest.mark.parametrize("kind", [F.KIND_FETCHER, F.KIND_WAITER, F.KIND_NETWORK_FETCHER])
def test_a_zone_fetcher_grips_and_places_a_wanted_block_and_ignores_an_unwanted_one(kind):
    bench = _zone_blocks([0, 1])
    assert _wanted(bench) == [0, 1]
    for _ in range(30):
        _iterate(bench, kind)
        if bench.stats[F.ST_PLACED]:
            break
    assert bench.stats[F.ST_PLACED] == 1 and bench.s.bi[0, 1, F.BSTATE] == F.PLACED  # the B block, placed
    assert bench.s.bi[0, 0, F.BSTATE] == F.FREE and bench.stats[F.ST_GRIPS_A] == 0  # the A block left alone
    assert bench.s.sizes[0, 0] == 2


def test_a_fetcher_with_only_unwanted_blocks_in_the_zone_leaves_and_a_waiter_stays():
    for kind, stays in ((F.KIND_FETCHER, False), (F.KIND_WAITER, True)):
        bench = _zone_blocks([0, 0])  # two A blocks: neither may be placed
        assert _wanted(bench) == [0, 1]
        for _ in range(40):
            _iterate(bench, kind)
        x, y = bench.rf[0, F.X], bench.rf[0, F.Y]
        assert bench.stats[F.ST_GRIPS_A] == 0 and bench.stats[F.ST_PLACED] == 0
        assert (4.5 <= x <= 5.5 and 4.5 <= y <= 5.5) == stays
    assert bench.behaviour[0, actuators.B_IDLE] == 40  # the waiter idled throughout


def test_a_dropper_ignores_free_blocks_inside_the_zone():
    bench = _zone_blocks([0, 1])
    for _ in range(40):
        _iterate(bench, F.KIND_DROPPER)
    assert bench.stats[F.ST_GRIPS_A] + bench.stats[F.ST_GRIPS_B] == 0 and bench.stats[F.ST_PLACED] == 0


def test_wanted_flags_by_hand_for_environment_1():
    bench = Bench([(1.0, 1.0)], [(1.0, 2.0)] * 10, [0, 1, 1, 1, 1, 1, 1, 1, 1, 0])
    assert _wanted(bench) == [1, 1]  # no structure yet: A starts at position 0, B at position 1
    s, rule = bench.s, bench.env.rule
    for block_type, wanted_after in ((0, [0, 1]), (1, [0, 1])) + ((1, [0, 1]),) * 6 + ((1, [1, 0]),):
        assert assembly.try_place(s.cells[0], s.sizes[0], s.n_structures[0], rule, block_type, s.remaining[0], True,
                                  assembly.SEQUENCE) == 0
        s.remaining[0, block_type] -= 1
        assert _wanted(bench) == wanted_after
    s.remaining[0] = [0, 3]  # no A left anywhere: a B may take the last A's position (substitution)
    assert _wanted(bench) == [1, 1]


@pytest.mark.parametrize("mode", [assembly.LOCAL, assembly.SEQUENCE, assembly.EITHER_END])
@pytest.mark.parametrize("env", ["4", "9", "10"])
def test_wanted_flags_agree_with_the_assembly_rule_on_random_placements(mode, env):
    e = environments.get(env)
    rng = np.random.default_rng(int(env) * 3 + mode)
    cfg = F.make_cfg(P.defaults())
    cfg[F.C_RULE] = mode
    for _ in range(3):
        st = assembly.Structures(e.rule, e.structures, e.structure_size, (e.blocks_a, e.blocks_b), True, mode)
        for _ in range(e.blocks):
            wanted = np.zeros(2, dtype=np.int64)
            before = (st.cells.copy(), st.sizes.copy(), st.n.copy())
            actuators.wanted_types(Assembly(st.cells, st.sizes, st.n, st.remaining, st.rule), cfg, wanted)
            for a, b in zip(before, (st.cells, st.sizes, st.n)):  # the structures are left as they were
                np.testing.assert_array_equal(a, b)
            for T in (0, 1):
                trial = assembly.Structures(e.rule, e.structures, e.structure_size, st.remaining.copy(), True, mode)
                trial.cells[:], trial.sizes[:], trial.n[:] = st.cells, st.sizes, st.n
                placed = trial.remaining[T] > 0 and trial.place(T) >= 0
                assert bool(wanted[T]) == placed or trial.remaining[T] == 0
            types = [T for T in (0, 1) if st.remaining[T] > 0]
            st.place(int(rng.choice(types)))


def test_h2_teams_mix_waiters_and_droppers():
    kinds = ws.reference_kinds("H2 waiters", 20)
    assert (kinds == F.KIND_WAITER).sum() == 2 and (kinds == F.KIND_DROPPER).sum() == 18
    assert (ws.reference_kinds("H2 waiters", 50) == F.KIND_WAITER).sum() == 5
    assert (ws.reference_kinds("H2 waiters", 3) == F.KIND_WAITER).sum() == 1
    assert set(ws.reference_kinds("H3 fetcher", 4).tolist()) == {F.KIND_FETCHER}


def test_study_reference_only_writes_the_four_strategies_per_environment_and_team(tmp_path, capsys):
    args = ["study", "--out", str(tmp_path), "--reference-only", "--reference-envs", "9", "--reference-teams", "6",
            "8", "--reference-lifetimes", "2", "--reference-epochs", "1", "--reference-iterations", "300"]
    assert main(args) == 0
    rows = list(csv.DictReader((tmp_path / "reference.csv").open()))
    assert [(r["env"], r["team"]) for r in rows] == [("9", "6")] * 4 + [("9", "8")] * 4
    assert [r["strategy"] for r in rows[:4]] == list(ws.REFERENCE)
    assert all(r["capacity"] == "90" for r in rows) and rows[3]["waiters"] == "1"
    assert float(rows[0]["drops"]) == 0.0  # the heuristic never drops
    md = (tmp_path / "reference.md").read_text()
    assert "H3 fetcher" in md and md.count("\n| 9 |") == 8
    assert not (tmp_path / "world_study.md").exists()


def test_study_reference_drop_reading_is_the_one_the_strategies_run_under(tmp_path):
    """A grid under the open drop (I-9b) sets its references beside it under that reading."""
    base = ["study", "--reference-only", "--reference-envs", "9", "--reference-teams", "20", "--reference-lifetimes",
            "1", "--reference-epochs", "1", "--reference-iterations", "1000"]
    tables = {}
    for reading in ("0", "1"):
        out = tmp_path / reading
        assert main(base + ["--out", str(out), "--reference-drop-reading", reading]) == 0
        assert f"drop reading {reading})" in (out / "reference.md").read_text()
        tables[reading] = list(csv.DictReader((out / "reference.csv").open()))
    assert tables["0"][0] == tables["1"][0]  # the heuristic never drops: no reading of a drop reaches it
    assert [r["drops"] for r in tables["0"][1:]] != [r["drops"] for r in tables["1"][1:]]


@pytest.mark.parametrize("argv,needle", [
    (["--reference-envs", "shape-1"], "--reference-envs"),
    (["--reference-envs", "11"], "--reference-envs"),
    (["--reference-teams", "0"], "--reference-teams"),
    (["--reference-lifetimes", "0"], "--reference-lifetimes"),
    (["--waiters", "0"], "--waiters"),
    (["--reference-drop-reading", "2"], "--reference-drop-reading"),
])
def test_bad_reference_options_are_refused_in_one_line(tmp_path, capsys, argv, needle):
    assert main(["study", "--out", str(tmp_path), "--reference-only"] + argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0] and "Traceback" not in err[0]

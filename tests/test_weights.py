"""Weights files (gacc_ros.io.weights): round trip, header, robot selection, every rejection."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest

from gacc_ros.evolution.rundir import BEST_TEAM
from gacc_ros import __version__
from gacc_ros.errors import WeightsError
from gacc_ros.io import weights as wio

pytestmark = [pytest.mark.fast]

META = {"method": "cone", "env": 3, "generation": 42, "seed": 7, "fitness": 2.25}


def team(n=3, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (n, 4, 24))


def test_team_round_trip_is_exact_and_records_header(tmp_path):
    w = team()
    path = wio.save_team(tmp_path / BEST_TEAM, w, META)
    got, meta = wio.load(path)
    assert got.shape == (3, 4, 24) and np.array_equal(got, w)  # bit-exact, not just close
    assert meta["team_size"] == 3 and meta["kind"] == "team"
    assert meta["format_version"] == wio.FORMAT_VERSION and meta["gacc_ros_version"] == __version__
    assert meta["network"] == {"inputs": 16, "recurrent": 4, "hidden": 4, "outputs": 4, "genes_per_neuron": 24}
    assert {k: meta[k] for k in META} == META
    doc = json.loads(path.read_text())  # plain JSON a person can read
    assert doc["format"] == "gacc_ros.weights" and len(doc["weights"]) == 3


def test_robot_selection_and_controller_file(tmp_path):
    w = team()
    path = wio.save_team(tmp_path / "t.json", w, META)
    one, meta = wio.load(path, robot=2)
    assert one.shape == (4, 24) and np.array_equal(one, w[2]) and meta["robot"] == 2
    with pytest.raises(WeightsError, match=r"t\.json: team has 3 robots; robot 3 does not exist"):
        wio.load(path, robot=3)
    cpath = wio.save_controller(tmp_path / "c.json", w[1], dict(META, robot=1))
    c, cmeta = wio.load(cpath)
    assert c.shape == (4, 24) and np.array_equal(c, w[1]) and cmeta["kind"] == "controller"
    assert np.array_equal(wio.load(cpath, robot=0)[0], w[1])
    with pytest.raises(WeightsError, match="holds one controller; robot 1 does not exist"):
        wio.load(cpath, robot=1)


def test_atomic_write_leaves_no_temp_and_keeps_old_file_on_failure(tmp_path):
    path = wio.save_team(tmp_path / "t.json", team(seed=1), META)
    before = path.read_bytes()
    bad = team(seed=2)
    bad[0, 0, 0] = np.nan
    with pytest.raises(WeightsError, match="weights: weights contain NaN"):
        wio.save_team(path, bad, META)
    with pytest.raises(WeightsError, match="meta: missing field 'meta.seed'"):
        wio.save_team(path, team(), {k: v for k, v in META.items() if k != "seed"})
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.json"]


def _edit(tmp_path, fn, name="bad.json"):
    """A valid team file, then one change made by fn(doc)."""
    path = wio.save_team(tmp_path / name, team(), META)
    doc = json.loads(path.read_text())
    fn(doc)
    path.write_text(json.dumps(doc))  # json writes NaN as the token NaN, as a careless tool would
    return path


def _set(doc, value):
    doc["weights"][0][1][2] = value


CASES = {
    "wrong shape": (lambda d: [n.pop() for r in d["weights"] for n in r], "weights have shape (3, 4, 23), expected (n, 4, 24)"),
    "ragged": (lambda d: d["weights"][0][0].pop(), "weights are not a rectangular array of numbers"),
    "NaN": (lambda d: _set(d, float("nan")), "weights contain NaN or infinite values"),
    "inf": (lambda d: _set(d, float("inf")), "weights contain NaN or infinite values"),
    "out of range": (lambda d: _set(d, 1.5), "weight 1.5 is outside the gene range [-1, 1]"),
    "missing meta field": (lambda d: d["meta"].pop("fitness"), "missing field 'meta.fitness'"),
    "missing weights": (lambda d: d.pop("weights"), "missing field 'weights'"),
    "wrong version": (lambda d: d.update(format_version=2), f"unsupported format version 2 (this gacc_ros {__version__} reads 1)"),
    "not a weights file": (lambda d: d.pop("format"), 'not a gacc_ros weights file (no "format": "gacc_ros.weights")'),
    "wrong network": (lambda d: d["network"].update(hidden=5), "is not the supported"),
    "team size mismatch": (lambda d: d["meta"].update(team_size=4), "'meta.team_size' is 4 but the file holds 3 robots"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_bad_file_is_rejected_with_one_line_naming_it(tmp_path, case):
    fn, message = CASES[case]
    path = _edit(tmp_path, fn)
    with pytest.raises(WeightsError) as err:
        wio.load(path)
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"{path}: ") and message in text


@pytest.mark.parametrize("kind", ["npz", "pickle", "garbage", "missing", "directory"])
def test_non_json_inputs_are_refused_never_unpickled(tmp_path, kind):
    path = tmp_path / "w.bin"
    if kind == "npz":
        with open(path, "wb") as fh:  # a file handle: np.savez would append .npz to a name
            np.savez(fh, weights=team())
        want = "not a gacc_ros weights file (binary numpy/pickle data; expected JSON)"
    elif kind == "pickle":
        path.write_bytes(pickle.dumps({"weights": team()}))
        want = "binary numpy/pickle data"
    elif kind == "garbage":
        path.write_text("weights: [1, 2\n")
        want = "not a gacc_ros weights file (not valid JSON)"
    elif kind == "missing":
        want = "no such weights file"
    else:
        path.mkdir()
        want = "is a directory"
    with pytest.raises(WeightsError) as err:
        wio.load(path)
    assert str(err.value) == f"{path}: {want}" or (kind != "garbage" and want in str(err.value))


def test_numpy_meta_values_are_written_as_plain_numbers(tmp_path):
    meta = dict(META, seed=np.int64(7), fitness=np.float64(2.5), generation=np.int32(42), curve=np.arange(3.0))
    _, got = wio.load(wio.save_team(tmp_path / "t.json", team(), meta))
    assert (got["seed"], got["fitness"], got["generation"], got["curve"]) == (7, 2.5, 42, [0.0, 1.0, 2.0])
    with pytest.raises(WeightsError, match="t2.json: cannot write"):
        wio.save_team(tmp_path / "t2.json", team(), dict(META, env=object()))
    assert not (tmp_path / "t2.json").exists()


def test_a_run_with_a_wider_gene_range_records_it_and_loads(tmp_path):
    from gacc_ros.io import weights as wio

    team = np.full((2, 4, 24), 3.0)
    meta = {"method": "cone", "env": "4", "generation": 1, "seed": 0, "fitness": 1.0, "gene_range": 5.0}
    wio.save_team(tmp_path / "t.json", team, meta)
    back, got = wio.load(tmp_path / "t.json")
    assert np.array_equal(back, team) and got["gene_range"] == 5.0
    with pytest.raises(wio.WeightsError, match=r"outside the gene range \[-1, 1\]"):
        wio.save_team(tmp_path / "u.json", team, {**meta, "gene_range": 1.0})

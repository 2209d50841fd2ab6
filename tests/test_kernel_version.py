"""The world kernel's version (world/versions.py): recorded with every run's parameters, read as
1 in files written before it, and never crossed by a resume of a run or of a grid."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from gacc_ros import params as P
from gacc_ros.analysis import kept
from gacc_ros.cli import main
from gacc_ros.errors import ConfigError
from gacc_ros.evolution.rundir import RunRecord
from gacc_ros.experiment import grid
from gacc_ros.world import versions

pytestmark = [pytest.mark.fast]

ROOT = Path(__file__).resolve().parents[1]
TINY = ROOT / "config" / "experiment_tiny.yaml"


def test_the_parameter_spans_the_versions_the_kernel_knows():
    spec = P.SPECS["kernel"]
    assert (spec.low, spec.high) == (min(versions.VERSIONS), max(versions.VERSIONS))
    assert spec.default == versions.DEFAULT == 1
    assert P.recorded({})["kernel"] == 1  # a checkpoint or bag written before versioning


def test_committed_results_are_version_1_and_keep_their_digests():
    grids = sorted((ROOT / "docs" / "results").rglob("grid.json"))
    assert grids
    checked = 0
    for path in grids:
        g = json.loads(path.read_text())
        assert kept.kernel_of(g) == 1, path
        for done in path.parent.rglob("done.json"):
            marker = json.loads(done.read_text())
            if "grid" in marker:
                assert kept.same_grid(marker["grid"], g), done
                checked += 1
    assert checked > 0


def test_a_version_1_grid_has_the_digest_of_a_grid_written_before_versioning():
    fp = grid.fingerprint(grid.load_config(TINY))
    assert fp["params"]["kernel"] == 1  # grid.json records it
    older = {**fp, "params": {k: v for k, v in fp["params"].items() if k != "kernel"}}
    assert kept.grid_digest(older) == kept.grid_digest(fp)
    other = {**fp, "params": {**fp["params"], "kernel": 2}}
    assert kept.grid_digest(other) != kept.grid_digest(fp)


def test_a_grid_never_resumes_across_versions(tmp_path, capsys):
    out = tmp_path / "o"
    out.mkdir()
    fp = grid.fingerprint(grid.load_config(TINY))
    (out / grid.GRID_FILE).write_text(json.dumps({**fp, "params": {**fp["params"], "kernel": 2}}))
    assert main(["experiment", "--config", str(TINY), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "kernel version 2" in err and "never resumes" in err, err


def test_a_run_never_resumes_across_versions():
    stored = P.recorded({})
    record = RunRecord("cone", "synthetic", 3, 1, stored, 2, "run/checkpoint.npz")
    record.compatible_with({"params": {"kernel": 1}})
    with pytest.raises(ConfigError) as err:
        record.compatible_with({"params": {"kernel": 2}})
    message = str(err.value)
    assert "\n" not in message and "kernel version 1" in message and "run/checkpoint.npz" in message, message


def test_a_kept_run_of_another_version_is_not_this_grids(tmp_path):
    cfg = grid.load_config(TINY)
    fp = grid.fingerprint(cfg)
    spec = {"method": "cone", "env": "1", "team": 4, "run": 0, "seed": 5}
    marker = {"spec": spec, "generations": fp["params"]["generations"], "grid": kept.grid_digest(fp)}
    (tmp_path / kept.MARKER).write_text(json.dumps(marker))
    assert kept._marker(tmp_path, spec, fp)["spec"] == spec  # no kernel recorded: version 1
    (tmp_path / kept.MARKER).write_text(json.dumps({**marker, "kernel": 2}))
    with pytest.raises(ConfigError, match="records kernel version 2, the grid 1"):
        kept._marker(tmp_path, spec, fp)



def test_a_kernel_2_run_records_its_version_verifies_and_resumes_only_as_itself(tmp_path, capsys, ros_workspace):
    from gacc_ros.evolution.start import open_run
    from gacc_ros.recording.verify import verify_bag

    out = tmp_path / "run"
    base = ["evolve", "--method", "cone", "--env", "1", "--team-size", "3", "--population", "4", "--epochs", "1",
            "--iterations", "30", "--quiet"]
    assert main(base + ["--generations", "1", "--kernel", "2", "--out", str(out)]) == 0
    assert open_run(out).run["params"]["kernel"] == 2  # the checkpoint records it
    ok, message = verify_bag(out / "bag")  # the bag's angles are those the re-simulation writes
    assert ok, message
    capsys.readouterr()
    assert main(["evolve", "--resume", str(out), "--generations", "2", "--kernel", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "kernel version 2" in err, err
    assert main(["evolve", "--resume", str(out), "--generations", "2", "--quiet"]) == 0

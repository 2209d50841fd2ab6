"""The owner of a run folder: the one check of a folder's run against the run asked for
(RunRecord.compatible_with), the one format-version scheme, the algorithm state's table, and
a shaping run's record and resume checks (evolution/shaping_dir.py). No evolution runs here:
the checkpoints are those a fresh run writes before its first generation."""

from __future__ import annotations

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.errors import ConfigError
from gacc_ros.evolution import registry, shaping_dir
from gacc_ros.evolution.base import STATE
from gacc_ros.evolution.run import new_record
from gacc_ros.evolution.rundir import SHAPING, RunDir, RunRecord, check_version
from gacc_ros.evolution.shaping import task_folders, task_robots, task_spec
from gacc_ros.evolution.start import RunSpec

pytestmark = [pytest.mark.fast]

PARAMS = P.load(genotypes_per_population=4, shaping_population=4, shaping_generations=2)


def _record(**changes) -> RunRecord:
    fields = {"method": "cone", "env": "synthetic", "team": 3, "seed": 1, "params": PARAMS, "done": 3,
              "where": "run/checkpoint.npz", **changes}
    return RunRecord(**fields)


def _refusal(call) -> str:
    with pytest.raises(ConfigError) as err:
        call()
    message = str(err.value)
    assert "\n" not in message and "run/checkpoint.npz" in message, message
    return message


def test_the_same_run_is_compatible_and_may_run_further():
    _record().compatible_with(RunSpec("cone", "synthetic", 3, PARAMS, 1, 10))
    _record().compatible_with({"method": None, "team": 3, "params": {"generations": 50}, "generations": 3})


@pytest.mark.parametrize("spec,needle", [
    (RunSpec("cone", "synthetic", 3, PARAMS, 2, 10), "seed 2 contradicts"),
    (RunSpec("ccga", "synthetic", 3, PARAMS, 1, 10), "method ccga contradicts"),
    (RunSpec("cone", "synthetic", 3, {**PARAMS, "mutation_prob": 0.5}, 1, 10), "parameter 'mutation_prob' = 0.5"),
    (RunSpec("cone", "synthetic", 3, PARAMS, 1, 2), "generations 2"),
    ({"team": 4}, "--team-size 4 contradicts"),  # named as the flag that gives it
    ({"env": "2"}, "--env 2 contradicts"),
    ({"generations": 1}, "--generations 1"),
])
def test_another_run_is_refused_in_one_line(spec, needle):
    assert needle in _refusal(lambda: _record().compatible_with(spec))


def test_one_version_scheme():
    assert check_version({}, "f", "record") == 1  # written before the field
    assert check_version({"format_version": 2}, "f", "record", (1, 2)) == 2
    for doc, default in (({"format_version": 99}, 1), ({"format_version": True}, 1), ({}, None)):
        with pytest.raises(ConfigError, match="^f: record has format_version"):
            check_version(doc, "f", "record", default=default)


@pytest.mark.parametrize("method", ["cone", "ccga", "mesp"])
def test_the_state_table_leads_every_method_and_round_trips(method):
    algo = registry.create(method, 3, PARAMS, 7)
    state = algo.state()
    assert list(state)[:len(STATE)] == [f.key for f in STATE]
    again = registry.from_state(method, state, PARAMS).state()
    assert list(again) == list(state)
    for key, value in state.items():
        assert again[key].dtype == value.dtype and np.array_equal(again[key], value), key


def _task_checkpoint(out, seed: int, shift: int = 0) -> RunDir:
    sub, task, task_seed = task_folders(out, PARAMS, seed)[0]
    spec = task_spec(PARAMS, task, task_robots(task), task_seed + shift)
    d = RunDir(sub)
    d.path.mkdir(parents=True)
    algo = registry.create(spec.method, spec.team, spec.params, spec.seed)
    d.write_checkpoint(new_record(spec.method, spec.env, spec.team, spec.seed, spec.generations, spec.params),
                       algo.state())
    return d


def test_shaping_resume_takes_the_record_and_checks_each_task(tmp_path):
    shaping_dir.start_fresh(tmp_path, 3, PARAMS)
    _task_checkpoint(tmp_path, 3)
    seed, params = shaping_dir.resume_settings(tmp_path, None, {}, lambda: pytest.fail("the record is there"))
    assert seed == 3 and params == P.recorded(PARAMS)
    with pytest.raises(ConfigError, match="--seed 4 contradicts"):
        shaping_dir.resume_settings(tmp_path, 4, {}, dict)
    with pytest.raises(ConfigError, match="parameter 'iterations' = 6"):
        shaping_dir.resume_settings(tmp_path, None, {"iterations": 6}, dict)


def test_a_task_checkpoint_of_another_seed_is_refused(tmp_path):
    shaping_dir.start_fresh(tmp_path, 3, PARAMS)
    d = _task_checkpoint(tmp_path, 3, shift=1)
    with pytest.raises(ConfigError, match="contradicts .*checkpoint.npz: it holds a run with seed") as err:
        shaping_dir.resume_settings(tmp_path, None, {}, dict)
    assert str(d.checkpoint) in str(err.value)


def test_a_shaping_record_of_another_version_is_refused(tmp_path):
    shaping_dir.write_record(tmp_path, 3, PARAMS)
    (tmp_path / SHAPING).write_text((tmp_path / SHAPING).read_text().replace('"format_version": 1', '"format_version": 9'))
    with pytest.raises(ConfigError, match="shaping.json: shaping record has format_version 9"):
        shaping_dir.read_record(tmp_path)


def test_force_deletes_the_shaping_run_and_nothing_else(tmp_path):
    shaping_dir.start_fresh(tmp_path, 3, PARAMS)
    _task_checkpoint(tmp_path, 3)
    (tmp_path / "notes.txt").write_text("mine\n")
    assert [p.name for p in shaping_dir.held(tmp_path)] == [SHAPING, "task1-shape-1"]
    shaping_dir.start_fresh(tmp_path, 5, PARAMS)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", SHAPING]
    assert shaping_dir.read_record(tmp_path)[0] == 5

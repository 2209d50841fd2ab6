"""The resolved parameter table hands out every value of its spec's Python kind (params.SPECS),
whatever the source wrote: defaults, a YAML file with whole numbers for reals, command-line
strings. Consumers read params["iterations"] without casting, so these pin that."""

from __future__ import annotations

import math

import pytest

from gacc_ros import params as P
from gacc_ros.cli import build_parser
from gacc_ros.cli._args import SKIP, params_from_args
from gacc_ros.errors import ConfigError

pytestmark = [pytest.mark.fast]


def _kinds_hold(table: dict) -> None:
    assert set(table) == set(P.SPECS)
    for key, spec in P.SPECS.items():
        assert type(table[key]) is spec.kind, (key, table[key], spec.kind)


def _whole_in_range(spec: P.Spec):
    """A whole number within the spec's range, or None where the range holds none."""
    low = math.ceil(spec.low)
    return low if low <= spec.high else None


def test_defaults_are_of_their_kind():
    _kinds_hold(P.defaults())


def test_yaml_whole_numbers_for_reals_come_out_as_floats(tmp_path):
    lines, expected = [], {}
    for key, spec in P.SPECS.items():
        value = _whole_in_range(spec)
        if value is None:
            value = spec.default
        lines.append(f"{key}: {value}")
        expected[key] = value
    path = tmp_path / "p.yaml"
    path.write_text("gacc:\n" + "".join(f"  {line}\n" for line in lines))
    table = P.load(path)
    _kinds_hold(table)
    # a whole number keeps its value when it becomes a float
    assert all(table[k] == expected[k] for k in P.SPECS)
    assert any(type(expected[k]) is int and P.SPECS[k].kind is float for k in P.SPECS)


def test_command_line_strings_come_out_of_their_kind():
    argv = ["evolve", "--method", "cone", "--env", "4", "--team", "20"]
    for key, spec in P.SPECS.items():
        if key in SKIP:
            continue
        value = _whole_in_range(spec) if spec.kind is float and _whole_in_range(spec) is not None else spec.default
        argv += ["--" + key.replace("_", "-"), str(value)]
    argv += ["--generations", "7", "--budget", "lifetimes"]
    table = params_from_args(build_parser().parse_args(argv))
    _kinds_hold(table)
    assert table["generations"] == 7 and table["budget"] == 1 and table["arena_size"] == 1.0


def test_merged_base_and_keyword_overrides_are_of_their_kind():
    base = {**P.defaults(), "arena_size": 12, "iteration_dt": 1}  # whole numbers, as a JSON file may hold
    table = P.merge(base, {"zone_size": 2, "iterations": 300})
    _kinds_hold(table)
    assert (table["arena_size"], table["iteration_dt"], table["zone_size"]) == (12.0, 1.0, 2.0)
    _kinds_hold(P.load(None, mutation_prob=0, epochs=3))
    _kinds_hold(P.recorded({"gene_range": 2}))


@pytest.mark.parametrize("key,value", [("iterations", 200.0), ("epochs", 2.5), ("iterations", True),
                                       ("arena_size", 10**400), ("iterations", "200")])
def test_no_value_changes_on_the_way_in(key, value):
    """A real for a whole-number parameter, a bool, a string or an int too large for a float are
    refused, never rounded or truncated into another value."""
    with pytest.raises(ConfigError, match=key):
        P.merge(P.defaults(), {key: value})

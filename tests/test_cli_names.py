"""One flag name per concept (docs/architecture.md, "Names"): `--team-size` is the team size and
`--weights` a weights file on every command; the older spellings still parse into the same
place, are not shown in --help, and a message names the spelling the command shows."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gacc_ros.cli import build_parser, main

pytestmark = [pytest.mark.fast]

# (command and its other arguments, new spelling, old spelling, value, dest, parsed value)
SPELLINGS = [
    (["evolve"], "--team-size", "--team", ["7"], "team", 7),
    (["simulate", "--env", "1"], "--team-size", "--team", ["7"], "team", 7),
    (["study", "--out", "x"], "--team-size", "--robots", ["30"], "robots", 30),
    (["study", "--out", "x"], "--weights", "--team", ["t.json"], "team", Path("t.json")),
    (["study", "--out", "x"], "--reference-team-sizes", "--reference-teams", ["10", "40"], "reference_teams", [10, 40]),
]


@pytest.mark.parametrize("command, new, old, value, dest, parsed", SPELLINGS)
def test_both_spellings_parse_into_the_same_place(command, new, old, value, dest, parsed):
    for flag in (new, old):
        args = build_parser().parse_args([*command, flag, *value])
        assert getattr(args, dest) == parsed, flag


def test_defaults_are_the_new_flags():
    args = build_parser().parse_args(["study", "--out", "x"])
    assert (args.robots, args.team, args.reference_teams) == (20, None, [20, 50])
    assert build_parser().parse_args(["evolve"]).team is None


@pytest.mark.parametrize("command, shown, hidden", [
    ("evolve", ["--team-size"], ["--team"]),
    ("simulate", ["--team-size"], ["--team"]),
    ("study", ["--team-size", "--weights", "--reference-team-sizes"], ["--team", "--robots", "--reference-teams"]),
])
def test_help_shows_only_the_new_spellings(capsys, command, shown, hidden):
    with pytest.raises(SystemExit):
        build_parser().parse_args([command, "--help"])
    text = capsys.readouterr().out
    for flag in shown:
        assert re.search(re.escape(flag) + r"(?![\w-])", text), flag
    for flag in hidden:
        assert not re.search(re.escape(flag) + r"(?![\w-])", text), flag


def _error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_a_bad_value_names_the_spelling_given(capsys):
    assert "argument --team-size: 0 must be in [1," in _error(capsys, ["evolve", "--team-size", "0"])
    assert "argument --team: 0 must be in [1," in _error(capsys, ["evolve", "--team", "0"])


def test_the_close_match_is_a_shown_flag(capsys):
    assert _error(capsys, ["evolve", "--team-sise", "5"]).endswith("did you mean --team-size? (see gacc evolve --help)")


def test_messages_name_the_new_flags(capsys, tmp_path):
    assert "missing --team-size" in _error(capsys, ["evolve", "--method", "cone", "--env", "4", "--out", str(tmp_path / "r")])
    assert "--team-size N (at least 1) is needed" in _error(capsys, ["simulate", "--env", "1", "--controller", "random"])
    out = str(tmp_path / "st")
    assert "--weights: not read with --reference-only" in _error(
        capsys, ["study", "--out", out, "--reference-only", "--team", "t.json"])
    assert "--reference-team-sizes: 20 20 repeats a value" in _error(
        capsys, ["study", "--out", out, "--reference-only", "--reference-teams", "20", "20"])

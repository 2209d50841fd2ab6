"""`gacc simulate`: one lifetime or a reference over many, and its refusals."""

import re

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.cli import main
from gacc_ros.evaluation import BatchEvaluator
from gacc_ros.core import layout as F

pytestmark = [pytest.mark.fast]


def test_lifetimes_report_the_mean_over_consecutive_seeds(capsys):
    args = ["simulate", "--env", "4", "--team", "6", "--controller", "heuristic", "--world", "batch",
            "--epochs", "1", "--iterations", "300", "--seed", "2", "--lifetimes", "3"]
    assert main(args) == 0
    out = capsys.readouterr().out
    mean, sd = map(float, re.search(r"fitness ([\d.]+) \+- ([\d.]+)", out).groups())
    params = P.merge(P.defaults(), {"epochs": 1, "iterations": 300})
    want = BatchEvaluator("4", 6, params).evaluate(np.zeros((3, 6, 4, 24)), np.array([2, 3, 4]),
                                                   kinds=F.KIND_HEURISTIC).fitness
    assert mean == round(want.mean(), 3) and sd == round(want.std(ddof=1), 3)
    assert "seeds 2..4" in out and want.mean() > 0


def test_bad_lifetimes_and_missing_team_are_refused_in_one_line(capsys):
    assert main(["simulate", "--env", "4", "--team", "3", "--lifetimes", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--lifetimes" in err[0] and "Traceback" not in err[0]
    assert main(["simulate", "--env", "4", "--controller", "heuristic"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--team" in err[0]

"""Specialization metric S = A/N (equation 1) and labels (2.2, 3.4)."""

import numpy as np
import pytest

from gacc_ros.core import specialization as sp
from gacc_ros.core.actions import Behaviour

pytestmark = [pytest.mark.fast]


def counts(**kw):
    c = np.zeros(8, dtype=np.int64)
    for name, v in kw.items():
        c[Behaviour[name]] = v
    return c


def test_degree_equation_1():
    assert sp.degree(3, 6) == 0.5  # the paper's example: A = 3, N = 6
    assert sp.degree(0, 9990) == 0.0  # perfect specialist
    assert np.allclose(sp.degree(np.array([999, 1998]), 1998), [0.5, 1.0])


def test_specialised_label_is_majority_behaviour():
    c = counts(CARRY_A=600, MOVE=300, GRIP_A=100)
    assert sp.labels(c, 0.1) == Behaviour.CARRY_A
    assert sp.label_name(sp.labels(c, 0.1)) == "type A constructor"
    assert sp.majority(c)


def test_threshold_is_strict():
    c = counts(CARRY_B=900, MOVE=100)
    assert sp.labels(c, 0.5) == sp.NON_SPECIALISED
    assert sp.labels(c, 0.4999) == Behaviour.CARRY_B
    assert sp.labels(c, 0.3, threshold=0.2) == sp.NON_SPECIALISED


def test_no_majority_falls_back_to_most_executed_with_index_ties():
    c = counts(MOVE=30, DETECT_B=25, GRIP_B=25, IDLE=20)
    assert not sp.majority(c)
    assert sp.label_name(sp.labels(c, 0.2)) == "mover"
    tie = counts(GRIP_B=40, DETECT_A=40, IDLE=20)
    assert sp.labels(tie, 0.2) == Behaviour.GRIP_B  # lowest index wins a tie


def test_batch_shapes():
    beh = np.zeros((2, 3, 8))
    beh[..., Behaviour.DETECT_A] = 5
    beh[1, 2, Behaviour.IDLE] = 9
    s = np.array([[0.1, 0.6, 0.2], [0.3, 0.3, 0.3]])
    lab = sp.labels(beh, s)
    assert lab.tolist() == [[5, -1, 5], [5, 5, 7]]

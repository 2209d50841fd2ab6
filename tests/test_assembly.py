"""The assembly rule (3.2, interpretation I-3) and the most blocks a perfect team can place."""

import numpy as np
import pytest

from gacc_ros.errors import ConfigError
from gacc_ros.task import capacity, environments, schema
from gacc_ros.task.assembly import Structures

A, B = 0, 1
E, N, W, S = 0, 1, 2, 3
FIGURE_3 = "A(East), B(North, South, East), A(End), A(End), B(East), A(North, South, East), A(End), A(End), A(East), B(End)"


def test_parse_reads_types_and_sides():
    entries = schema.parse("A(E) B(N,S,E) A(End)")
    assert entries == [(A, (E,)), (B, (N, S, E)), (A, ())]


@pytest.mark.parametrize("bad", ["A(E) C(End)", "A(Up) B(End)", "A(E) B(E)", "A(End)"])
def test_parse_refuses_bad_schemas(bad):
    with pytest.raises(ConfigError):
        schema.parse(bad)


def test_worked_example_of_section_3_2_with_the_figure_3_schema():
    """A lone B: A may join it on N, S, E (B(N,S,E) -> A) and on W (A(E) -> B: A's east face
    touches B). The paper also names B-B joins, which this schema has no pair for (I-3)."""
    allowed = schema.allowed_table(schema.parse(FIGURE_3))
    assert set(np.flatnonzero(allowed[B, :, A])) == {N, S, E, W}
    assert not allowed[B, :, B].any()


def test_schema_1_pairs():
    allowed = environments.get("1").allowed  # A(E) B(E) B(S) B(E) B(E) B(E) B(S) B(E) B(S) A(End)
    assert allowed[A, E, B] and allowed[B, E, B] and allowed[B, S, A] and allowed[B, S, B]
    assert allowed[B, W, A]  # predecessor: A(E) -> B puts the A west of the B
    assert not allowed[A, :, A].any()  # no A-A pair in schema 1


def test_first_block_starts_a_structure_and_the_next_must_attach_by_the_rule():
    env = environments.get("1")
    st = Structures(env.allowed, max_structures=1, max_size=10, counts=(2, 8), substitution=False)
    assert st.place(A) == 0
    assert st.structure(0) == [(0, 0, A)]
    assert st.place(A) == -1  # A next to A is out of sequence, and no second structure may start
    assert st.place(B) == 0
    assert st.structure(0)[1] == (1, 0, B)  # on the A's east face


def test_structures_are_capped_in_number_and_size():
    env = environments.get("10")
    st = Structures(env.allowed, max_structures=2, max_size=3, counts=(10, 10))
    placed = [st.place(A) for _ in range(8)]
    assert placed == [0, 0, 0, 1, 1, 1, -1, -1]


def test_substitution_only_when_the_other_type_is_used_up():
    env = environments.get("1")
    st = Structures(env.allowed, max_structures=1, max_size=10, counts=(2, 1))
    assert st.place(B) == 0
    assert st.place(A) == 0  # on the B's south or west face
    assert st.place(A) == 0  # second A joins the B as well
    st = Structures(env.allowed, max_structures=1, max_size=10, counts=(3, 1), substitution=True)
    st.place(A)
    assert st.place(A) == -1  # the B is still unplaced: A next to A stays out of sequence
    st.place(B)
    assert st.place(A) >= 0


def test_max_placeable_allows_table_6():
    table6_best = {"1": 9, "2": 19, "3": 28, "4": 39, "5": 48, "6": 58, "7": 68, "8": 77, "9": 86, "10": 95}
    for name, best in table6_best.items():
        blocks, exact = capacity.max_placeable(name)
        assert exact and blocks == environments.get(name).blocks >= best


def test_strict_rule_cannot_reach_table_6_in_environment_6():
    assert capacity.max_placeable("6", substitution=False)[0] < 58


def test_environment_registry_matches_table_3():
    counts = {"1": (2, 8, 1), "4": (22, 18, 4), "10": (94, 6, 10)}
    for name, (a, b, k) in counts.items():
        env = environments.get(name)
        assert (env.blocks_a, env.blocks_b, env.structures) == (a, b, k)


def test_unknown_environment_is_one_clear_error():
    with pytest.raises(ConfigError, match="unknown environment '11'"):
        environments.get("11")

"""The assembly rule (3.2, interpretation I-3) and the most blocks a perfect team can place."""

import numpy as np
import pytest

from gacc_ros.errors import ConfigError
from gacc_ros.task import capacity, environments, schema
from gacc_ros.task.assembly import LOCAL, SEQUENCE, Structures

pytestmark = [pytest.mark.fast]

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
    allowed = schema.allowed_table(environments.get("1").schema)  # A(E) B(E) B(S) B(E) B(E) B(E) B(S) B(E) B(S) A(End)
    assert allowed[A, E, B] and allowed[B, E, B] and allowed[B, S, A] and allowed[B, S, B]
    assert allowed[B, W, A]  # predecessor: A(E) -> B puts the A west of the B
    assert not allowed[A, :, A].any()  # no A-A pair in schema 1


def test_first_block_starts_a_structure_and_the_next_must_attach_by_the_rule():
    env = environments.get("1")
    st = Structures(env.rule, max_structures=1, max_size=10, counts=(2, 8), substitution=False, mode=LOCAL)
    assert st.place(A) == 0
    assert st.structure(0) == [(0, 0, A)]
    assert st.place(A) == -1  # A next to A is out of sequence, and no second structure may start
    assert st.place(B) == 0
    assert st.structure(0)[1] == (1, 0, B)  # on the A's east face


def test_structures_are_capped_in_number_and_size():
    env = environments.get("10")
    st = Structures(env.rule, max_structures=2, max_size=3, counts=(10, 10), mode=LOCAL)
    placed = [st.place(A) for _ in range(8)]
    assert placed == [0, 0, 0, 1, 1, 1, -1, -1]


def test_substitution_only_when_the_other_type_is_used_up():
    env = environments.get("1")
    st = Structures(env.rule, max_structures=1, max_size=10, counts=(2, 1), mode=LOCAL)
    assert st.place(B) == 0
    assert st.place(A) == 0  # on the B's south or west face
    assert st.place(A) == 0  # second A joins the B as well
    st = Structures(env.rule, max_structures=1, max_size=10, counts=(3, 1), substitution=True, mode=LOCAL)
    st.place(A)
    assert st.place(A) == -1  # the B is still unplaced: A next to A stays out of sequence
    st.place(B)
    assert st.place(A) >= 0


def test_max_placeable_allows_table_6():
    table6_best = {"1": 9, "2": 19, "3": 28, "4": 39, "5": 48, "6": 58, "7": 68, "8": 77, "9": 86, "10": 95}
    for mode in (LOCAL, SEQUENCE):
        for name, best in table6_best.items():
            blocks, exact = capacity.max_placeable(name, mode=mode)
            assert exact and blocks == environments.get(name).blocks >= best


def test_strict_rule_cannot_reach_table_6_in_environment_6():
    assert capacity.max_placeable("6", substitution=False, mode=LOCAL)[0] < 58
    # by hand: 6 copies of schema 1 want 12 A and 48 B; 15 B make one full copy (2 A + 8 B)
    # and 7 more B; the search finds the best order of the 60 blocks
    assert capacity.max_placeable("6", substitution=False, mode=SEQUENCE) == (22, True)


def test_greedy_order_can_miss_what_the_search_finds():
    """Environment 2: placing the scarce B first strands As; building one copy at a time
    (A B B A B B A B B, then As substitute for Bs) places all 20."""
    assert capacity.greedy_placeable("2", True, SEQUENCE) < 20
    assert capacity.search_placeable("2", True, SEQUENCE) == (20, True)


SCHEMA_4 = "B(E) A(E) A(S) B(E) A(E) A(E) B(S) A(E) A(S) B(End)"  # environments 4 and 9


def test_sequence_rule_builds_the_schema_in_order():
    """I-3b by hand on schema 4: B starts at position 0; then A joins its east face (B(E)),
    A east of that (A(E)), and the next must be a B south of the second A (A(S))."""
    rule = schema.rule_table(schema.parse(SCHEMA_4))
    st = Structures(rule, max_structures=1, max_size=10, counts=(6, 4), substitution=False, mode=SEQUENCE)
    assert st.place(A) == 0 and st.positions(0) == [1]  # any block may start: A at its first position
    st = Structures(rule, max_structures=1, max_size=10, counts=(6, 4), substitution=False, mode=SEQUENCE)
    assert [st.place(t) for t in (B, A, A)] == [0, 0, 0]
    assert st.structure(0) == [(0, 0, B), (1, 0, A), (2, 0, A)]
    assert st.place(A) == -1  # out of sequence: position 3 wants a B
    assert st.place(B) == 0 and st.structure(0)[-1] == (2, -1, B)  # south of the second A
    assert st.positions(0) == [0, 1, 2, 3]


def test_the_local_reading_accepts_what_the_sequence_refuses():
    """Three As on schema 4 with one structure: the sequence wants a B third; the LOCAL
    reading (I-3, the earlier default) lets an A join any A on its east face."""
    rule = schema.rule_table(schema.parse(SCHEMA_4))
    seq = Structures(rule, 1, 10, counts=(6, 4), substitution=False, mode=SEQUENCE)
    local = Structures(rule, 1, 10, counts=(6, 4), substitution=False, mode=LOCAL)
    assert [seq.place(A) for _ in range(3)] == [0, 0, -1]
    assert [local.place(A) for _ in range(3)] == [0, 0, 0]


def test_sequence_substitution_once_the_wanted_type_is_placed():
    rule = schema.rule_table(schema.parse(SCHEMA_4))
    st = Structures(rule, 1, 10, counts=(5, 1), substitution=True, mode=SEQUENCE)
    assert [st.place(t) for t in (B, A, A)] == [0, 0, 0]
    assert st.place(A) == 0  # position 3 wants B, and no B is left: the A takes its place
    assert st.structure(0)[-1] == (2, -1, A)


def test_each_structure_wants_one_type_at_a_time():
    """Four structures of schema 4, all started by B: every one wants an A, so a B is refused."""
    env = environments.get("4")
    st = Structures(env.rule, env.structures, env.structure_size, (22, 18), substitution=True, mode=SEQUENCE)
    assert [st.place(B) for _ in range(4)] == [0, 1, 2, 3]
    assert st.place(B) == -1
    assert st.place(A) == 0


def test_environment_registry_matches_table_3():
    counts = {"1": (2, 8, 1), "4": (22, 18, 4), "10": (94, 6, 10)}
    for name, (a, b, k) in counts.items():
        env = environments.get(name)
        assert (env.blocks_a, env.blocks_b, env.structures) == (a, b, k)


def test_unknown_environment_is_one_clear_error():
    with pytest.raises(ConfigError, match="unknown environment '11'"):
        environments.get("11")

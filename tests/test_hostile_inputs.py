"""Hostile inputs, table-driven: every case is refused with exit status 2 and one stderr line that
names the input, no traceback, and nothing already written changes (docs/limits.md).

The cases run in this process through the real CLI entry point (gacc_ros.cli.main), against a
sandbox holding a finished run (checkpoint, weights, bag), a results table and one file per
bad input. A snapshot of the sandbox (every path's size, mtime and inode) is taken before and
after each case. Boundaries: command-line values, parameter YAML, weights JSON, checkpoints,
bags, results CSV, experiment configs, graph params files, output paths, resume settings.
"""

from __future__ import annotations

import io
import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from gacc_ros import params as P
from gacc_ros.cli import main

pytestmark = [pytest.mark.slow]

# The finished run every case may read: a shaping task, tiny, with a bag of full lifetimes.
RUN_ARGS = ["--method", "cone", "--env", "shape-1", "--team", "2", "--generations", "2", "--epochs", "1",
            "--iterations", "20", "--population", "4", "--seed", "3", "--quiet"]
FRESH = ["evolve", "--method", "cone", "--env", "1", "--team", "2", "--population", "4", "--out", "@/new_run"]
SIM = ["simulate", "--env", "1", "--team", "2", "--epochs", "1", "--iterations", "5"]

# ---------------------------------------------------------------- bad files, by boundary

SPARSE = object()  # a 70 MB sparse file: over every text input's size limit, costs no disk
FIFO = object()  # opening it would block forever

PARAMS_FILES = {
    "p_non_utf8.yaml": b"epochs: \xff\xfe\n",
    "p_gacc_scalar.yaml": b"gacc: 5\n",
    "p_gacc_null.yaml": b"gacc:\n",
    "p_duplicate.yaml": b"epochs: 1\nepochs: 2\n",
    "p_unknown.yaml": b"epoch: 1\n",
    "p_string_number.yaml": b"mutation_prob: '0.5'\n",
    "p_bool_number.yaml": b"mutation_prob: true\n",
    "p_float_for_int.yaml": b"epochs: 4.7\n",
    "p_whole_float_for_int.yaml": b"epochs: 10.0\n",
    "p_inf.yaml": b"cauchy_scale: .inf\n",
    "p_nan.yaml": b"cauchy_scale: .nan\n",
    "p_below_range.yaml": b"epochs: -1\n",
    "p_iterations_1e9.yaml": b"iterations: 1000000000\n",
    "p_deep.yaml": b"[" * 20000 + b"]" * 20000 + b"\n",
    "p_list_root.yaml": b"- epochs\n- 1\n",
    "p_scalar_root.yaml": b"just words\n",
    "p_malformed.yaml": b"epochs: [1, 2\n",
    "p_nul.yaml": b"epochs: 1\x00\n",
    "p_non_name_key.yaml": b"1: 2\n",
    "p_list_key.yaml": b"? [1, 2]\n: 3\n",
    "p_alias_bomb.yaml": b"a: &a [x, x]\nb: &b [*a, *a]\nc: &c [*b, *b]\nd: [*c, *c]\n",
    "p_gacc_bad_value.yaml": b"gacc:\n  epochs: x\n",
    "p_sparse.yaml": SPARSE,
    "p_fifo.yaml": FIFO,
}


def _weights_variants(doc: dict) -> dict:
    def with_(path, value):
        d = json.loads(json.dumps(doc))
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
        return json.dumps(d).encode()

    def drop(key):
        d = json.loads(json.dumps(doc))
        d.pop(key)
        return json.dumps(d).encode()

    w = doc["weights"]
    return {
        "w_deep.json": b"[" * 100000 + b"]" * 100000,
        "w_gene_string.json": with_(["weights", 0, 0, 0], "0.5"),
        "w_gene_true.json": with_(["weights", 0, 0, 0], True),
        "w_gene_null.json": with_(["weights", 0, 0, 0], None),
        "w_gene_nan.json": with_(["weights", 0, 0, 0], "NAN").replace(b'"NAN"', b"NaN"),
        "w_gene_infinity.json": with_(["weights", 0, 0, 0], "INF").replace(b'"INF"', b"Infinity"),
        "w_gene_1e400.json": with_(["weights", 0, 0, 0], "BIG").replace(b'"BIG"', b"1e400"),
        "w_gene_huge_int.json": with_(["weights", 0, 0, 0], "BIG").replace(b'"BIG"', b"1" + b"0" * 400),
        "w_gene_out_of_range.json": with_(["weights", 0, 0, 0], 2.0),
        "w_short_neuron.json": with_(["weights", 0, 0], w[0][0][:23]),
        "w_ragged.json": with_(["weights", 1], w[1][:3]),
        "w_empty.json": with_(["weights"], []),
        "w_not_list.json": with_(["weights"], "abc"),
        "w_no_meta.json": drop("meta"),
        "w_fitness_nan.json": with_(["meta", "fitness"], "NAN").replace(b'"NAN"', b"NaN"),
        "w_fitness_string.json": with_(["meta", "fitness"], "1"),
        "w_seed_negative.json": with_(["meta", "seed"], -1),
        "w_generation_string.json": with_(["meta", "generation"], "x"),
        "w_team_size_mismatch.json": with_(["meta", "team_size"], 5),
        "w_no_format.json": drop("format"),
        "w_version_99.json": with_(["format_version"], 99),
        "w_version_true.json": with_(["format_version"], True),
        "w_kind_other.json": with_(["kind"], "other"),
        "w_network_changed.json": with_(["network", "hidden"], 5),
        "w_pickle.json": b"\x80\x04\x95\x10\x00\x00\x00\x00\x00\x00\x00]\x94.",
        "w_npy.json": b"\x93NUMPY\x01\x00v\x00{'descr': '<f8'}",
        "w_zip.json": b"PK\x03\x04" + b"\x00" * 40,
        "w_not_json.json": b"weights: yes\n",
        "w_non_utf8.json": b'{"format": "\xff"}',
        "w_empty_file.json": b"",
        "w_list_root.json": b"[1, 2, 3]",
        "w_sparse.json": SPARSE,
        "w_fifo.json": FIFO,
    }


GOOD_CSV = ("method,env,team,run,seed,lifetime,lesioned,n_lesioned,placed,max_placeable,team_constructor\n"
            + "".join(f"{m},4,20,{r},1,{k},False,0,{3.0 + r + k},40,False\n"
                      for m in ("cone", "ccga") for r in range(3) for k in range(2)))


def _csv_variants() -> dict:
    head, *rows = GOOD_CSV.splitlines(keepends=True)

    def row0(**cells):
        names = head.strip().split(",")
        values = dict(zip(names, rows[0].strip().split(",")))
        values.update(cells)
        return (head + ",".join(values[n] for n in names) + "\n" + "".join(rows[1:])).encode()

    return {
        "c_cut_mid_row.csv": (GOOD_CSV + "cone,4,20,1").encode(),
        "c_extra_field.csv": (GOOD_CSV + "cone,4,20,1,1,0,False,0,3.0,40,False,9\n").encode(),
        "c_placed_nan.csv": row0(placed="nan"),
        "c_placed_inf.csv": row0(placed="inf"),
        "c_placed_negative.csv": row0(placed="-2"),
        "c_placed_text.csv": row0(placed="lots"),
        "c_team_float.csv": row0(team="4.5"),
        "c_team_text.csv": row0(team="abc"),
        "c_team_zero.csv": row0(team="0"),
        "c_team_huge.csv": row0(team="100000"),
        "c_lifetime_negative.csv": row0(lifetime="-1"),
        "c_run_text.csv": row0(run="x"),
        "c_lesioned_maybe.csv": row0(lesioned="maybe"),
        "c_unknown_method.csv": row0(method="cone-9"),
        "c_unknown_env.csv": row0(env="99"),
        "c_shaping_env.csv": row0(env="shape-1"),
        "c_n_lesioned_negative.csv": row0(n_lesioned="-3"),
        "c_max_placeable_float.csv": row0(max_placeable="1e3"),
        "c_team_constructor_maybe.csv": row0(team_constructor="perhaps"),
        "c_nul.csv": GOOD_CSV.replace("cone", "co\x00ne", 1).encode(),
        "c_non_utf8.csv": GOOD_CSV.encode().replace(b"ccga", b"cc\xffga", 1),
        "c_binary.csv": bytes(np.random.default_rng(1).integers(0, 256, 300, dtype=np.uint8)),
        "c_empty.csv": b"",
        "c_header_only.csv": head.encode(),
        "c_missing_column.csv": GOOD_CSV.replace(",placed", ",placd", 1).encode(),
        "c_duplicate_column.csv": GOOD_CSV.replace(",seed,", ",team,", 1).encode(),
        "c_unclosed_quote.csv": (GOOD_CSV + 'cone,"4,20,1,1,0,False,0,3.0,40,False\n').encode(),
        "c_sparse.csv": SPARSE,
    }


GRID_BASE = "methods: [cone]\nenvs: [1]\nteams: [2]\nruns: 1\ntest_lifetimes: 2\n"
GRID_FILES = {
    "g_team_float.yaml": GRID_BASE.replace("teams: [2]", "teams: [4.7]"),
    "g_team_huge.yaml": GRID_BASE.replace("teams: [2]", "teams: [100000]"),
    "g_team_text.yaml": GRID_BASE.replace("teams: [2]", "teams: [a]"),
    "g_team_bool.yaml": GRID_BASE.replace("teams: [2]", "teams: [true]"),
    "g_runs_1e12.yaml": GRID_BASE.replace("runs: 1", "runs: 1000000000000"),
    "g_runs_zero.yaml": GRID_BASE.replace("runs: 1", "runs: 0"),
    "g_runs_float.yaml": GRID_BASE.replace("runs: 1", "runs: 1.5"),
    "g_lifetimes_1e9.yaml": GRID_BASE.replace("test_lifetimes: 2", "test_lifetimes: 1000000000"),
    "g_seed_negative.yaml": GRID_BASE + "seed: -1\n",
    "g_cpus_per_run_1000.yaml": GRID_BASE + "cpus_per_run: 1000\n",
    "g_unknown_key.yaml": GRID_BASE + "colour: red\n",
    "g_unknown_method.yaml": GRID_BASE.replace("[cone]", "[nope]"),
    "g_shaping_env.yaml": GRID_BASE.replace("envs: [1]", "envs: [shape-1]"),
    "g_float_env.yaml": GRID_BASE.replace("envs: [1]", "envs: [1.5]"),
    "g_duplicate_key.yaml": GRID_BASE + "runs: 2\n",
    "g_non_utf8.yaml": GRID_BASE.encode() + b"name: \xff\n",
    "g_empty.yaml": "",
    "g_scalar_root.yaml": "grid\n",
    "g_list_root.yaml": "- cone\n",
    "g_params_iterations.yaml": GRID_BASE + "params: {iterations: 1000000000}\n",
    "g_params_string.yaml": GRID_BASE + "params: {mutation_prob: '0.5'}\n",
    "g_params_unknown.yaml": GRID_BASE + "params: {nope: 1}\n",
    "g_params_not_mapping.yaml": GRID_BASE + "params: [1]\n",
    "g_population_too_big.yaml": GRID_BASE.replace("teams: [2]", "teams: [100]")
    + "params: {genotypes_per_population: 100000}\n",
    "g_too_many_runs.yaml": "methods: [cone, mesp, ccga]\nenvs: [1, 2, 3, 4]\nteams: [2, 3, 4, 5, 6, 7, 8, 9, 10]\n"
    "runs: 1000\n",
    "g_lesion_not_in_grid.yaml": GRID_BASE + "lesion_methods: [ccga]\n",
    "g_shaping_bad.yaml": GRID_BASE + "shaping: 5\n",
}

GRAPH_FILES = {
    "r_duplicate.yaml": "world:\n  ros__parameters: {env: '1'}\nworld:\n  ros__parameters: {env: '2'}\n",
    "r_unknown_section.yaml": "robot_x:\n  ros__parameters: {}\n",
    "r_unknown_parameter.yaml": "world:\n  ros__parameters: {colour: red}\n",
    "r_no_ros_parameters.yaml": "world: {env: '1'}\n",
    "r_empty.yaml": "",
    "r_non_utf8.yaml": b"world:\n  ros__parameters: {env: '\xff'}\n",
    # a file that starts nothing, robots run twice or beyond the team, frame prefixes
    # that would reach every frame id, node names rcl refuses in the child
    "r_no_process.yaml": "/**:\n  ros__parameters: {env: '1'}\n",
    "r_two_controllers.yaml": "world_node:\n  ros__parameters: {robots: 3}\ncontroller_0:\n  ros__parameters: "
                              "{robot_ids: [0, 1]}\ncontroller_1:\n  ros__parameters: {robot_ids: [1, 2]}\n",
    "r_robot_beyond.yaml": "world_node:\n  ros__parameters: {robots: 3}\ncontroller_0:\n  ros__parameters: "
                           "{robot_ids: [0, 5]}\n",
    "r_frame_tab.yaml": "world_node:\n  ros__parameters: {frame_prefix: \"a\\tb/\"}\n",
    "r_frame_slash.yaml": "world_node:\n  ros__parameters: {frame_prefix: /teamA/}\n",
    "r_frame_space.yaml": "world_node:\n  ros__parameters: {frame_prefix: 'team A/'}\n",
    "r_frame_10kb.yaml": "world_node:\n  ros__parameters: {frame_prefix: " + "a" * 10_000 + "/}\n",
    "r_section_space.yaml": "world node:\n  ros__parameters: {robots: 3}\n",
    "r_section_slash.yaml": "world/x:\n  ros__parameters: {robots: 3}\n",
}

PAPER_FILES = {
    "paper_malformed.yaml": "table6: [\n",
    "paper_duplicate.yaml": "table6: {}\ntable6: {}\n",
    "paper_scalar.yaml": "5\n",
    "paper_wrong_shape.yaml": "table6: 5\nspecializations: 5\n",
}
BENCH_FILES = {
    "bench_not_json.json": "{",
    "bench_mapping.json": '{"name": "x"}',
    "bench_list_of_numbers.json": "[1, 2]",
}


def _checkpoint_variants(ck: dict, raw: bytes) -> dict:
    """name -> bytes of a damaged checkpoint (from the sandbox run's good one)."""
    def saved(**changes):
        arrays = {k: v for k, v in ck.items()}
        for k, v in changes.items():
            if v is None:
                arrays.pop(k)
            else:
                arrays[k] = v
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        return buf.getvalue()

    run = json.loads(str(ck["run"]))

    def run_with(**changes):
        r = json.loads(json.dumps(run))
        for k, v in changes.items():
            if k.startswith("params_"):
                r["params"][k[7:]] = v
            elif v is None:
                r.pop(k)
            else:
                r[k] = v
        return saved(run=np.array(json.dumps(r)))

    mid = len(raw) // 2
    pop = ck["a_pop"]
    return {
        "truncated": raw[:mid],
        "bit_flipped": raw[:mid] + bytes(b ^ 0xFF for b in raw[mid:mid + 64]) + raw[mid + 64:],
        "empty": b"",
        "text": b"not a checkpoint\n",
        "no_run": saved(run=None),
        "no_pop": saved(a_pop=None),
        "extra_entry": saved(extra=np.zeros(2)),
        "extra_state": saved(a_zzz=np.zeros(2)),
        "pop_wrong_shape": saved(a_pop=pop[..., :10]),
        "pop_nan": saved(a_pop=np.where(np.arange(pop.size).reshape(pop.shape) == 0, np.nan, pop)),
        "pop_out_of_range": saved(a_pop=pop * 0 + 5.0),
        "pop_text": saved(a_pop=np.array("genes")),
        "best_team_inf": saved(a_best_team=ck["a_best_team"] * np.inf),
        "rng_garbage": saved(a_rng=np.array("{not json")),
        "rng_other_generator": saved(a_rng=np.array(json.dumps({"bit_generator": "MT19937", "state": {}}))),
        "rng_bad_state": saved(a_rng=np.array(json.dumps({"bit_generator": "PCG64", "state": "x"}))),
        "summary_garbage": saved(a_summary=np.array("{")),
        "generation_float": saved(a_generation=np.float64(2.0)),
        "name_other_method": saved(a_name=np.array("mesp")),
        "run_invalid_json": saved(run=np.array("{run")),
        "run_list": saved(run=np.array("[1, 2]")),
        "run_no_method": run_with(method=None),
        "run_unknown_method": run_with(method="cone-9"),
        "run_other_method": run_with(method="ccga"),
        "run_team_mismatch": run_with(team_size=3),
        "run_log_short": run_with(log=run["log"][:1]),
        "run_iterations_1e9": run_with(params_iterations=10**9),
        "run_param_unknown": run_with(params_nope=1),
        "run_param_string": run_with(params_mutation_prob="0.5"),
        "run_generations_1e9": run_with(generations=10**9),
        "run_seed_negative": run_with(seed=-1),
        "run_env_unknown": run_with(env="99"),
        "run_team_text": run_with(team_size="2"),
    }


# ---------------------------------------------------------------- the cases

def _spec_cases() -> list:
    """Every Table 1 flag: above its maximum, and NaN (or a float for a whole number)."""
    out = []
    for key, spec in P.SPECS.items():
        if key == "generations":
            continue
        flag = "--" + key.replace("_", "-")
        high = int(spec.high) + 1 if spec.kind is int else spec.high * 10 + 1
        out.append(("argument", f"{key}_too_high", FRESH + [flag, str(high)], flag))
        out.append(("argument", f"{key}_not_finite", FRESH + [flag, "nan" if spec.kind is float else "2.5"], flag))
    return out


ARGUMENT_CASES = [
    ("argument", "no_command_like_this", ["evolvee"], "evolvee"),
    ("argument", "team_float", FRESH[:-2] + ["--team", "4.7", "--out", "@/new_run"], "--team"),
    ("argument", "team_zero", ["evolve", "--team", "0"], "--team"),
    ("argument", "team_negative", ["evolve", "--team", "-1"], "--team"),
    ("argument", "team_100000", ["evolve", "--team", "100000"], "--team"),
    ("argument", "team_text", ["evolve", "--team", "abc"], "--team"),
    ("argument", "team_exponent", ["evolve", "--team", "1e3"], "--team"),
    ("argument", "team_bool", ["evolve", "--team", "true"], "--team"),
    ("argument", "team_empty", ["evolve", "--team", ""], "--team"),
    ("argument", "workers_1000", ["evolve", "--workers", "1000"], "--workers"),
    ("argument", "workers_zero", ["evolve", "--workers", "0"], "--workers"),
    ("argument", "workers_float", ["evolve", "--workers", "2.5"], "--workers"),
    ("argument", "generations_zero", ["evolve", "--generations", "0"], "--generations"),
    ("argument", "generations_too_many", ["evolve", "--generations", "100001"], "--generations"),
    ("argument", "seed_negative", ["evolve", "--seed", "-1"], "--seed"),
    ("argument", "seed_2_62", ["evolve", "--seed", str(2**62)], "--seed"),
    ("argument", "seed_float", ["evolve", "--seed", "1.5"], "--seed"),
    ("argument", "record_every_negative", ["evolve", "--record-every", "-1"], "--record-every"),
    ("argument", "record_epochs_zero", ["evolve", "--record-epochs", "0"], "--record-epochs"),
    ("argument", "method_unknown", ["evolve", "--method", "cone-9"], "--method"),
    ("argument", "evolve_missing_flags", ["evolve", "--method", "cone"], "--env"),
    ("argument", "env_unknown", FRESH[:3] + ["--env", "99"] + FRESH[5:], "99"),
    ("argument", "shaping_env_wrong_team", FRESH[:3] + ["--env", "shape-1", "--team", "5"] + FRESH[7:], "shape-1"),
    ("argument", "simulate_lifetimes_1e9", SIM + ["--lifetimes", "1000000000"], "--lifetimes"),
    ("argument", "simulate_lifetimes_zero", SIM + ["--lifetimes", "0"], "--lifetimes"),
    ("argument", "simulate_team_100000", ["simulate", "--env", "1", "--team", "100000"], "--team"),
    ("argument", "simulate_too_many_robot_lifetimes", ["simulate", "--env", "1", "--team", "1000", "--lifetimes", "1000"],
     "--lifetimes"),
    ("argument", "simulate_no_team", ["simulate", "--env", "1"], "--team"),
    ("argument", "simulate_epochs_zero", SIM + ["--epochs", "0"], "--epochs"),
    ("argument", "simulate_iterations_1e9", SIM + ["--iterations", "1000000000"], "--iterations"),
    ("argument", "simulate_env_unknown", ["simulate", "--env", "42", "--team", "2"], "42"),
    ("argument", "simulate_seed_negative", SIM + ["--seed", "-4"], "--seed"),
    ("argument", "simulate_controller_missing", SIM + ["--controller", "@/nothing.json"], "nothing.json"),
    ("argument", "test_phase_lifetimes_1e9", ["test-phase", "@/run", "--lifetimes", "1000000000"], "--lifetimes"),
    ("argument", "test_phase_lifetimes_zero", ["test-phase", "@/run", "--lifetimes", "0"], "--lifetimes"),
    ("argument", "test_phase_workers_1000", ["test-phase", "@/run", "--workers", "1000"], "--workers"),
    ("argument", "test_phase_seed_negative", ["test-phase", "@/run", "--seed", "-1"], "--seed"),
    ("argument", "test_phase_no_run", ["test-phase", "@/nothing"], "nothing"),
    ("argument", "test_phase_not_a_run", ["test-phase", "@/adir"], "adir"),
    ("argument", "export_robot_negative", ["export", "@/run", "--robot", "-1"], "--robot"),
    ("argument", "export_robot_missing", ["export", "@/run", "--robot", "5", "--out", "@/r5.json"], "robot 5"),
    ("argument", "export_robot_text", ["export", "@/run", "--robot", "x"], "--robot"),
    ("argument", "export_no_run", ["export", "@/nothing"], "nothing"),
    ("argument", "export_dir_without_team", ["export", "@/adir"], "adir"),
    ("argument", "render_fps_zero", ["render", "@/run/bag", "--gif", "--out", "@/a.gif", "--fps", "0"], "--fps"),
    ("argument", "render_fps_negative", ["render", "@/run/bag", "--gif", "--out", "@/a.gif", "--fps", "-3"], "--fps"),
    ("argument", "render_fps_nan", ["render", "@/run/bag", "--gif", "--out", "@/a.gif", "--fps", "nan"], "--fps"),
    ("argument", "render_fps_inf", ["render", "@/run/bag", "--gif", "--out", "@/a.gif", "--fps", "inf"], "--fps"),
    ("argument", "render_fps_too_high", ["render", "@/run/bag", "--gif", "--out", "@/a.gif", "--fps", "1000"], "--fps"),
    ("argument", "render_every_negative", ["render", "@/run/bag", "--gif", "--out", "@/a.gif", "--every", "-5"], "--every"),
    ("argument", "render_step_negative", ["render", "@/run/bag", "--out", "@/a.png", "--step", "-1"], "--step"),
    ("argument", "render_step_absent", ["render", "@/run/bag", "--out", "@/a.png", "--step", "99999"], "step 99999"),
    ("argument", "render_lifetime_absent", ["render", "@/run/bag", "--out", "@/a.png", "--lifetime", "99"], "lifetime 99"),
    ("argument", "render_topic_absent", ["render", "@/run/bag", "--out", "@/a.png", "--topic", "/nope"], "/nope"),
    ("argument", "render_step_and_gif", ["render", "@/run/bag", "--out", "@/a.gif", "--gif", "--step", "1"], "--step"),
    ("argument", "replay_rate_nan", ["replay", "@/run/bag", "--rate", "nan"], "--rate"),
    ("argument", "replay_rate_zero", ["replay", "@/run/bag", "--rate", "0"], "--rate"),
    ("argument", "replay_rate_negative", ["replay", "@/run/bag", "--rate", "-1"], "--rate"),
    ("argument", "replay_rate_inf", ["replay", "@/run/bag", "--rate", "inf"], "--rate"),
    ("argument", "replay_start_nan", ["replay", "@/run/bag", "--start", "nan"], "--start"),
    ("argument", "replay_start_1e300", ["replay", "@/run/bag", "--start", "1e300"], "--start"),
    ("argument", "replay_start_negative", ["replay", "@/run/bag", "--start", "-1"], "--start"),
    ("argument", "replay_delay_negative", ["replay", "@/run/bag", "--delay", "-1"], "--delay"),
    ("argument", "replay_partial_without_verify", ["replay", "@/run/bag", "--partial"], "--partial"),
    ("argument", "replay_topic_absent", ["replay", "@/run/bag", "--topics", "/nope"], "/nope"),
    ("argument", "graph_domain_negative", ["graph", "--params", "config/graph.yaml", "--domain", "-5"], "--domain"),
    ("argument", "graph_domain_233", ["graph", "--params", "config/graph.yaml", "--domain", "233"], "--domain"),
    ("argument", "graph_domain_text", ["graph", "--params", "config/graph.yaml", "--domain", "x"], "--domain"),
    ("argument", "graph_grace_negative", ["graph", "--params", "config/graph.yaml", "--grace", "-1"], "--grace"),
    ("argument", "graph_grace_nan", ["graph", "--params", "config/graph.yaml", "--grace", "nan"], "--grace"),
    ("argument", "graph_params_missing", ["graph", "--params", "@/nothing.yaml"], "nothing.yaml"),
    ("argument", "graph_only_unknown", ["graph", "--params", "config/graph.yaml", "--only", "nope"], "nope"),
    ("argument", "graph_namespace_10kb", ["graph", "--params", "config/graph.yaml", "--namespace", "a" * 10_000],
     "namespace of 10000 characters"),
    ("argument", "experiment_num_cpus_zero", ["experiment", "--config", "config/experiment_tiny.yaml", "--num-cpus", "0"],
     "--num-cpus"),
    ("argument", "experiment_config_missing", ["experiment", "--config", "@/nothing.yaml"], "nothing.yaml"),
    ("argument", "experiment_config_dir", ["experiment", "--config", "@/adir"], "adir"),
    ("argument", "experiment_config_dev_zero", ["experiment", "--config", "/dev/zero"], "/dev/zero"),
    ("argument", "shape_seed_negative", ["shape", "--out", "@/new_shape", "--seed", "-1"], "--seed"),
    ("argument", "shape_workers_zero", ["shape", "--out", "@/new_shape", "--workers", "0"], "--workers"),
    ("argument", "shape_epochs_zero", ["shape", "--out", "@/new_shape", "--epochs", "0"], "--epochs"),
    ("argument", "demo_generations_zero", ["demo", "--out", "@/new_demo", "--generations", "0"], "--generations"),
    ("argument", "demo_workers_1000", ["demo", "--out", "@/new_demo", "--workers", "1000"], "--workers"),
    ("argument", "demo_seed_negative", ["demo", "--out", "@/new_demo", "--seed", "-1"], "--seed"),
    ("argument", "demo_into_a_users_folder", ["demo", "--out", "@/userdir"], "userdir"),
    ("argument", "report_results_missing", ["report", "@/nothing.csv", "--out", "@/rep"], "nothing.csv"),
    ("argument", "report_bench_missing", ["report", "@/results.csv", "--out", "@/rep", "--bench", "@/nothing.json"],
     "nothing.json"),
    ("argument", "report_paper_missing", ["report", "@/results.csv", "--out", "@/rep", "--paper", "@/nothing.yaml"],
     "nothing.yaml"),
    ("argument", "info_bag_missing", ["info", "@/nothing"], "nothing"),
]

OUTPUT_CASES = [
    ("output path", "evolve_out_proc", FRESH[:-1] + ["/proc/x"], "/proc/x"),
    ("output path", "evolve_out_file", FRESH[:-1] + ["@/afile"], "afile"),
    ("output path", "evolve_out_under_file", FRESH[:-1] + ["@/afile/sub"], "afile"),
    ("output path", "evolve_out_finished_run", FRESH[:-1] + ["@/run"], "--force"),
    ("output path", "simulate_png_proc", SIM + ["--png", "/proc/x.png"], "/proc/x.png"),
    ("output path", "simulate_png_dir", SIM + ["--png", "@/adir"], "adir"),
    ("output path", "simulate_png_under_file", SIM + ["--png", "@/afile/x.png"], "afile"),
    ("output path", "simulate_png_wrong_suffix", SIM + ["--png", "@/x.txt"], "x.txt"),
    ("output path", "export_out_dir", ["export", "@/run", "--out", "@/adir"], "adir"),
    ("output path", "export_out_proc", ["export", "@/run", "--out", "/proc/x.json"], "/proc/x.json"),
    ("output path", "export_out_wrong_suffix", ["export", "@/run", "--out", "@/x.txt"], "x.txt"),
    ("output path", "render_out_proc", ["render", "@/run/bag", "--out", "/proc/x.png"], "/proc/x.png"),
    ("output path", "render_out_dir", ["render", "@/run/bag", "--out", "@/adir"], "adir"),
    ("output path", "render_out_wrong_suffix", ["render", "@/run/bag", "--out", "@/x.jpg"], "x.jpg"),
    ("output path", "render_gif_to_png", ["render", "@/run/bag", "--gif", "--out", "@/x.png"], "x.png"),
    ("output path", "test_phase_out_file", ["test-phase", "@/run", "--lifetimes", "2", "--out", "@/afile"], "afile"),
    ("output path", "test_phase_out_proc", ["test-phase", "@/run", "--lifetimes", "2", "--out", "/proc/x"], "/proc/x"),
    ("output path", "experiment_out_file", ["experiment", "--config", "config/experiment_tiny.yaml", "--out", "@/afile"],
     "afile"),
    ("output path", "experiment_out_proc", ["experiment", "--config", "config/experiment_tiny.yaml", "--out", "/proc/x"],
     "/proc/x"),
    ("output path", "report_out_file", ["report", "@/results.csv", "--out", "@/afile"], "afile"),
    ("output path", "report_out_proc", ["report", "@/results.csv", "--out", "/proc/x"], "/proc/x"),
    ("output path", "shape_out_file", ["shape", "--out", "@/afile"], "afile"),
    ("output path", "shape_out_proc", ["shape", "--out", "/proc/x"], "/proc/x"),
    ("output path", "demo_out_file", ["demo", "--out", "@/afile"], "afile"),
    ("output path", "demo_out_proc", ["demo", "--out", "/proc/x"], "/proc/x"),
]

RESUME_CASES = [
    ("resume", "contradicting_team", ["evolve", "--resume", "@/run", "--team", "8"], "--team"),
    ("resume", "contradicting_method", ["evolve", "--resume", "@/run", "--method", "ccga"], "--method"),
    ("resume", "contradicting_env", ["evolve", "--resume", "@/run", "--env", "2"], "--env"),
    ("resume", "contradicting_seed", ["evolve", "--resume", "@/run", "--seed", "9"], "--seed"),
    ("resume", "contradicting_parameter", ["evolve", "--resume", "@/run", "--mutation-prob", "0.1"], "mutation_prob"),
    ("resume", "contradicting_params_file", ["evolve", "--resume", "@/run", "--params", "@/epochs3.yaml"], "epochs"),
    ("resume", "shaped", ["evolve", "--resume", "@/run", "--shaped", "@/run/best_team.json"], "--shaped"),
    ("resume", "other_out", ["evolve", "--resume", "@/run", "--out", "@/adir"], "--out"),
    ("resume", "force", ["evolve", "--resume", "@/run", "--force"], "--force"),
    ("resume", "record_every", ["evolve", "--resume", "@/run", "--record-every", "5"], "--record-every"),
    ("resume", "record_epochs", ["evolve", "--resume", "@/run", "--record-epochs", "3"], "--record-epochs"),
    ("resume", "fewer_generations", ["evolve", "--resume", "@/run", "--generations", "1"], "--generations"),
    ("resume", "no_such_dir", ["evolve", "--resume", "@/nothing"], "nothing"),
    ("resume", "dir_without_checkpoint", ["evolve", "--resume", "@/adir"], "adir"),
    ("resume", "damaged_recording_settings", ["evolve", "--resume", "@/run_bad_settings"], "recording.json"),
]

BAG_CASES = [
    ("bag", "noise_info", ["info", "@/bags/noise.mcap"], "noise.mcap"),
    ("bag", "noise_info_partial", ["info", "--partial", "@/bags/noise.mcap"], "noise.mcap"),
    ("bag", "noise_verify_partial", ["replay", "--verify", "--partial", "@/bags/noise.mcap"], "noise.mcap"),
    ("bag", "noise_render", ["render", "@/bags/noise.mcap", "--out", "@/r.png"], "noise.mcap"),
    ("bag", "magic_only_partial", ["info", "--partial", "@/bags/magic.mcap"], "magic.mcap"),
    ("bag", "listed_file_missing_info", ["info", "@/bags/listed_missing"], "metadata.yaml"),
    ("bag", "listed_file_missing_verify", ["replay", "--verify", "@/bags/listed_missing"], "metadata.yaml"),
    ("bag", "listed_outside", ["info", "@/bags/listed_outside"], "metadata.yaml"),
    ("bag", "metadata_malformed", ["info", "@/bags/bad_metadata"], "metadata.yaml"),
    ("bag", "truncated_info", ["info", "@/bags/truncated.mcap"], "truncated.mcap"),
    ("bag", "truncated_verify", ["replay", "--verify", "@/bags/truncated.mcap"], "truncated.mcap"),
    ("bag", "truncated_render", ["render", "@/bags/truncated.mcap", "--out", "@/r.png"], "truncated.mcap"),
    ("bag", "truncated_replay", ["replay", "@/bags/truncated.mcap"], "truncated.mcap"),
    ("bag", "text_file", ["info", "@/bags/text.mcap"], "text.mcap"),
    ("bag", "empty_file", ["info", "@/bags/empty.mcap"], "empty.mcap"),
    ("bag", "empty_dir", ["info", "@/bags/emptydir"], "emptydir"),
    ("bag", "not_an_evolution_bag", ["replay", "--verify", "@/bags/plain"], "/gacc/run"),
]


def _file_cases() -> list:
    out = []
    for name in PARAMS_FILES:
        out.append(("parameter file", f"evolve_{name}", FRESH + ["--params", f"@/{name}"], name))
        out.append(("parameter file", f"simulate_{name}", SIM + ["--params", f"@/{name}"], name))
    for name in _weights_variants({"format": "", "weights": [[[0.0] * 24] * 4] * 2, "meta": {}, "network": {}}):
        out.append(("weights file", f"simulate_{name}", SIM + ["--controller", f"@/{name}"], name))
        out.append(("weights file", f"export_{name}", ["export", f"@/{name}", "--out", "@/exported.json"], name))
    for name in _csv_variants():
        out.append(("results table", name, ["report", f"@/{name}", "--out", "@/rep"], name))
    for name in GRID_FILES:
        out.append(("experiment config", name, ["experiment", "--config", f"@/{name}", "--out", "@/exp"], name))
    for name in GRAPH_FILES:
        out.append(("graph params file", name, ["graph", "--params", f"@/{name}"], name))
    for name in PAPER_FILES:
        out.append(("report input", name, ["report", "@/results.csv", "--out", "@/rep", "--paper", f"@/{name}"], name))
    for name in BENCH_FILES:
        out.append(("report input", name, ["report", "@/results.csv", "--out", "@/rep", "--bench", f"@/{name}"], name))
    return out


CHECKPOINT_NAMES = ["truncated", "bit_flipped", "empty", "text", "no_run", "no_pop", "extra_entry", "extra_state",
                    "pop_wrong_shape", "pop_nan", "pop_out_of_range", "pop_text", "best_team_inf", "rng_garbage",
                    "rng_other_generator", "rng_bad_state", "summary_garbage", "generation_float",
                    "name_other_method", "run_invalid_json", "run_list", "run_no_method", "run_unknown_method",
                    "run_other_method", "run_team_mismatch", "run_log_short", "run_iterations_1e9",
                    "run_param_unknown", "run_param_string", "run_generations_1e9", "run_seed_negative",
                    "run_env_unknown", "run_team_text"]
CHECKPOINT_CASES = ([("checkpoint", f"resume_ck_{n}", ["evolve", "--resume", f"@/ck_{n}"], f"ck_{n}")
                     for n in CHECKPOINT_NAMES]
                    + [("checkpoint", f"test_phase_ck_{n}", ["test-phase", f"@/ck_{n}", "--lifetimes", "2"], f"ck_{n}")
                       for n in CHECKPOINT_NAMES])

CASES = (ARGUMENT_CASES + _spec_cases() + OUTPUT_CASES + RESUME_CASES + BAG_CASES + _file_cases()
         + CHECKPOINT_CASES)


# ---------------------------------------------------------------- the sandbox

def _write(path: Path, content) -> None:
    if content is SPARSE:
        with open(path, "wb") as fh:
            fh.truncate(70 << 20)
    elif content is FIFO:
        os.mkfifo(path)
    else:
        path.write_bytes(content.encode() if isinstance(content, str) else content)


def _bags(folder: Path, good_bag: Path) -> None:
    folder.mkdir()
    mcap = next(good_bag.glob("*.mcap")).read_bytes()
    (folder / "noise.mcap").write_bytes(mcap[:8] + bytes(np.random.default_rng(2).integers(0, 256, 4000, dtype=np.uint8)))
    (folder / "magic.mcap").write_bytes(mcap[:8])
    (folder / "truncated.mcap").write_bytes(mcap[: len(mcap) // 2])
    (folder / "text.mcap").write_text("not a bag\n")
    (folder / "empty.mcap").write_bytes(b"")
    (folder / "emptydir").mkdir()
    for name, listed in (("listed_missing", "gone_0.mcap"), ("listed_outside", "../noise.mcap")):
        d = folder / name
        d.mkdir()
        (d / "other_0.mcap").write_bytes(mcap)  # a complete .mcap that must not stand in for the listed one
        (d / "metadata.yaml").write_text(f"rosbag2_bagfile_information:\n  relative_file_paths: [{listed}]\n")
    d = folder / "bad_metadata"
    d.mkdir()
    (d / "x_0.mcap").write_bytes(mcap)
    (d / "metadata.yaml").write_text("rosbag2_bagfile_information: [\n")
    from gacc_ros.io.bag_writer import BagWriter
    from std_msgs.msg import String

    with BagWriter(folder / "plain") as bag:
        bag.add_topic("/chatter", "std_msgs/msg/String")
        bag.write("/chatter", String(data="hello"), 1)


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory, ros_workspace):
    s = tmp_path_factory.mktemp("hostile")
    assert main(["evolve", *RUN_ARGS, "--out", str(s / "run")]) == 0
    (s / "afile").write_text("a plain file\n")
    (s / "adir").mkdir()
    (s / "userdir").mkdir()
    (s / "userdir" / "notes.txt").write_text("mine\n")
    (s / "epochs3.yaml").write_text("epochs: 3\n")
    (s / "results.csv").write_text(GOOD_CSV)
    for files in (PARAMS_FILES, _csv_variants(), GRID_FILES, GRAPH_FILES, PAPER_FILES, BENCH_FILES,
                  _weights_variants(json.loads((s / "run" / "best_team.json").read_text()))):
        for name, content in files.items():
            _write(s / name, content)
    raw = (s / "run" / "checkpoint.npz").read_bytes()
    with np.load(s / "run" / "checkpoint.npz") as data:
        ck = {k: data[k] for k in data.files}
    variants = _checkpoint_variants(ck, raw)
    assert sorted(variants) == sorted(CHECKPOINT_NAMES)
    for name, content in variants.items():
        d = s / f"ck_{name}"
        d.mkdir()
        shutil.copy(s / "run" / "best_team.json", d)
        (d / "checkpoint.npz").write_bytes(content)
    shutil.copytree(s / "run", s / "run_bad_settings")
    (s / "run_bad_settings" / "recording.json").write_text('{"bag": "yes"}')
    _bags(s / "bags", s / "run" / "bag")
    return s


def snapshot(root: Path) -> dict:
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            st = os.lstat(p)
            out[str(p.relative_to(root))] = (st.st_size, st.st_mtime_ns, st.st_ino)
    return out


def test_at_least_200_distinct_bad_inputs():
    ids = [c[1] for c in CASES]
    assert len(set(ids)) == len(ids), "case ids repeat"
    assert len({tuple(c[2]) for c in CASES}) == len(CASES), "two cases give the same command line"
    assert len(CASES) >= 200


@pytest.mark.parametrize("boundary,name,argv,needle", CASES, ids=[f"{c[0]}:{c[1]}" for c in CASES])
def test_bad_input_is_refused_in_one_line(sandbox, capsys, monkeypatch, tmp_path, boundary, name, argv, needle):
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "crash-logs"))
    argv = [a.replace("@", str(sandbox)) if a.startswith("@/") else a for a in argv]
    needle = needle.replace("@", str(sandbox))
    before = snapshot(sandbox)
    rc = main(argv)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, f"exit {rc}: {err}"
    assert len(lines) == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert needle in lines[0], f"{needle!r} not named in: {lines[0]}"
    assert not (tmp_path / "crash-logs").exists()
    assert snapshot(sandbox) == before, "a refused command changed the sandbox"


def test_an_unexpected_error_is_one_line_and_a_log_file(sandbox, capsys, monkeypatch, tmp_path):
    import gacc_ros.cli.info as info

    def broken(*a, **k):
        return 1 / 0

    monkeypatch.setattr(info, "bag_info", broken)
    monkeypatch.setenv("GACC_LOG_DIR", str(tmp_path / "logs"))
    rc = main(["info", str(sandbox / "run" / "bag")])
    lines = capsys.readouterr().err.strip().splitlines()
    assert rc == 1 and len(lines) == 1, lines
    assert lines[0].startswith("gacc info: internal error: ZeroDivisionError: division by zero (traceback in ")
    log = Path(lines[0].rsplit("traceback in ", 1)[1].rstrip(")"))
    assert log.parent == tmp_path / "logs" and "Traceback" in log.read_text() and "1 / 0" in log.read_text()

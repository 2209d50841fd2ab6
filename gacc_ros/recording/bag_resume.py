"""Continuing an evolution's recording after a kill, so the bags agree with the checkpoint.

EvolutionRecorder writes each generation as one chunk and flushes it, and the run loop records
a generation before it checkpoints it: after any kill, the run's bags (DIR/bag, DIR/bag_2, ...)
hold every checkpointed generation whole, plus at most the one after. On resume, `resumed_hook`
skips the generations the bags already hold and sets the recorder's sim clock and best-so-far
to exactly the values the uninterrupted run had there, so the bags together hold each
generation once, message for message as an uninterrupted run writes them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from gacc_ros.errors import GaccError
from gacc_ros.evolution.rundir import RECORDING, check_version
from gacc_ros.io.atomic import write_atomic
from gacc_ros.io.bag_reader import read_messages
from gacc_ros.interface.topics import LIFETIME, SUMMARY



def bag_dirs(run_dir) -> list[Path]:
    """DIR/bag, DIR/bag_2, ... in the order the sessions wrote them."""
    run_dir = Path(run_dir)
    found = [(1, run_dir / "bag")] if (run_dir / "bag").is_dir() else []
    for p in run_dir.glob("bag_*"):
        if p.is_dir() and p.name[4:].isdigit():
            found.append((int(p.name[4:]), p))
    return [p for _, p in sorted(found)]


def recorded_generations(run_dir, shift: int = 0) -> set[int]:
    """Generations whose summary (the last message of a generation) is in one of the bags;
    `shift` is added to bags written numbering generations from 0 (checkpoint.renumber)."""
    return held_generations(run_dir, shift)[0]


def held_generations(run_dir, shift: int = 0) -> tuple[set[int], set[int]]:
    """(generations whose summary is in the bags, generations whose showcase lifetime is)."""
    done: set[int] = set()
    shown: set[int] = set()
    for bag in bag_dirs(run_dir):
        try:
            for topic, _, _, msg in read_messages(bag, topics=[SUMMARY, LIFETIME], allow_truncated=True):
                (done if topic == SUMMARY else shown).add(int(msg.generation) + shift)
        except GaccError:
            continue  # nothing readable in it: it holds no whole generation
    return done, shown & done  # a lifetime without its generation's summary was cut off by a kill


SETTINGS_VERSION = 1  # of recording.json; a file without the field was written before it, as version 1
SETTINGS_KEYS = ("bag", "record_every", "record_epochs")
OPTIONAL_KEYS = ("record_last",)  # written only when set, so earlier files read as they were


def save_settings(run_dir, settings: dict) -> None:
    doc = {"format_version": SETTINGS_VERSION, **{k: settings[k] for k in SETTINGS_KEYS},
           **{k: settings[k] for k in OPTIONAL_KEYS if settings.get(k)}}
    write_atomic(Path(run_dir) / RECORDING, json.dumps(doc, sort_keys=True) + "\n")


def load_settings(run_dir) -> dict | None:
    """The recording settings of DIR/recording.json (bag, record_every, record_epochs), None
    if there is none; a damaged file or another version is refused in one line."""
    path = Path(run_dir) / RECORDING
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError, UnicodeDecodeError, RecursionError):
        data = None
    if not isinstance(data, dict):
        raise GaccError(f"{path}: damaged recording settings (not a JSON object)")
    check_version(data, str(path), "recording settings", (SETTINGS_VERSION,))
    data.pop("format_version", None)
    ok = set(data) - set(OPTIONAL_KEYS) == set(SETTINGS_KEYS) and isinstance(data["bag"], bool) and all(
        isinstance(data.get(k, False), bool) for k in OPTIONAL_KEYS) and all(
        isinstance(data[k], int) and not isinstance(data[k], bool) and data[k] >= 0
        for k in ("record_every", "record_epochs"))
    if not ok:
        raise GaccError(f"{path}: damaged recording settings (expected bag, record_every, record_epochs)")
    return data


def clock_after(recorder, generations: int, held: tuple[set[int], set[int]] = (set(), set())) -> float:
    """The recorder's sim clock after `generations` generations, by the same float additions.
    `held` (held_generations): where the bags hold a generation, whether it was showcased is
    what they hold (a session's last generation was, with record_last, whatever the target now)."""
    dt = recorder.params["iteration_dt"]
    life = (recorder.lifetime_params["iterations"] + 1) * recorder.lifetime_params["iteration_dt"]
    done, shown = held
    clock = 0.0
    for g in range(1, generations + 1):
        if g in shown or (g not in done and recorder.showcased(g)):
            for _ in range(recorder.lifetime_params["epochs"]):
                clock += life
        clock += dt
    return clock


def resumed_hook(recorder, run_dir, log: list[dict], shift: int = 0):
    """The on_generation hook of a resumed run: skip what the bags hold, record the rest."""
    held = held_generations(run_dir, shift)
    done = held[0]
    start = len(log)
    recorder.best_so_far = max([-math.inf] + [float(s["best"]) for s in log])
    recorder.clock = clock_after(recorder, start, held)

    def hook(generation: int, summary: dict, best_team, result) -> None:
        if generation in done:
            recorder.best_so_far = max(recorder.best_so_far, float(summary["best"]))
            recorder.clock = clock_after(recorder, generation, held)
            return
        recorder.on_generation(generation, summary, best_team, result)

    return hook

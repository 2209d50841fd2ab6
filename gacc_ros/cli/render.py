"""`gacc render BAG --out FILE [--step K | --gif]`: draw a recorded lifetime.

Reads the WorldState messages of one recorded epoch, from a `gacc evolve` bag or a graph
manager's: the fittest one (the most blocks placed at its end) unless --lifetime picks another,
in recording order. Writes a PNG of one step (default: the last) or, with --gif, an animated
GIF of the whole lifetime (its last frame the last step), showing progress while it renders.
"""

from __future__ import annotations

import sys
from pathlib import Path

from gacc_ros.errors import BagError, GaccError
from gacc_ros.io.bag_reader import bag_info, read_messages
from gacc_ros.cli._args import add_force, check_replacing, integer, real
from gacc_ros.validation.files import check_out_file


def register(subparsers) -> None:
    p = subparsers.add_parser("render", help="draw a recorded lifetime as a PNG or animated GIF",
                              description=__doc__)
    p.add_argument("bag", help="bag directory (with metadata.yaml) or .mcap file")
    p.add_argument("--out", required=True, type=Path, help="output .png (or .gif with --gif)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--step", type=integer(0), default=None, metavar="K", help="step to draw (default: last)")
    mode.add_argument("--gif", action="store_true", help="animate the whole lifetime")
    p.add_argument("--lifetime", type=integer(0), default=None, metavar="N",
                   help="which recorded lifetime (0-based, in recording order; default: the fittest)")
    p.add_argument("--topic", default=None, help="WorldState topic (default: the only one)")
    p.add_argument("--every", type=integer(0), default=0, metavar="E",
                   help="GIF: draw every E-th step (default: at most 200 frames)")
    p.add_argument("--fps", type=real(0.0, 100.0, open_low=True), default=10.0,
                   help="GIF frames per second, in (0, 100] (default 10)")
    add_force(p)
    p.set_defaults(func=run)


def world_topic(bag, topic: str | None) -> str:
    info = bag_info(bag)
    if topic:
        if topic not in info.topics:
            raise BagError(f"{bag}: no topic {topic}")
        return topic
    found = [t.name for t in info.topics.values() if t.type_name.endswith("/WorldState")]
    if not found:
        raise BagError(f"{bag}: no WorldState topic to render (topics: {', '.join(sorted(info.topics))})")
    if len(found) > 1:
        raise GaccError(f"{bag}: several WorldState topics ({', '.join(found)}); choose one with --topic")
    return found[0]


def _epochs(bag, topic: str):
    """(index, world states) of each recorded epoch on ``topic``, in recording order. An epoch
    ends where (env, seed, epoch) changes or the step goes back: the graph's lifetimes of one
    generation share their seed (common random numbers), so the key alone cannot tell them apart."""
    from gacc_ros.analysis.render import world_state_from_msg

    count, last, states = 0, None, []
    for _, _, _, msg in read_messages(bag, topics=[topic]):
        key = (str(msg.env), int(msg.seed), int(msg.epoch), int(msg.step))
        if last is not None and (key[:3] != last[:3] or key[3] <= last[3]):
            yield count, states
            count, states = count + 1, []
        last = key
        states.append(world_state_from_msg(msg))
    if states:
        yield count, states


def lifetime_states(bag, topic: str, index: int) -> list[dict]:
    """The world states of the ``index``-th recorded epoch on ``topic``."""
    return pick_lifetime(bag, topic, index)[0]


def pick_lifetime(bag, topic: str, index: int | None) -> tuple[list[dict], int, int | None]:
    """(states, index, epochs recorded or None: not read to the end) of the ``index``-th
    recorded epoch on ``topic``, or with
    index None of the fittest one (the most blocks placed at its end; the latest of equals)."""
    chosen, seen = None, 0
    for k, states in _epochs(bag, topic):
        seen = k + 1
        if index is None:
            if chosen is None or states[-1]["fitness"] >= chosen[1][-1]["fitness"]:
                chosen = (k, states)
        elif k == index:
            return states, k, None  # the rest of the bag is not read
    if chosen is None:
        raise BagError(f"{bag}: no lifetime {index} on {topic} (it records {seen})")
    return chosen[1], chosen[0], seen


def assembly_rule(bag) -> int | None:
    """The assembly rule a recorded run used (its /gacc/run settings), None where the bag has none."""
    import json

    from gacc_ros.interface.topics import RUN

    if RUN not in bag_info(bag).topics:
        return None
    for _, _, _, msg in read_messages(bag, topics=[RUN]):
        try:
            return int(json.loads(msg.data)["params"]["assembly_rule"])
        except (ValueError, KeyError, TypeError):
            return None
    return None


def _generations(bag) -> dict[int, int]:
    """seed -> generation of the bag's recorded lifetimes (LifetimeResult), where it has them."""
    from gacc_ros.interface.topics import LIFETIME

    if LIFETIME not in bag_info(bag).topics:
        return {}
    return {int(m.seed): int(m.generation) for _, _, _, m in read_messages(bag, topics=[LIFETIME])}


def describe(bag, states: list[dict], index: int, count: int, asked: bool) -> str:
    """The title's first line: which recorded lifetime is drawn, its generation, and why."""
    gen = _generations(bag).get(int(states[0].get("seed", -1)))
    who = f"generation {gen}'s fittest team" if gen is not None else "a recorded team"
    why = (f"recorded lifetime {index}, as asked" if asked else
           f"the fittest of the {count} recorded lifetime(s), {states[-1]['fitness']:g} placed")
    return f"{who} ({why})"  # a picture's title: the command's hints go to the terminal


def _progress(done: int, total: int) -> None:
    tty = sys.stderr.isatty()
    if tty or done == total or done % max(1, total // 10) == 0:
        print(f"gacc render: frame {done}/{total}", end="\r" if tty and done < total else "\n",
              file=sys.stderr, flush=True)


def run(args) -> int:
    from gacc_ros.analysis.render import render_gif, render_png

    if not args.gif and args.out.suffix.lower() == ".gif":
        raise GaccError(f"--out {args.out}: an animated GIF needs --gif (without it, render draws one step as a .png)")
    check_out_file(args.out, "--out", (".gif",) if args.gif else (".png",))
    check_replacing([args.out], args.force)
    topic = world_topic(args.bag, args.topic)
    states, index, count = pick_lifetime(args.bag, topic, args.lifetime)
    rule = assembly_rule(args.bag)
    states = [{**s, "assembly_rule": rule} for s in states] if rule is not None else states
    title = describe(args.bag, states, index, count, args.lifetime is not None)
    if args.gif:
        every = args.every if args.every > 0 else max(1, -(-len(states) // 200))
        frames = states[::every]
        if frames[-1] is not states[-1]:
            frames.append(states[-1])  # the last frame is the lifetime's real last step
        print(f"gacc render: {len(frames)} frames of recorded lifetime {index} (steps {states[0]['step']}.."
              f"{states[-1]['step']}, every {every})", file=sys.stderr, flush=True)
        n = render_gif(frames, args.out, fps=args.fps, title=title, on_frame=_progress)
        print(f"gacc render: wrote {args.out} ({n} frames, steps {frames[0]['step']}..{frames[-1]['step']} every {every}; "
              f"{title})")
        return 0
    if args.step is None:
        state = states[-1]
    else:
        match = [s for s in states if s["step"] == args.step]
        if not match:
            raise GaccError(f"{args.bag}: no step {args.step} in lifetime {index} "
                            f"(steps {states[0]['step']}..{states[-1]['step']})")
        state = match[0]
    render_png(state, args.out, title=title)
    print(f"gacc render: wrote {args.out} (step {state['step']}; {title})")
    if args.lifetime is None and count and count > 1:
        print(f"gacc render: --lifetime N (0..{count - 1}) draws another recorded lifetime")
    return 0

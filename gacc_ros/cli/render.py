"""`gacc render BAG --out FILE [--step K | --gif]`: draw a recorded lifetime.

Reads the WorldState messages of one recorded epoch (--lifetime picks which, in recording
order), from a `gacc evolve` bag or a graph manager's and writes a PNG of one step (default: the last) or, with --gif,
an animated GIF of the whole lifetime.
"""

from __future__ import annotations

from pathlib import Path

from gacc_ros.errors import BagError, GaccError
from gacc_ros.io.bag_reader import bag_info, read_messages
from gacc_ros.cli._args import integer, real
from gacc_ros.validation.files import check_out_file


def register(subparsers) -> None:
    p = subparsers.add_parser("render", help="draw a recorded lifetime as a PNG or animated GIF",
                              description=__doc__)
    p.add_argument("bag", help="bag directory (with metadata.yaml) or .mcap file")
    p.add_argument("--out", required=True, type=Path, help="output .png (or .gif with --gif)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--step", type=integer(0), default=None, metavar="K", help="step to draw (default: last)")
    mode.add_argument("--gif", action="store_true", help="animate the whole lifetime")
    p.add_argument("--lifetime", type=integer(0), default=0, metavar="N",
                   help="which recorded lifetime (0-based, in recording order; default 0)")
    p.add_argument("--topic", default=None, help="WorldState topic (default: the only one)")
    p.add_argument("--every", type=integer(0), default=0, metavar="E",
                   help="GIF: draw every E-th step (default: at most 200 frames)")
    p.add_argument("--fps", type=real(0.0, 100.0, open_low=True), default=10.0,
                   help="GIF frames per second, in (0, 100] (default 10)")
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


def lifetime_states(bag, topic: str, index: int) -> list[dict]:
    """World states of the ``index``-th recorded epoch on ``topic``, as dicts. An epoch ends
    where (env, seed, epoch) changes or the step goes back: the graph's lifetimes of one
    generation share their seed (common random numbers), so the key alone cannot tell them apart."""
    from gacc_ros.analysis.render import world_state_from_msg

    count, last = 0, None
    states: list[dict] = []
    for _, _, _, msg in read_messages(bag, topics=[topic]):
        key = (str(msg.env), int(msg.seed), int(msg.epoch), int(msg.step))
        if last is not None and (key[:3] != last[:3] or key[3] <= last[3]):
            count += 1
        last = key
        if count == index:
            states.append(world_state_from_msg(msg))
        elif count > index:
            break  # past the wanted lifetime
    if not states:
        raise BagError(f"{bag}: no lifetime {index} on {topic} (it records {count + (last is not None)})")
    return states


def run(args) -> int:
    from gacc_ros.analysis.render import render_gif, render_png

    check_out_file(args.out, "--out", (".gif",) if args.gif else (".png",))
    topic = world_topic(args.bag, args.topic)
    states = lifetime_states(args.bag, topic, args.lifetime)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    if args.gif:
        every = args.every if args.every > 0 else max(1, -(-len(states) // 200))
        frames = render_gif(states[::every], args.out, fps=args.fps)
        print(f"gacc render: wrote {args.out} ({frames} frames, steps {states[0]['step']}"
              f"..{states[-1]['step']} every {every})")
        return 0
    if args.step is None:
        state = states[-1]
    else:
        match = [s for s in states if s["step"] == args.step]
        if not match:
            raise GaccError(f"{args.bag}: no step {args.step} in lifetime {args.lifetime} "
                            f"(steps {states[0]['step']}..{states[-1]['step']})")
        state = match[0]
    render_png(state, args.out)
    print(f"gacc render: wrote {args.out} (step {state['step']})")
    return 0

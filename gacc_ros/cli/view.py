"""`gacc view BAG`: play a recorded bag to Foxglove over WebSocket, without ROS (docs/view.md).

    gacc view runs/demo/bag                     # then in Foxglove: Open connection, ws://localhost:8765
    gacc view bags/sample --rate 5 --loop --port 0

Every topic of the bag becomes a channel with its ros2msg schema (sensors, commands, world
states, markers, generation summaries, ...), and each world state is drawn as a SceneUpdate on
/world/scene (robots, blocks by type, the zone, the structures). Playback starts when a viewer
subscribes (--no-wait: at once) and keeps the bag's timing divided by --rate.
`gacc replay --live BAG` does the same. Ctrl-C stops it.
"""

from __future__ import annotations

import argparse

from gacc_ros.cli import _live
from gacc_ros.cli._args import bag_after_list, real

MAX_START_S = 1e9


def register(subparsers) -> None:
    p = subparsers.add_parser("view", help="play a bag to Foxglove over WebSocket (no ROS needed)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("bag", nargs="?", help="bag directory (with metadata.yaml) or .mcap file")
    p.add_argument("--rate", type=real(0.0, 1e6, open_low=True), default=1.0,
                   help="playback speed factor, in (0, 1e6] (default 1)")
    add_playback_flags(p)
    _live.add_flags(p)
    bag_after_list(p, "bag", "topics")  # `--topics A B BAG` as well as `BAG --topics A B`
    p.set_defaults(func=run)


def add_playback_flags(p, timing: bool = True) -> None:
    """--loop and --no-wait; with timing also --start and --topics (gacc replay has its own)."""
    if timing:
        _timing_flags(p)
    p.add_argument("--loop", action="store_true", help="play the bag again and again until Ctrl-C")
    p.add_argument("--no-wait", action="store_true", help="start playing before a viewer connects")


def _timing_flags(p) -> None:
    p.add_argument("--start", type=real(0.0, MAX_START_S), default=0.0, metavar="S",
                   help="skip the first S seconds of the bag")
    p.add_argument("--topics", nargs="+", default=None, metavar="T", help="play only these topics")


def play(args, command: str) -> int:
    """Check the bag, start the view, play (shared with `gacc replay --live`)."""
    from gacc_ros.view.player import bag_topics, check_playback, play_bag

    bag_topics(args.bag)  # a bad bag is one line before any port is taken
    check_playback(args.bag, args.topics, args.start)
    view = _live.start(args, command)
    try:
        def waiting():
            if not args.no_wait:
                print(f"gacc {command}: waiting for a viewer to subscribe (Ctrl-C to stop)", flush=True)

        count = play_bag(view, args.bag, rate=args.rate, start_s=args.start, topics=args.topics, loop=args.loop,
                         wait_for_viewer=not args.no_wait, on_start=waiting)
    finally:
        view.close()
    print(f"gacc {command}: played {count} messages ({view.scenes} scene updates) from {args.bag}")
    return 0


def run(args) -> int:
    return play(args, "view")

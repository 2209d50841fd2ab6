"""`gacc replay BAG [--rate R] [--start S] [--topics T ...]`: re-publish a bag with its
recorded timing, like `ros2 bag play`; `gacc replay --verify BAG` re-simulates its lifetimes;
`gacc replay --live BAG [--port P]` plays it to Foxglove over WebSocket instead, without ROS
(the same as `gacc view BAG`, docs/view.md).

Messages are published as the recorded CDR bytes (no decode/encode round trip), each topic
with the QoS its original publisher offered.
"""

from __future__ import annotations

import sys

from gacc_ros.cli import _live, view
from gacc_ros.cli._args import bag_after_list, real
from gacc_ros.errors import GaccError

MAX_START_S = 1e9  # bag times are int64 nanoseconds: about 292 years


def register(subparsers) -> None:
    p = subparsers.add_parser("replay", help="re-publish a recorded bag (or --verify it)",
                              description=__doc__)
    p.add_argument("bag", nargs="?", help="bag directory (with metadata.yaml) or .mcap file")
    p.add_argument("--rate", type=real(0.0, 1e6, open_low=True), default=1.0,
                   help="playback speed factor, in (0, 1e6] (default 1)")
    p.add_argument("--start", type=real(0.0, MAX_START_S), default=0.0, metavar="S",
                   help="skip the first S seconds of the bag")
    p.add_argument("--topics", nargs="+", default=None, metavar="T", help="replay only these topics")
    p.add_argument("--delay", type=real(0.0, 60.0), default=0.5, metavar="D",
                   help="seconds to wait after creating publishers, for discovery (default 0.5)")
    p.add_argument("--by-bag-schema", action="store_true",
                   help="republish topics whose recorded type differs from the installed one (their type hashes "
                        "differ) decoded by the bag's own definitions, as the installed type (a field the bag "
                        "lacks keeps its default); without it such a bag is refused")
    p.add_argument("--verify", action="store_true",
                   help="re-simulate every recorded lifetime and check the trajectories match")
    p.add_argument("--partial", action="store_true",
                   help="with --verify: accept a truncated bag (killed recorder) and verify its complete chunks")
    p.add_argument("--live", action="store_true",
                   help="play to the live view (Foxglove WebSocket) instead of ROS topics, as `gacc view`")
    view.add_playback_flags(p, timing=False)
    _live.add_flags(p)
    bag_after_list(p, "bag", "topics")  # `--topics A B BAG` as well as `BAG --topics A B`
    p.set_defaults(func=run)


def run(args) -> int:
    if args.verify and args.live:
        raise GaccError("--verify re-simulates a bag; it cannot be combined with --live")
    if args.verify:
        from gacc_ros.recording.verify import verify_bag

        ok, message = verify_bag(args.bag, allow_truncated=args.partial,
                                 progress=lambda line: print(f"gacc replay --verify: {line}", file=sys.stderr, flush=True))
        print(f"gacc replay --verify: {'OK' if ok else 'MISMATCH'}: {message}",
              file=sys.stdout if ok else sys.stderr)
        return 0 if ok else 1
    if args.partial:
        raise GaccError("--partial applies to --verify only; a replay needs a complete bag")
    if args.live:
        return view.play(args, "replay")
    if args.loop or args.no_wait:
        raise GaccError("--loop and --no-wait apply to --live only")
    from gacc_ros.nodes.bag_player import replay

    count, n_topics, wall = replay(args.bag, rate=args.rate, start_s=args.start,
                                   topics=args.topics, delay_s=args.delay, by_bag_schema=args.by_bag_schema)
    print(f"gacc replay: published {count} messages on {n_topics} topics in {wall:.2f} s")
    return 0

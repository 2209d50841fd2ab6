"""`gacc replay BAG [--rate R] [--start S] [--topics T ...]`: re-publish a bag with its
recorded timing, like `ros2 bag play`; `gacc replay --verify BAG` re-simulates its lifetimes.

Messages are published as the recorded CDR bytes (no decode/encode round trip), each topic
with the QoS its original publisher offered.
"""

from __future__ import annotations

import sys

from gacc_ros.errors import GaccError


def register(subparsers) -> None:
    p = subparsers.add_parser("replay", help="re-publish a recorded bag (or --verify it)",
                              description=__doc__)
    p.add_argument("bag", help="bag directory (with metadata.yaml) or .mcap file")
    p.add_argument("--rate", type=float, default=1.0, help="playback speed factor (default 1)")
    p.add_argument("--start", type=float, default=0.0, metavar="S",
                   help="skip the first S seconds of the bag")
    p.add_argument("--topics", nargs="+", default=None, metavar="T", help="replay only these topics")
    p.add_argument("--delay", type=float, default=0.5, metavar="D",
                   help="seconds to wait after creating publishers, for discovery (default 0.5)")
    p.add_argument("--verify", action="store_true",
                   help="re-simulate every recorded lifetime and check the trajectories match")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.verify:
        from gacc_ros.recording.verify import verify_bag

        ok, message = verify_bag(args.bag)
        print(f"gacc replay --verify: {'OK' if ok else 'MISMATCH'}: {message}",
              file=sys.stdout if ok else sys.stderr)
        return 0 if ok else 1
    if args.rate <= 0:
        raise GaccError(f"--rate must be > 0, got {args.rate}")
    if args.start < 0:
        raise GaccError(f"--start must be >= 0, got {args.start}")
    from gacc_ros.nodes.bag_player import replay

    count, n_topics, wall = replay(args.bag, rate=args.rate, start_s=args.start,
                                   topics=args.topics, delay_s=args.delay)
    print(f"gacc replay: published {count} messages on {n_topics} topics in {wall:.2f} s")
    return 0

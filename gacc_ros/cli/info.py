"""`gacc info BAG`: topics, types, counts, duration, time range and generations of a bag."""

from __future__ import annotations

import datetime as dt

from gacc_ros.io.bag_reader import bag_info, read_messages

EPOCH_2000_NS = 946_684_800 * 10**9  # earlier stamps are simulated time, not wall clock


def register(subparsers) -> None:
    p = subparsers.add_parser("info", help="summarise a recorded bag (topics, counts, generations)")
    p.add_argument("bag", help="bag directory (with metadata.yaml) or .mcap file")
    p.add_argument("--partial", action="store_true",
                   help="accept a truncated bag (killed recorder): summarise its complete chunks")
    p.set_defaults(func=run)


def format_time(t_ns: int | None) -> str:
    if t_ns is None:
        return "-"
    secs = f"{t_ns / 1e9:.9f} s"
    if t_ns >= EPOCH_2000_NS:
        stamp = dt.datetime.fromtimestamp(t_ns / 1e9, tz=dt.timezone.utc)
        return f"{stamp:%Y-%m-%d %H:%M:%S.%f} UTC ({secs})"
    return secs


def generation_topics(info) -> list[str]:
    return [t.name for t in info.topics.values()
            if t.name.endswith("generation_summary") or t.type_name.endswith("/GenerationSummary")]


def generations(bag, topic: str, partial: bool) -> list[int]:
    """Generation numbers of the summaries on ``topic`` (field 'generation' by convention)."""
    out = []
    for _, _, _, msg in read_messages(bag, topics=[topic], allow_truncated=partial):
        gen = getattr(msg, "generation", None)
        if gen is not None:
            out.append(int(gen))
    return out


def run(args) -> int:
    info = bag_info(args.bag, allow_truncated=args.partial)
    width = max([len(t) for t in info.topics] + [5])
    print(f"bag:         {info.path} ({len(info.files)} file(s), {info.size_bytes / 1024:.1f} KiB)")
    if info.truncated:
        print("truncated:   yes (recording was cut off; counts are of the complete chunks)")
    print(f"messages:    {info.message_count}")
    print(f"duration:    {info.duration_ns / 1e9:.3f} s")
    print(f"start:       {format_time(info.start_ns)}")
    print(f"end:         {format_time(info.end_ns)}")
    print(f"topics:      {len(info.topics)}")
    for t in sorted(info.topics.values(), key=lambda t: t.name):
        print(f"  {t.name:<{width}}  {t.type_name:<40} {t.count:>8}")
    for topic in generation_topics(info):
        gens = generations(args.bag, topic, args.partial)
        if gens:
            print(f"generations: {len(gens)} on {topic} (first {min(gens)}, last {max(gens)})")
        else:
            print(f"generations: none readable on {topic}")
    return 0

"""The live-view flags that `gacc view`, `gacc replay --live` and `gacc evolve --live` share
(docs/view.md), and starting the view with one printed line that says where to connect."""

from __future__ import annotations

import argparse
import ipaddress

from gacc_ros.cli import _args as A

LOCALHOST = "127.0.0.1"


def _host(text: str) -> str:
    """An IP address to bind to (or `localhost`); 127.0.0.1, the default, keeps the view on this machine."""
    if text.strip().lower() == "localhost":
        return LOCALHOST
    try:
        ip = ipaddress.ip_address(text.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an IP address such as {LOCALHOST}, got {text!r}") from None
    # a server listens on one of this machine's unicast addresses (or all: 0.0.0.0, ::); a
    # multicast group, the broadcast address or a reserved block names no interface
    if ip.version == 6 and ip.ipv4_mapped is not None:
        ip4 = ip.ipv4_mapped  # ::ffff:224.0.0.1 is the IPv4 group 224.0.0.1
        if ip4.is_multicast or ip4.is_reserved:
            kind = "a multicast group" if ip4.is_multicast else "a reserved or broadcast address"
            raise argparse.ArgumentTypeError(f"{text.strip()} (IPv4 {ip4}) is {kind}, not an address a server can "
                                             f"listen on (e.g. {LOCALHOST}, or 0.0.0.0 for every interface)")
    if ip.is_multicast or (ip.version == 4 and ip.is_reserved):
        kind = "a multicast group" if ip.is_multicast else "a reserved or broadcast address"
        raise argparse.ArgumentTypeError(f"{ip} is {kind}, not an address a server can listen on "
                                         f"(e.g. {LOCALHOST}, or 0.0.0.0 for every interface)")
    return str(ip)


def add_flags(parser: argparse.ArgumentParser) -> None:
    from gacc_ros.view.server import DEFAULT_PORT

    group = parser.add_argument_group("live view (Foxglove WebSocket, docs/view.md)")
    group.add_argument("--port", type=A.integer(0, 65535), default=DEFAULT_PORT, metavar="P",
                       help=f"TCP port of the live view; 0 picks a free one and prints it [{DEFAULT_PORT}]")
    group.add_argument("--host", type=_host, default=LOCALHOST, metavar="IP",
                       help=f"address to bind to [{LOCALHOST}: this machine only]")


def start(args, command: str, params: dict | None = None):
    """A LiveView on --host/--port, announced on stdout (flushed: a test or script waits for it)."""
    from gacc_ros.view.server import LiveView

    view = LiveView(args.host, args.port, params=params)
    print(f"gacc {command}: live view on {view.url} (Foxglove: Open connection > Foxglove WebSocket > {view.url})",
          flush=True)
    return view

"""`gacc graph`: start the ROS 2 graph (world, controllers, manager) from a params file.

    gacc graph --params config/graph.yaml
    gacc graph --params config/graph.yaml --namespace /teamA --use-sim-time
    gacc graph --params config/graph.yaml --domain 7 --only world_node controller_0

One subprocess per section of the params file, exactly as launch/gacc_graph.launch.py starts
them on a ROS 2 install (gacc_ros.nodes.graph_plan): world* -> world_node, controller* ->
controller_node, evolution_manager* -> evolution_manager, node name = the section's name
(`/**/world_node` included), in --namespace if given. Every process gets the exported
ROS_AUTOMATIC_DISCOVERY_RANGE (LOCALHOST if none is exported) and the ROS_DOMAIN_ID
(--domain, else $ROS_DOMAIN_ID, else one from the PID). It returns when the manager exits (or, without a manager, on Ctrl-C),
stopping the others with SIGINT, then SIGKILL after a grace period. Killed itself (even by
SIGKILL), it takes its processes with it: each gets SIGTERM (rosenv.stopped_with_parent).
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time

from gacc_ros.cli._args import integer, real
from gacc_ros.rosenv import DOMAIN_ID_RANGE


def command(exe: str, name: str, params_file: str, namespace: str = "", use_sim_time: bool = False) -> list[str]:
    from gacc_ros.nodes.graph_plan import ros_args

    return [sys.executable, "-m", f"gacc_ros.nodes.{exe}", *ros_args(name, params_file, namespace, use_sim_time)]


def _ended(returncode: int) -> str:
    if returncode < 0:
        try:
            return f"was killed by {signal.Signals(-returncode).name}"
        except ValueError:
            return f"was killed by signal {-returncode}"
    return f"exited with status {returncode}"


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def register(subparsers) -> None:
    p = subparsers.add_parser("graph", help="start the ROS 2 graph (world, controllers, manager) from a params file",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--params", required=True, metavar="FILE", help="ROS 2 params file (config/graph.yaml)")
    p.add_argument("--domain", type=integer(DOMAIN_ID_RANGE.start, DOMAIN_ID_RANGE.stop - 1), default=None, metavar="ID",
                   help=f"ROS_DOMAIN_ID for every process, 0..{DOMAIN_ID_RANGE.stop - 1} (the ids whose DDS "
                        "ports are safe on Linux)")
    p.add_argument("--namespace", default="", metavar="NS", help="ROS namespace of every process (e.g. /teamA)")
    p.add_argument("--use-sim-time", action="store_true", help="every node on the world's /clock (use_sim_time)")
    p.add_argument("--only", nargs="+", default=None, metavar="SECTION", help="start only these sections")
    p.add_argument("--grace", type=real(0.0, 600.0), default=5.0, metavar="S", help="seconds to wait after SIGINT")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from gacc_ros.errors import ConfigError
    from gacc_ros.interface.parameters import check_params_file
    from gacc_ros.nodes.graph_plan import check_robots, namespace, processes
    from gacc_ros.rosenv import default_domain_id, domain_id, ros_env, stopped_with_parent

    data = check_params_file(args.params)
    ns = namespace(args.namespace)  # a bad one: one line, before any process starts
    try:
        procs = processes(data)
        check_robots(data, procs, ns)
    except ConfigError as exc:
        raise ConfigError(f"{args.params}: {exc}") from None
    if args.only:
        unknown = [s for s in args.only if s not in dict(procs)]
        if unknown:
            raise ConfigError(f"{args.params}: no section {unknown[0]!r}")
        procs = [p for p in procs if p[0] in args.only]
    exported = os.environ.get("ROS_DOMAIN_ID")
    domain = args.domain if args.domain is not None else domain_id(exported) if exported else default_domain_id()
    env = ros_env(domain_id=domain)
    print(f"gacc graph: ROS_DOMAIN_ID={domain}, {', '.join(n for n, _ in procs)}", file=sys.stderr, flush=True)
    signal.signal(signal.SIGTERM, _interrupt)
    children: list[tuple[str, subprocess.Popen]] = []
    code = 0
    try:
        # a signal while they start stops those started; each dies with this process too
        arm = stopped_with_parent()
        for name, exe in procs:
            children.append((name, subprocess.Popen(command(exe, name, os.path.abspath(args.params), args.namespace,
                                                            args.use_sim_time), env=env, preexec_fn=arm)))
        managers = [p for name, p in children if name.startswith("evolution_manager")]
        while True:
            dead = [(n, p.returncode) for n, p in children if p.poll() is not None and p.returncode != 0]
            if dead:  # whichever node it is, the manager included: name it and how it ended
                print(f"gacc graph: {dead[0][0]} {_ended(dead[0][1])}; stopping the others", file=sys.stderr)
                code = dead[0][1] if dead[0][1] > 0 else 1
                break
            if managers and all(p.poll() is not None for p in managers):
                break  # every manager finished its run
            if not managers and all(p.poll() is not None for _, p in children):
                break
            time.sleep(0.1)
    except KeyboardInterrupt:
        code = 0
    finally:
        for _, p in children:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        deadline = time.monotonic() + args.grace
        for name, p in children:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                print(f"gacc graph: {name} did not stop; killing it", file=sys.stderr)
                p.kill()
                p.wait()
    return code

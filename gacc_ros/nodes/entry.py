"""The one process entry point of every gacc_ros node (the only place that starts ROS).

    main = lambda argv=None: run_node("world_node", WorldNode, argv)

rclpy.init, make the node, spin it until it is finished, Ctrl-C or SIGTERM (or run `work`),
then close and destroy it. A bad params file or parameter prints one line `prog: error: ...`
and returns 2.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
from typing import Callable, Mapping

from gacc_ros.errors import GaccError
from gacc_ros.interface import parameters
from gacc_ros.nodes import param_sources
from gacc_ros.params import Spec


class StopSignal:
    """What SIGINT and SIGTERM do: stop() is True once one came.

    The node's on_stop_signal(), if it has one, runs at once in the handler, so no callback of
    the rest of the current spin slice acts after the signal (a robot's wheels). Inside
    `with stop.interruptible():` the signal also raises KeyboardInterrupt there and then, for
    work that never returns to a loop that could ask stop() (the embedded evaluator's lifetimes).
    """

    def __init__(self) -> None:
        self.came, self.node, self._depth = False, None, 0

    def __call__(self) -> bool:
        return self.came

    def handle(self, signum, frame) -> None:
        first, self.came = not self.came, True
        hook = getattr(self.node, "on_stop_signal", None)
        if first and callable(hook):
            hook()
        if self._depth:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def interruptible(self):
        if self.came:
            raise KeyboardInterrupt
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1


MAX_ERROR_CHARS = 300  # rcl echoes the argument it refused; a 10 kB one must not become a 10 kB line


def _rcl_reason(exc: Exception) -> str:
    """rcl's message without the C source locations it appends (`, at /project/src/...`)."""
    text = " ".join(str(exc).split(", at ")[0].split())
    return text if len(text) <= MAX_ERROR_CHARS else text[:MAX_ERROR_CHARS] + "..."


def _start_ros(prog: str, argv: list[str]) -> int | None:
    """rclpy.init on the command line, after the checks rcl does not make: None when ROS is up,
    else 2 after one line naming what is wrong. rcl refuses a malformed `-p` value, remap or log
    level with an RCLError (a traceback if uncaught); a `-p` value with a YAML tag
    (`!!python/tuple`) passes rcl but is no plain value, so it is refused before rcl sees it."""
    import rclpy
    import yaml
    from rclpy._rclpy_pybind11 import RCLError

    args = param_sources._ros_args(argv)
    for flag, value in zip(args, args[1:]):
        if flag in ("-p", "--param") and ":=" in value:
            try:
                yaml.safe_load(value.split(":=", 1)[1])
            except yaml.YAMLError:
                shown = value if len(value) <= MAX_ERROR_CHARS else value[:MAX_ERROR_CHARS] + "..."
                print(f"{prog}: error: {flag} {shown!r}: not a plain YAML value (tagged or malformed)",
                      file=sys.stderr)
                return 2
    with _held_stderr() as held:  # rcl logs "Failed to parse global arguments" itself before raising
        try:
            rclpy.init(args=argv, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
        except RCLError as exc:
            held["reason"] = _rcl_reason(exc)
    if "reason" in held:
        print(f"{prog}: error: --ros-args: {held['reason']}", file=sys.stderr)
        return 2
    return None


@contextlib.contextmanager
def _held_stderr():
    """Hold what C code writes to file descriptor 2 inside the block; let it through afterwards
    unless the block set "reason" (then the one-line refusal replaces it)."""
    import tempfile

    sys.stderr.flush()
    saved = os.dup(2)
    held: dict = {}
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            yield held
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            if "reason" not in held:
                tmp.seek(0)
                os.write(2, tmp.read())


def _made(make_node: Callable):
    """make_node(), with rcl's refusal of a remapped name or namespace (too long, not a valid
    name) as a GaccError line instead of an RCLError traceback."""
    import warnings

    from rclpy._rclpy_pybind11 import RCLError

    with warnings.catch_warnings(record=True) as caught:  # rclpy warns while it undoes a refused node
        warnings.simplefilter("always")
        try:
            return make_node()
        except RCLError as exc:
            caught.clear()
            raise GaccError(f"--ros-args: {_rcl_reason(exc)}") from None
        finally:
            for w in caught:
                warnings.showwarning(w.message, w.category, w.filename, w.lineno)


def run_node(prog: str, make_node: Callable, argv: list[str] | None = None, executor: str = "single",
             file_specs: Mapping[str, Spec] | None = parameters.GRAPH, work: Callable | None = None) -> int:
    """Run one node process; returns its exit code.

    executor: "single" or "events" (rclpy's EventsExecutor); file_specs: what each
    --params-file may hold, checked before ROS starts (None: the node checks its own);
    work(node, executor, stopped): the node's job instead of spinning (the evolution manager),
    where stopped (a StopSignal) says a signal came; raising KeyboardInterrupt there exits 130.
    The node may set `finished` and `exit_code`, and may define close(); its KEY_PARAMETERS
    are logged with the file section or `-p` each value came from (nodes/param_sources.py).
    """
    import rclpy
    import rclpy.exceptions
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.task import Future

    argv = list(sys.argv if argv is None else argv)
    try:
        for path in parameters.params_files(argv) if file_specs is not None else ():
            parameters.check_params_file(path, file_specs)
    except GaccError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    refused = _start_ros(prog, argv)
    if refused is not None:
        return refused
    stop = StopSignal()
    signal.signal(signal.SIGINT, stop.handle)
    signal.signal(signal.SIGTERM, stop.handle)
    node = None
    code = 0
    try:
        node = _made(make_node)
        stop.node = node
        param_sources.log(node, argv, getattr(node, "KEY_PARAMETERS", ()))
        if executor == "events":
            from rclpy.experimental.events_executor import EventsExecutor

            ex = EventsExecutor()
        else:
            ex = SingleThreadedExecutor()
        ex.add_node(node)
        if work is not None:
            work(node, ex, stop)
        else:
            # a future that never completes: each call runs the callbacks of 0.1 s inside the
            # executor (the EventsExecutor's C++ loop), not one callback per Python round trip
            idle = Future()
            while not stop() and not getattr(node, "finished", False) and rclpy.ok():
                ex.spin_until_future_complete(idle, timeout_sec=0.1)
        code = int(getattr(node, "exit_code", 0))
    except (GaccError, rclpy.exceptions.ParameterException) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        code = 2
    except KeyboardInterrupt:
        code = 130
    except ExternalShutdownException:
        pass
    finally:
        if node is not None:
            close = getattr(node, "close", None)
            if callable(close):
                try:
                    close()
                except Exception as exc:  # noqa: BLE001 - report, still shut down
                    print(f"{prog}: error while closing: {exc}", file=sys.stderr)
                    code = code or 1
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return code

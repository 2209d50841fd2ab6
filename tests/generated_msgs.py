"""What the bag and render tests share: the repository root, the gacc CLI as a child-process
command, and gacc_msgs when this process can load it (None only when no install/ exists)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GACC_CLI = "import sys; from gacc_ros.cli import main; sys.exit(main())"

try:
    import gacc_msgs.msg as gm
except ImportError:
    gm = None
    assert not (ROOT / "install").is_dir(), "install/ exists: source install/setup.sh before pytest"

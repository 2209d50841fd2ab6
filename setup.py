"""ament_python package gacc_ros (package.xml holds the ROS dependencies).

colcon builds it with `setup.py install`/`develop`, and setup.cfg sends the console scripts
to <prefix>/lib/gacc_ros so that `ros2 run gacc_ros <exe>` finds them. `make setup` installs
it editable into .venv instead (pip install -e . --no-deps), scripts in .venv/bin.
tests/test_packaging.py checks that this file and package.xml agree.
"""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "gacc_ros"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        # parameters, robot profiles, the RViz config and the Foxglove layout (docs/graph.md)
        (f"share/{PACKAGE}/config", sorted(glob("config/*.yaml") + glob("config/*.rviz") + glob("config/*.json"))),
        (f"share/{PACKAGE}/launch", sorted(glob("launch/*.py") + glob("launch/*.xml") + glob("launch/*.yaml"))),
    ],
    package_data={PACKAGE: ["py.typed"]},
    # The Python packages of package.xml's python3-* keys by pip name, then those with no
    # rosdep key (ROS packages such as rclpy come from the ROS installation, not from pip).
    install_requires=["setuptools", "numpy", "numba", "scipy", "PyYAML", "matplotlib", "pillow",
                      "pymunk", "mcap", "mcap-ros2-support", "ray", "foxglove-sdk"],
    zip_safe=True,
    maintainer="gacc_ros developers",
    maintainer_email="gacc-ros@example.org",
    description="Evolving behavioural specialisation in ROS 2 robot teams (GACC task)",
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        "console_scripts": [
            "gacc = gacc_ros.cli:main",
            "world_node = gacc_ros.nodes.world_node:main",
            "controller_node = gacc_ros.nodes.controller_node:main",
            "evolution_manager = gacc_ros.nodes.evolution_manager:main",
            "robot_controller = gacc_ros.nodes.robot_controller:main",
            "standin_robot = gacc_ros.nodes.standin_robot:main",
        ],
    },
)

"""ament_python package gacc_ros (see package.xml for the ROS dependencies)."""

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
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/launch", glob("launch/*.py")),
    ],
    package_data={PACKAGE: ["py.typed"]},
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="gacc_ros developers",
    maintainer_email="gacc-ros@example.org",
    description="Evolving behavioural specialisation in ROS 2 robot teams (GACC task)",
    license="Apache-2.0",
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

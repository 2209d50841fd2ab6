<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gacc_ros</name>
  <version>0.1.0</version>
  <description>Evolving behavioural specialisation in ROS 2 robot teams: CONE, MESP and CCGA on the gathering and collective construction (GACC) task, with world, controller and evolution-manager nodes.</description>
  <maintainer email="gacc-ros@example.org">gacc_ros developers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS packages -->
  <depend>gacc_msgs</depend>
  <depend>std_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>rosgraph_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>rcl_interfaces</depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>

  <!-- Python packages, by rosdep key; setup.py's install_requires lists them by pip name.
       pymunk, mcap, mcap-ros2-support, ray and foxglove-sdk (the live view) have no rosdep key:
       install them with pip, pinned as in requirements.lock (README.md, "On a regular ROS 2 machine"):
       pip install pymunk==7.4.0 mcap==1.6.0 mcap-ros2-support==0.6.0 ray==2.61.0 foxglove-sdk==0.30.3 -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-pil</exec_depend>

  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-catkin-pkg-modules</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

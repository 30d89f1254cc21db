# The cell on a full ROS 2 Jazzy install, for users who want ros2 run / ros2 launch /
# ros2 topic. ROS comes from its apt packages; the Python libraries the cell needs that
# ROS does not ship come from PyPI into a venv that sees the system packages. With
# control_msgs installed the simulator and the executor speak its GripperCommand and
# FollowJointTrajectory (gripper_action_type, trajectory_action_type: auto), as real
# drivers do.
#   docker build -f docker/Dockerfile -t grasp-cell .
#   docker run -it --rm grasp-cell ros2 launch grasp_bringup cell.launch.py
FROM ros:jazzy
RUN apt-get update \
 && apt-get install -y --no-install-recommends build-essential cmake python3-venv python3-pip \
      python3-numpy python3-scipy python3-yaml python3-matplotlib python3-pytest \
      ros-jazzy-rosidl-default-generators ros-jazzy-common-interfaces ros-jazzy-control-msgs \
 && rm -rf /var/lib/apt/lists/*
# Ubuntu 24.04 refuses system-wide pip installs; pybullet has no cp312 wheel, so pip
# builds it from source here (minutes). numpy (1.26), scipy, pillow and packaging stay
# the system's (ROS's C extensions are built against its numpy); every other package is
# pinned, to the last releases that take numpy 1.26 (pip's resolver, for cp312 against
# those apt versions: opencv 4.10, scikit-image 0.24) and otherwise to requirements.lock.
RUN python3 -m venv --system-site-packages /opt/cell-venv \
 && /opt/cell-venv/bin/pip install --no-cache-dir pybullet==3.2.7 ikpy==4.2.1 \
      sympy==1.14.0 mpmath==1.3.0 opencv-python-headless==4.10.0.84 scikit-image==0.24.0 \
      imageio==2.38.2 lazy-loader==0.6 networkx==3.6.1 tifffile==2026.3.3
ENV PATH=/opt/cell-venv/bin:$PATH
WORKDIR /cell
COPY src /cell/ros_ws/src
RUN . /opt/ros/jazzy/setup.sh && cd /cell/ros_ws \
 && colcon build --merge-install --cmake-args -DPython3_EXECUTABLE=/opt/cell-venv/bin/python
RUN printf '. /opt/ros/jazzy/setup.sh\n. /cell/ros_ws/install/setup.sh\nexec "$@"\n' > /cell/entrypoint.sh
ENTRYPOINT ["/bin/sh", "/cell/entrypoint.sh"]
CMD ["ros2", "launch", "grasp_bringup", "cell.launch.py"]

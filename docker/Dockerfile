# The cell on a full ROS 2 Jazzy install, for users who want ros2 run / ros2 launch /
# ros2 topic. ROS comes from its apt packages; the Python libraries the cell needs that
# ROS does not ship come from PyPI into a venv that sees the system packages. With
# control_msgs installed the simulator and the executor speak its GripperCommand and
# FollowJointTrajectory (gripper_action_type, trajectory_action_type: auto), as real
# drivers do.
#   docker build -f docker/Dockerfile -t grasp-cell .
#   docker run -it --rm --shm-size 1g grasp-cell ros2 launch grasp_bringup cell.launch.py
#   (--shm-size: each node maps a 32 MB shared-memory segment; the default 64 MB holds one)
#
# Three stages, each on the one before: `libraries` (the distribution's Python and the
# PyPI pins; no ROS apt repository needed), `algorithms` (the package tests that need no
# ROS, run against those libraries: docker/without_ros.py) and `cell` (ROS from apt, the
# workspace built). Where the ROS apt repository cannot be reached, build the first two on
# any Debian or Ubuntu base with python3 >= 3.11:
#   docker build --target algorithms --build-arg BASE_IMAGE=debian:bookworm-slim \
#     -f docker/Dockerfile .
# EXTRA_CA_PEM: certificates pip needs to reach the package index behind a proxy (empty:
# none); passed at build time (../shared/tools/docker-engine ca-args), never written here.
ARG BASE_IMAGE=ros:jazzy

FROM ${BASE_IMAGE} AS libraries
ARG EXTRA_CA_PEM=""
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates build-essential cmake \
      python3-venv python3-pip python3-dev python3-setuptools python3-numpy python3-scipy \
      python3-yaml python3-matplotlib python3-pytest \
 && rm -rf /var/lib/apt/lists/* \
 && if [ -n "$EXTRA_CA_PEM" ]; then \
      printf '%s\n' "$EXTRA_CA_PEM" > /usr/local/share/ca-certificates/extra.crt \
      && update-ca-certificates; \
    fi
ENV PIP_CERT=/etc/ssl/certs/ca-certificates.crt
# Ubuntu 24.04 refuses system-wide pip installs; pybullet has no cp312 wheel, so pip
# builds it from source there (minutes; Debian bookworm's cp311 takes the wheel). numpy,
# scipy, pillow and packaging stay the system's (ROS's C extensions are built against its
# numpy: 1.26 on Ubuntu 24.04); every other package is pinned, to the last releases that
# take numpy 1.26 (pip's resolver, for cp312 against those apt versions: opencv 4.10,
# scikit-image 0.24) and otherwise to requirements.lock. mcap: ./cell up --record;
# psycopg: the store on PostgreSQL; hypothesis: the package tests; trimesh, manifold3d:
# ./cell objects import.
RUN python3 -m venv --system-site-packages /opt/cell-venv \
 && /opt/cell-venv/bin/pip install --no-cache-dir pybullet==3.2.7 ikpy==4.2.1 \
      sympy==1.14.0 mpmath==1.3.0 opencv-python-headless==4.10.0.84 scikit-image==0.24.0 \
      imageio==2.38.2 lazy-loader==0.6 networkx==3.6.1 tifffile==2026.3.3 \
      mcap==1.6.0 lz4==4.4.5 zstandard==0.26.0 'psycopg[binary]==3.3.10' \
      psycopg-binary==3.3.10 typing_extensions==4.16.0 tzdata==2026.6 \
      hypothesis==6.173.2 sortedcontainers==2.4.0 trimesh==5.2.5 manifold3d==4.0.0
ENV PATH=/opt/cell-venv/bin:$PATH

FROM libraries AS algorithms
# The algorithms are plain Python modules: their tests run here before ROS is installed
# (a test module that imports ROS is reported as skipped, with what it needs). The tree
# distance's C extension is built in place, as colcon builds it.
COPY src /tmp/check/src
COPY docker/without_ros.py /tmp/check/docker/
RUN cd /tmp/check \
 && (cd src/grasp_similarity && python setup.py -q build_ext --inplace) \
 && PYTHONPATH=$(printf '%s:' /tmp/check/src/grasp_*)/tmp/check/docker \
    python -m pytest -q -p without_ros -p no:cacheprovider -rs src/*/test \
 && rm -rf /tmp/check

FROM algorithms AS cell
RUN apt-get update \
 && apt-get install -y --no-install-recommends ros-jazzy-rosidl-default-generators \
      ros-jazzy-common-interfaces ros-jazzy-control-msgs \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /cell
COPY src /cell/ros_ws/src
RUN . /opt/ros/jazzy/setup.sh && cd /cell/ros_ws \
 && colcon build --merge-install --cmake-args -DPython3_EXECUTABLE=/opt/cell-venv/bin/python
RUN printf '. /opt/ros/jazzy/setup.sh\n. /cell/ros_ws/install/setup.sh\nexec "$@"\n' > /cell/entrypoint.sh
ENTRYPOINT ["/bin/sh", "/cell/entrypoint.sh"]
CMD ["ros2", "launch", "grasp_bringup", "cell.launch.py"]

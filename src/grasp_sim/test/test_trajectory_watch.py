"""When the simulator ends a FollowJointTrajectory goal (cell_sim.TrajectoryWatch), by
joint_trajectory_controller's rule."""

import math

import numpy as np

from grasp_executor.trajectory import JointTrajectory
from grasp_sim.cell_sim import TrajectoryWatch

NAMES = ['j1', 'j2']


def motion(end=1.0):
    return JointTrajectory(0.0, [0.0, 0.0], [end], [[0.5, -0.5]])


def watch_of(trajectory, tolerance=0.01, goal_time=0.5, reflexes=0):
    return TrajectoryWatch(trajectory, NAMES, [tolerance] * 2, goal_time, reflexes)


def test_it_succeeds_at_the_end_within_tolerance_and_not_before():
    trajectory = motion()
    watch = watch_of(trajectory)
    there = lambda: [0.505, -0.497]  # noqa: E731
    assert watch.update(0.99, trajectory, there, 0) is None  # not ended yet
    assert watch.update(1.0, trajectory, there, 0) == ('succeeded', '')


def test_it_waits_goal_time_for_the_tolerance_then_says_which_joint():
    trajectory = motion()
    watch = watch_of(trajectory, goal_time=0.5)
    short = lambda: [0.5, -0.45]  # noqa: E731
    assert watch.update(1.2, trajectory, short, 0) is None
    assert watch.update(1.45, trajectory, lambda: [0.5, -0.495], 0) == ('succeeded', '')
    outcome, why = watch_of(trajectory, goal_time=0.5).update(1.51, trajectory, short, 0)
    assert outcome == 'goal' and why.startswith('j2 0.0500 rad')


def test_no_goal_time_waits_without_limit_and_no_tolerance_always_holds():
    trajectory = motion()
    assert watch_of(trajectory, goal_time=0.0).update(1e6, trajectory, lambda: [0, 0], 0) is None
    free = watch_of(trajectory, tolerance=math.inf)
    assert free.update(1.0, trajectory, lambda: [0.0, 0.0], 0)[0] == 'succeeded'


def test_a_reflex_violates_the_path_and_another_trajectory_preempts():
    trajectory = motion()
    assert watch_of(trajectory, reflexes=2).update(0.3, trajectory, None, 3)[0] == 'path'
    other = motion(2.0)
    assert watch_of(trajectory).update(0.3, other, None, 0)[0] == 'preempted'


def test_the_goal_is_the_last_point():
    trajectory = JointTrajectory(2.0, [0.0, 0.0], [0.5, 1.0], [[0.2, 0.2], [0.4, 0.1]])
    watch = watch_of(trajectory)
    assert np.allclose(watch.goal, [0.4, 0.1])
    assert watch.update(3.0, trajectory, lambda: [0.4, 0.1], 0) == ('succeeded', '')


def test_a_path_tolerance_is_checked_while_it_runs_and_only_when_set():
    trajectory = motion()  # j1 0 -> 0.5, j2 0 -> -0.5 over 1 s
    lagging = lambda: [0.1, -0.25]  # noqa: E731  (at 0.5 s it should be at 0.25, -0.25)
    watch = TrajectoryWatch(trajectory, NAMES, [0.01] * 2, 0.5, 0, path_tolerances=[0.1, 0.1])
    outcome, why = watch.update(0.5, trajectory, lagging, 0)
    assert outcome == 'path' and why.startswith('j1 0.1500 rad') and 'off its path' in why
    loose = TrajectoryWatch(trajectory, NAMES, [0.01] * 2, 0.5, 0, path_tolerances=[0.2, 0.2])
    assert loose.update(0.5, trajectory, lagging, 0) is None
    assert watch_of(trajectory).update(0.5, trajectory, lagging, 0) is None  # none set

"""The wrist's wrench, or no trial (issue 46). The executor of the default cell remapped
to a wrench topic nobody publishes: a grasp goal ends NO_WRENCH before the descent, the
arm back above the grasp, and a learn_grasp goal aborts with the reason, storing no
trial (one the cell could not value is not learned from). The simulator's
sensor far noisier than self_valuation's lift threshold allows: the learning goal aborts
with the noise's figures after three such trials running, the third unstored."""

import os
import threading
from pathlib import Path

import pytest
import yaml
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import (
    ROOT,
    grasp_goal,
    leave_graph,
    run_goal,
    spawn_object,
    spin_until,
    write_cell,
)
from grasp_common.store import Store
from grasp_msgs.action import ExecuteGrasp, LearnGrasp
from grasp_msgs.msg import TrialPhase

CELL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')


def default_cell(tmp_path, remappings=None, parameters=None):
    """The default cell with ``remappings`` and parameter files (``parameters``) added to
    the nodes they name."""
    cell = yaml.safe_load(Path(CELL).read_text())
    base = os.path.dirname(CELL)
    for node in cell['nodes']:
        node['parameters'] = [
            p if p.startswith('package://') else os.path.join(base, p)
            for p in node.get('parameters', [])
        ] + (parameters or {}).get(node['name'], [])
        node['remappings'] = dict(
            node.get('remappings', {}), **(remappings or {}).get(node['name'], {})
        )
    return write_cell(tmp_path, cell['nodes'])


def deaf_cell(tmp_path):
    return default_cell(
        tmp_path, {'grasp_executor': {'force_torque_sensor_broadcaster/wrench': '/nowhere/wrench'}}
    )


def start(path, store):
    cell = runner.Cell(cell_description.load(path), env=dict(os.environ, CELL_STORE=store))
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    return cell, thread, outcome


@pytest.mark.slow
def test_a_silent_wrist_sensor_stops_the_descent_and_the_learning_goal(tmp_path, probe):
    store = str(tmp_path / 'cell.db')
    cell, thread, outcome = start(deaf_cell(tmp_path), store)
    try:
        spawn_object(probe, 'ledge_3')
        phases = []
        probe.create_subscription(
            TrialPhase, 'grasp_executor/phase', lambda m: phases.append(m.phase), 20
        )
        grasp = ActionClient(probe, ExecuteGrasp, 'execute_grasp')
        _, response = run_goal(probe, grasp, grasp_goal(trial_id='deaf'))
        assert response.status == GoalStatus.STATUS_ABORTED
        result = response.result
        assert result.result_code == ExecuteGrasp.Result.NO_WRENCH, result.message
        assert 'no wrench in the last second' in result.message
        assert 'backed off' in result.message
        assert spin_until(probe, lambda: TrialPhase.ABORTED in phases, 10.0)
        assert TrialPhase.DESCEND not in phases and TrialPhase.MOVE_ABOVE in phases

        learn = ActionClient(probe, LearnGrasp, 'learn_grasp')
        _, response = run_goal(
            probe, learn, LearnGrasp.Goal(object_name='ledge_3', steps_max=3), timeout=240.0
        )
        assert response.status == GoalStatus.STATUS_ABORTED, response.result.message
        assert 'no wrench' in response.result.message
        assert Store(store).trials('ledge_3') == []  # nothing learned from it
        assert 'result' not in outcome, outcome  # no node died of it
    finally:
        leave_graph(probe)
        cell.request_stop('test over')
        thread.join(60.0)


@pytest.mark.slow
def test_a_noisy_wrist_sensor_is_refused_with_its_figures(tmp_path, probe):
    noisy = tmp_path / 'noisy_sensor.yaml'
    # a UR5e-like sensor (about 2 N of noise) against the default 0.03 N lift threshold;
    # ledge_bolt: its centre of mass 20 mm off the centre of area, no first grasp is optimal
    noisy.write_text(yaml.safe_dump({'/**': {'ros__parameters': {'ft.noise_force': 2.0}}}))
    store = str(tmp_path / 'cell.db')
    cell, thread, outcome = start(default_cell(tmp_path, parameters={'sim': [str(noisy)]}), store)
    try:
        spawn_object(probe, 'ledge_bolt')
        learn = ActionClient(probe, LearnGrasp, 'learn_grasp')
        _, response = run_goal(
            probe, learn, LearnGrasp.Goal(object_name='ledge_bolt', steps_max=6), timeout=240.0
        )
        assert response.status == GoalStatus.STATUS_ABORTED, response.result.message
        message = response.result.message
        assert 'too noisy at rest in 3 trials running (force std ' in message, message
        trials = Store(store).trials('ledge_bolt')
        assert len(trials) == 2, trials  # the third, which stopped it, is not stored
        assert all(1.0 < t['force_noise'] < 4.0 for t in trials), trials
        assert 'result' not in outcome, outcome
    finally:
        leave_graph(probe)
        cell.request_stop('test over')
        thread.join(60.0)

"""self_valuation: values every grasp trial from the sensors alone.

Cuts the wrist wrench stream (force_torque_sensor_broadcaster/wrench) by the executor's
phase events (grasp_executor/phase), takes the object's observation before the trial
(the last one before it started) and after it (the first one after it ended) from
vision/observation, and publishes grasp_msgs/GraspValuation on self_valuation/valuation.
"""

import collections
import dataclasses
import threading

import numpy as np
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node

from grasp_common import node_main, parameters
from grasp_common.parameters import Parameter
from grasp_common.stamps import seconds
from grasp_learner import valuation
from grasp_msgs.msg import GraspValuation, ObjectObservation, TrialPhase

USABLE = (ObjectObservation.STATUS_OK, ObjectObservation.STATUS_CUT_BY_BORDER)


_D = valuation.ValuationParameters()
WRENCH_RATE_BOUND = 250  # Hz: the buffer holds buffer_seconds of a wrench stream up to this

PARAMETERS = (
    Parameter('tare_window', _D.tare_window, 'before the descent: the free-hand tare', 's', 0.0),
    Parameter('hold_skip', _D.hold_skip, 'of the hold skipped before averaging', 's', 0.0),
    Parameter('lift_threshold', _D.lift_threshold, 'force step that means lifted', 'N', 0.0),
    Parameter('slip_fraction', _D.slip_fraction, 'loss of the step that means slipped', '', 0, 1),
    Parameter('d_scale', _D.d_scale, 'weighting of D_diff against Theta_diff', '1/m', 0.0),
    Parameter('p_const', _D.p_const, 'orientation penalty of a failed grip', '', 0.0),
    Parameter('torque_scale', _D.torque_scale, 'torque per unit of position penalty', 'N m', 0.0),
    Parameter('position_const', _D.position_const, 'position penalty of a failed grip', '', 0.0),
    Parameter(
        'isotropic_ratio',
        _D.isotropic_ratio,
        'minor / major extent above which the least-inertia axis is undefined and Theta_diff '
        'is not counted',
        '',
        0.0,
        1.0,
    ),
    Parameter(
        'noise_margin',
        _D.noise_margin,
        'the lift step in standard deviations of the force at rest: a noisier wrench is not '
        'valued',
        '',
        1.0,
    ),
    Parameter(
        'wrench_frame',
        '',
        "the wrench's frame_id; another is rejected (empty: any)",
    ),
    Parameter(
        'wrench_rpy',
        [0.0, 0.0, 0.0],
        "the sensor frame's orientation in the valuation's (z along the approach, y along the "
        'closing direction): roll, pitch, yaw',
        'rad',
    ),
    Parameter('buffer_seconds', 120.0, 'of wrench kept', 's', 1.0),
)


class SelfValuation(Node):
    def __init__(self):
        super().__init__('self_valuation')
        values = parameters.declare(self, PARAMETERS)
        self.params = parameters.build(valuation.ValuationParameters, values)
        self.wrench_frame = values['wrench_frame']
        if len(values['wrench_rpy']) != 3:
            raise ValueError(f'wrench_rpy: three angles, not {values["wrench_rpy"]}')
        self.rotation = valuation.rotation_from_rpy(values['wrench_rpy'])
        self.rejected = collections.Counter()  # frame_id -> wrenches refused
        self.wrench = collections.deque(maxlen=int(values['buffer_seconds'] * WRENCH_RATE_BOUND))
        self._wrench_lock = threading.Lock()  # the intake's thread appends, this one reads
        self.pending = valuation.PendingTrials(views=50)
        # The wrench (100 Hz of sim time) goes to a node of its own whose messages a thread
        # takes without an executor (main(): node_main's side nodes): on this node each
        # message woke an executor whose wait set holds the parameter services too.
        self.intake = node_main.companion_node(self, '_intake')
        self.intake.create_subscription(
            WrenchStamped,
            self.resolve_topic_name('force_torque_sensor_broadcaster/wrench'),
            self._on_wrench,
            2000,
        )
        self.create_subscription(TrialPhase, 'grasp_executor/phase', self._on_phase, 50)
        self.create_subscription(ObjectObservation, 'vision/observation', self._on_observation, 10)
        self.publisher = self.create_publisher(GraspValuation, 'self_valuation/valuation', 10)

    def _on_wrench(self, msg):
        if self.wrench_frame and msg.header.frame_id != self.wrench_frame:
            self.rejected[msg.header.frame_id] += 1
            self.get_logger().warning(
                f"wrench in frame '{msg.header.frame_id}', not '{self.wrench_frame}': rejected "
                f'({self.rejected[msg.header.frame_id]} so far)',
                throttle_duration_sec=10.0,
            )
            return
        f, t = msg.wrench.force, msg.wrench.torque
        force, torque = valuation.in_valuation_frame(
            (f.x, f.y, f.z), (t.x, t.y, t.z), self.rotation
        )
        values = (seconds(msg.header.stamp), *force, *torque)
        if all(np.isfinite(values)):
            with self._wrench_lock:
                self.wrench.append(values)

    def _on_phase(self, msg):
        ready = self.pending.phase(msg.trial_id, msg.phase, seconds(msg.header.stamp), msg.header)
        for trial_id, trial, after in ready:
            self._publish(trial_id, trial, after)

    def _on_observation(self, msg):
        usable = msg.status in USABLE
        for trial_id, trial, after in self.pending.view(seconds(msg.header.stamp), usable, msg):
            self._publish(trial_id, trial, after)

    def _publish(self, trial_id, trial, after):
        start = trial['phases'].get(TrialPhase.MOVE_ABOVE, 0.0)
        with self._wrench_lock:
            data = [w for w in reversed(self.wrench) if w[0] >= start - 1.0][::-1]
        data = np.array(data) if data else np.zeros((0, 7))
        before = trial.get('before')

        def pose(o):
            return (
                None
                if o is None
                else (
                    (o.centroid.x, o.centroid.y),
                    o.axis_angle,
                    o.minor_length / o.major_length if o.major_length > 0 else 1.0,
                )
            )

        v = valuation.valuate(
            data[:, 0],
            data[:, 1:4],
            data[:, 4:7],
            trial['phases'],
            pose(before),
            pose(after),
            self.params,
        )
        fields = dataclasses.asdict(v)
        del fields['message']  # the log's, not the message's
        msg = GraspValuation(trial_id=trial_id, grade=-1.0, **fields)
        # stamped with the newest data it values (the view after, or the phase that ended the
        # trial): the node reads no clock, so it needs no /clock
        msg.header.stamp = after.header.stamp if after is not None else trial['tag'].stamp
        self.publisher.publish(msg)
        self.get_logger().info(
            f'{trial_id}: {v.message}, step {v.lift_force_step:.4f} N, '
            f'T {v.hold_torque * 1000:.2f} mN m, penalties {v.orientation_penalty:.3f} / '
            f'{v.position_penalty:.3f}'
        )


def main(args=None):
    node_main.entry(SelfValuation, args=args, side_nodes=lambda node: [node.intake])


if __name__ == '__main__':
    main()

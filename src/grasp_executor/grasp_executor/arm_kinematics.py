"""Kinematics of a serial arm from its URDF alone, with ikpy. No rclpy, no simulator.

The grasp executor knows the robot only through this: the chain from ``base_link`` to
``tip_link`` is read from the URDF, forward kinematics gives the tip pose for joint
positions, inverse kinematics the joint positions for a tip pose.
"""

import warnings
import xml.etree.ElementTree as ElementTree

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter('ignore')
    import ikpy.chain


class KinematicsError(RuntimeError):
    """No solution, or a URDF that does not describe the requested chain."""


def chain_elements(urdf_path, base_link, tip_link):
    """Alternating link and joint names from ``base_link`` to ``tip_link``."""
    try:
        root = ElementTree.parse(urdf_path).getroot()
    except (OSError, ElementTree.ParseError) as error:
        raise KinematicsError(f'cannot read URDF {urdf_path}: {error}') from None
    parent_joint = {}
    for joint in root.iter('joint'):
        child = joint.find('child').get('link')
        parent_joint[child] = (
            joint.get('name'),
            joint.find('parent').get('link'),
            joint.get('type'),
        )
    elements = [tip_link]
    link = tip_link
    while link != base_link:
        if link not in parent_joint:
            raise KinematicsError(f'no chain from {base_link} to {tip_link} in {urdf_path}')
        joint, link, _ = parent_joint[link]
        elements += [joint, link]
    return elements[::-1], [parent_joint[e][2] for e in elements[::-1][2::2]]


class ArmKinematics:
    """FK and IK of the chain ``base_link`` .. ``tip_link`` of a URDF."""

    def __init__(
        self, urdf_path, base_link, tip_link, position_tolerance=0.002, orientation_tolerance=0.02
    ):
        elements, _ = chain_elements(urdf_path, base_link, tip_link)
        with warnings.catch_warnings():
            warnings.simplefilter('ignore')
            probe = ikpy.chain.Chain.from_urdf_file(urdf_path, base_elements=elements)
            mask = [link.joint_type != 'fixed' for link in probe.links]
            self.chain = ikpy.chain.Chain.from_urdf_file(
                urdf_path, base_elements=elements, active_links_mask=mask
            )
        self._active = [i for i, m in enumerate(mask) if m]
        self.joint_names = [self.chain.links[i].name for i in self._active]
        self.bounds = [self.chain.links[i].bounds for i in self._active]
        self.position_tolerance = position_tolerance
        self.orientation_tolerance = orientation_tolerance
        # where a search from the current configuration gets stuck (an arm left folded
        # by an earlier motion), it starts again from the middle of every joint's range
        finite = [
            (lo if lo is not None else -np.pi, hi if hi is not None else np.pi)
            for lo, hi in self.bounds
        ]
        self.restart_seeds = [np.array([(lo + hi) / 2 for lo, hi in finite])]

    def _full(self, q):
        full = np.zeros(len(self.chain.links))
        full[self._active] = q
        return full

    def forward(self, q):
        """Tip pose ``(position, rotation)`` in the base frame for joint positions ``q``."""
        frame = self.chain.forward_kinematics(self._full(q))
        return frame[:3, 3].copy(), frame[:3, :3].copy()

    def inverse(self, position, rotation, seed):
        """Joint positions reaching the pose, starting the search at ``seed``.

        Raises KinematicsError when the best solution misses the pose by more than the
        tolerances (an unreachable pose).
        """
        position = np.asarray(position, dtype=float)
        rotation = np.asarray(rotation, dtype=float)
        if not (np.all(np.isfinite(position)) and np.all(np.isfinite(rotation))):
            raise KinematicsError('target pose has NaN or infinite values')
        lo = [b[0] if b[0] is not None else -np.inf for b in self.bounds]
        hi = [b[1] if b[1] is not None else np.inf for b in self.bounds]
        first = None
        for start in [np.asarray(seed, dtype=float)] + self.restart_seeds:
            full = self.chain.inverse_kinematics(
                position,
                rotation,
                orientation_mode='all',
                initial_position=self._full(np.clip(start, lo, hi)),
            )
            q = full[self._active]
            reached, reached_rotation = self.forward(q)
            position_error = float(np.linalg.norm(reached - position))
            cos = (np.trace(reached_rotation.T @ rotation) - 1.0) / 2.0
            angle_error = float(np.arccos(np.clip(cos, -1.0, 1.0)))
            if (
                position_error <= self.position_tolerance
                and angle_error <= self.orientation_tolerance
            ):
                return q
            first = first or (position_error, angle_error)
        raise KinematicsError(
            f'pose unreachable: best solution misses it by {first[0] * 1000:.1f} mm '
            f'and {np.degrees(first[1]):.1f} deg'
        )

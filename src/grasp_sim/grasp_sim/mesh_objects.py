"""Mesh objects made elsewhere, imported as a family of graspable parts with true mass
properties. No pybullet or rclpy import.

pybullet_data's ``random_urdfs/`` holds the 1,000 procedural mesh objects of the grasping
benchmark of Quillen et al. (2018). Each OBJ file is a set of convex pieces (``o
convex_k``); pybullet collides with the compound of their convex hulls, not with the hull
of the whole. Their URDFs carry a placeholder inertia (0.1 kg, ixx = 1, izz = 0) and a
scale of 0.015 (parts about 10 cm across in every direction), so as they stand the cell
would grasp wrong physics. :func:`import_object` makes a fair part of one of them:

- the pieces' hulls (trimesh), their union (manifold3d: the shape pybullet collides with)
  and its mass properties at a drawn material's density;
- turned onto its most probable resting face (trimesh's stable poses of the union), so
  that a spawn at a yaw leaves it lying as it will rest;
- scaled so that the fingers span it (the narrowest width across, at some yaw, within the
  hand's opening less a margin), it is no taller than the fingers reach and no heavier
  than the grip holds;
- optionally a lead insert (a sphere inside the part, away from its centroid), which
  moves the centre of mass where the silhouette does not show it.

The benchmark's own split is kept: objects whose number ends in 0 are its test set
(:func:`benchmark_split`), never used for tuning.
"""

import dataclasses
import math
import os

import numpy as np

SCALE_IN_FILE = 0.015  # the random_urdfs URDFs' mesh scale
OPENING = 0.08  # m: the Panda hand's opening
SPAN_MARGIN = 0.02  # m: the narrowest width across stays this far inside the opening
MAX_HEIGHT = 0.05  # m: the fingers (about 5 cm) reach down the side of the part
EXTENT = (0.06, 0.12)  # m: the longest side across, drawn per object
MAX_MASS = 0.45  # kg: object_world.MAX_MASS (2 x 20 N of grip with friction 0.4)
MIN_MASS = 0.01  # kg: 0.1 N, three times the valuation's lift threshold (0.03 N)
BODY_MATERIALS = {  # density kg/m^3, lateral friction, spinning friction, rgba
    'beech': (700.0, 0.5, 0.001, (0.85, 0.65, 0.40, 1.0)),
    'red_plastic': (1050.0, 0.4, 0.001, (0.85, 0.10, 0.10, 1.0)),
    'blue_plastic': (1050.0, 0.4, 0.001, (0.10, 0.25, 0.85, 1.0)),
    'green_plastic': (1050.0, 0.4, 0.001, (0.10, 0.60, 0.20, 1.0)),
}
LEAD = 11340.0  # kg/m^3
INSERT_RADIUS = (0.004, 0.010)  # m: the insert's sphere, as large as the part allows
VOXEL = 0.001  # m: the grid on which an insert's place is found


def benchmark_split(number):
    """'test' for the benchmark's test objects (number ending in 0), else 'train'."""
    return 'test' if int(number) % 10 == 0 else 'train'


def obj_pieces(path):
    """The vertices of each piece (``o`` or ``g`` group) of an OBJ file, in file units:
    a list of (n, 3) arrays. Only ``v`` and ``f`` lines matter to the collision shape."""
    vertices, pieces, current = [], [], None
    with open(path) as f:
        for line in f:
            words = line.split()
            if not words:
                continue
            if words[0] == 'v':
                vertices.append([float(w) for w in words[1:4]])
            elif words[0] in ('o', 'g'):
                current = None
            elif words[0] == 'f':
                if current is None:
                    current = []
                    pieces.append(current)
                current.extend(int(w.split('/')[0]) for w in words[1:])
    if not pieces:
        raise ValueError(f'{path}: no faces')
    vertices = np.asarray(vertices, float)
    out = []
    for indices in pieces:
        indices = np.asarray(indices)
        indices = np.where(indices < 0, len(vertices) + indices + 1, indices)  # relative
        out.append(vertices[np.unique(indices) - 1])
    return out


def _hulls(pieces):
    import trimesh

    return [trimesh.convex.convex_hull(p) for p in pieces if len(p) >= 4]


def _union(hulls):
    import trimesh

    return trimesh.boolean.union(hulls, engine='manifold') if len(hulls) > 1 else hulls[0]


def narrowest_width(points_xy, step_deg=2.0):
    """The narrowest width of a point set across any direction (m) and that direction's
    angle (rad): what the fingers must span when they close along it."""
    best = (math.inf, 0.0)
    for angle in np.radians(np.arange(0.0, 180.0, step_deg)):
        d = points_xy @ np.array([math.cos(angle), math.sin(angle)])
        best = min(best, (float(d.max() - d.min()), float(angle)))
    return best


@dataclasses.dataclass(frozen=True)
class MeshPart:
    """An imported part: its pieces' hull vertices in its own frame (origin at the centre
    of its footprint's bounding box on the table, z up, m), its true mass properties and
    material."""

    name: str
    source: str
    pieces: tuple  # (n, 3) arrays, m
    material: str
    mass: float  # kg
    center_of_mass: np.ndarray  # m, part frame
    inertia: np.ndarray  # kg m^2, about the centre of mass, part frame axes
    insert: tuple | None  # (centre xyz m, radius m) of a lead sphere, or None
    scale: float  # of the source file's units

    def bounds(self):
        points = np.vstack(self.pieces)
        return points.min(axis=0), points.max(axis=0)

    def summary(self, family, split):
        """The manifest row (as :meth:`grasp_sim.object_world.WorldObject.summary`)."""
        low, high = self.bounds()
        insert = '' if self.insert is None else f', lead insert r {self.insert[1] * 1000:.0f} mm'
        return dict(
            name=self.name,
            family=family,
            split=split,
            description=(
                f'{os.path.basename(self.source)} x{self.scale:.4f}, {self.material}{insert}'
            ),
            mass=round(self.mass, 6),
            center_of_mass=[round(float(v), 6) for v in self.center_of_mass],
            bbox_min=[round(float(v), 6) for v in low],
            bbox_max=[round(float(v), 6) for v in high],
        )


def _sphere_inertia(mass, radius):
    return np.eye(3) * 0.4 * mass * radius * radius


def _shifted(inertia, mass, offset):
    """Inertia about a point ``offset`` away from the centre of mass (parallel axes)."""
    offset = np.asarray(offset, float)
    return inertia + mass * (offset @ offset * np.eye(3) - np.outer(offset, offset))


def _insert_site(hulls, centroid, radius_range, rng):
    """Where a lead sphere moves the centre of mass farthest: ``(centre, radius)`` or None.
    On a voxel grid of the union of hulls, each inside point takes the largest radius in
    the range that stays inside; the shift it gives grows with radius^3 x its distance
    from the centroid across the table, and the site is drawn among the best tenth."""
    from scipy import ndimage

    low = np.min([h.bounds[0] for h in hulls], axis=0) - VOXEL
    high = np.max([h.bounds[1] for h in hulls], axis=0) + VOXEL
    axes = [np.arange(a, b, VOXEL) for a, b in zip(low, high, strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1)
    points = grid.reshape(-1, 3)
    inside = np.zeros(len(points), bool)
    for h in hulls:
        equations = _hull_equations(h)
        inside |= np.all(points @ equations[:, :3].T + equations[:, 3] <= 0.0, axis=1)
    depth = ndimage.distance_transform_edt(inside.reshape(grid.shape[:3])).reshape(-1) * VOXEL
    radius = np.minimum(depth - VOXEL, radius_range[1])
    fits = np.flatnonzero(radius >= radius_range[0])
    if not len(fits):
        return None
    shift = radius[fits] ** 3 * np.hypot(*(points[fits, :2] - centroid[:2]).T)
    best = fits[shift >= np.quantile(shift, 0.9)]
    k = rng.choice(best)
    return points[k], float(radius[k])


def _hull_equations(hull):
    """Outward face planes ``(n, 4)``: ``n . x + d <= 0`` inside a convex mesh."""
    from scipy.spatial import ConvexHull

    return ConvexHull(hull.vertices).equations


def import_object(source, name, rng, insert=False):
    """A :class:`MeshPart` from the OBJ file ``source`` (random_urdfs' units), drawn with
    ``rng``: material, longest side, and where the insert goes when ``insert``. Raises
    ValueError when no scale makes it fit the hand."""
    label = os.path.basename(source)
    hulls = _hulls([p * SCALE_IN_FILE for p in obj_pieces(source)])
    union = _union(hulls)
    if not union.is_volume:
        raise ValueError(f'{label}: the union of its pieces is not a closed volume')
    poses, probabilities = union.compute_stable_poses()
    rest = poses[int(np.argmax(probabilities))]
    hulls = [h.copy().apply_transform(rest) for h in hulls]
    union = union.copy().apply_transform(rest)
    points = np.vstack([h.vertices for h in hulls])
    width, _ = narrowest_width(points[:, :2])
    extent = float(max(np.ptp(points[:, 0]), np.ptp(points[:, 1])))
    height = float(np.ptp(points[:, 2]))
    wanted = float(rng.uniform(*EXTENT)) / extent
    scale = min(wanted, (OPENING - SPAN_MARGIN) / width, MAX_HEIGHT / height)
    material = str(rng.choice(sorted(BODY_MATERIALS)))
    density = BODY_MATERIALS[material][0]
    # the part's frame: the footprint's box centred on the origin, the bottom on z = 0
    transform = np.eye(4)
    transform[:3, :3] *= scale
    scaled = points * scale
    low, high = scaled.min(axis=0), scaled.max(axis=0)
    transform[:3, 3] = [-(low[0] + high[0]) / 2, -(low[1] + high[1]) / 2, -low[2]]
    hulls = [h.copy().apply_transform(transform) for h in hulls]
    union = union.copy().apply_transform(transform)
    mass = float(union.volume * density)
    com = np.asarray(union.center_mass, float)
    inertia = np.asarray(union.moment_inertia, float) * density  # about com, unit density
    placed = None
    if insert:
        placed = _insert_site(hulls, com, INSERT_RADIUS, rng)
        if placed is not None:
            centre, radius = placed
            extra = (LEAD - density) * 4.0 / 3.0 * math.pi * radius**3
            total = mass + extra
            new_com = (mass * com + extra * centre) / total
            inertia = _shifted(inertia, mass, com - new_com) + _shifted(
                _sphere_inertia(extra, radius), extra, centre - new_com
            )
            mass, com = total, new_com
            placed = (tuple(float(v) for v in centre), radius)
    if mass > MAX_MASS:
        raise ValueError(f'{label}: {mass:.3f} kg at the scale that fits the hand')
    if mass < MIN_MASS:
        raise ValueError(
            f'{label}: {mass * 1000:.1f} g at the scale that fits the hand, too light for '
            'the wrist to weigh'
        )
    return MeshPart(
        name=name,
        source=os.path.abspath(source),
        pieces=tuple(np.asarray(h.vertices, float) for h in hulls),
        material=material,
        mass=mass,
        center_of_mass=com,
        inertia=inertia,
        insert=placed,
        scale=scale * SCALE_IN_FILE,
    )


def part_obj(part):
    """OBJ text of a part: each piece as its convex hull, one ``o`` group each, in m (so
    that pybullet builds the same compound of hulls from it)."""
    import trimesh

    lines = [f'# {part.name}: the convex pieces of {os.path.basename(part.source)}, in m']
    offset = 1
    for k, vertices in enumerate(part.pieces):
        hull = trimesh.convex.convex_hull(vertices)
        lines.append(f'o convex_{k}')
        lines += [f'v {x:.7g} {y:.7g} {z:.7g}' for x, y, z in hull.vertices]
        lines += [f'f {a + offset} {b + offset} {c + offset}' for a, b, c in hull.faces]
        offset += len(hull.vertices)
    return '\n'.join(lines) + '\n'


def part_urdf(part, mesh_file):
    """URDF text of a part: its true inertial, friction, and the mesh as visual and
    collision."""
    density, lateral, spinning, rgba = BODY_MATERIALS[part.material]
    com, i = part.center_of_mass, part.inertia
    geometry = f'<mesh filename="{mesh_file}" scale="1 1 1"/>'
    colour = ' '.join(f'{c:.3g}' for c in rgba)
    return '\n'.join(
        [
            '<?xml version="1.0"?>',
            f'<robot name="{part.name}">',
            '  <link name="base">',
            '    <inertial>',
            f'      <origin xyz="{com[0]:.6g} {com[1]:.6g} {com[2]:.6g}" rpy="0 0 0"/>',
            f'      <mass value="{part.mass:.6g}"/>',
            f'      <inertia ixx="{i[0, 0]:.6g}" ixy="{i[0, 1]:.6g}" ixz="{i[0, 2]:.6g}" '
            f'iyy="{i[1, 1]:.6g}" iyz="{i[1, 2]:.6g}" izz="{i[2, 2]:.6g}"/>',
            '    </inertial>',
            '    <contact>',
            f'      <lateral_friction value="{lateral:.6g}"/>',
            f'      <spinning_friction value="{spinning:.6g}"/>',
            '    </contact>',
            '    <visual>',
            f'      <geometry>{geometry}</geometry>',
            f'      <material name="{part.material}"><color rgba="{colour}"/></material>',
            '    </visual>',
            '    <collision>',
            f'      <geometry>{geometry}</geometry>',
            '    </collision>',
            '  </link>',
            '</robot>',
            '',
        ]
    )

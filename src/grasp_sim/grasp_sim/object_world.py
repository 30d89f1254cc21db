"""A procedural object world: seeded families of graspable parts, split train / test.

No pybullet or rclpy import (the physics check that every object can be grasped is
:mod:`grasp_sim.graspability`). Each object is a catalog entry (:mod:`grasp_sim.catalog`:
primitives with materials), so that its URDF carries its true mass, centre of mass and
inertia. Families:

- ``straight``: a Baufix-like ledge of 3-7 holes, with up to two cubes, nuts or bolts on
  it (the centre of mass moves to the heavy side);
- ``l_shape``, ``t_shape``, ``cross``: a second ledge butted square against the first at
  its end, its middle, or on both sides of its middle;
- ``offset``: two ledges side by side, shifted along their length (a step);
- ``dense_insert``: a ledge with steel or lead plugs in holes off its centre: the
  silhouette is a plain ledge, the centre of mass is not where vision assumes it;
- ``box``, ``cylinder`` (standing): random sizes and densities;
- ``cone``: a Kamon-style generalized cone lying flat, a bar whose width and height
  follow one smooth profile (height proportional to width, as for a round cross
  section), so that the thick end pulls the centre of mass off the centre of area.

A split is a seed and a list of families; the test split holds families the train split
lacks (``HELD_OUT``), and its seed is never used to choose a default.
"""

import dataclasses
import math

import numpy as np

from grasp_sim import catalog

LEDGE = {'pitch': 0.025, 'width': 0.022, 'thickness': 0.010, 'hole': 0.012}
# kg/m^3, Coulomb friction, torsional friction (m), colour
MATERIALS = {
    'beech': (700.0, 0.5, 0.001, (0.85, 0.65, 0.40, 1.0)),
    'red_plastic': (1050.0, 0.4, 0.001, (0.85, 0.10, 0.10, 1.0)),
    'yellow_plastic': (1050.0, 0.4, 0.001, (0.95, 0.80, 0.10, 1.0)),
    'blue_plastic': (1050.0, 0.4, 0.001, (0.10, 0.25, 0.85, 1.0)),
    'green_plastic': (1050.0, 0.4, 0.001, (0.10, 0.60, 0.20, 1.0)),
    'steel': (7850.0, 0.4, 0.001, (0.55, 0.57, 0.60, 1.0)),
    'lead': (11340.0, 0.4, 0.001, (0.35, 0.36, 0.40, 1.0)),
}
WOODS = ('beech', 'red_plastic', 'yellow_plastic', 'blue_plastic', 'green_plastic')
FAMILIES = (
    'straight',
    'l_shape',
    't_shape',
    'cross',
    'offset',
    'dense_insert',
    'box',
    'cylinder',
    'cone',
    'heavy_end',
    'u_shape',
)
# in the test split only: the last two are issue 43's heavy ends and concave parts
HELD_OUT = ('cross', 'offset', 'cone', 'heavy_end', 'u_shape')


@dataclasses.dataclass(frozen=True)
class Split:
    name: str
    seed: int
    families: tuple
    count: int


SPLITS = {
    'train': Split('train', 1000, tuple(f for f in FAMILIES if f not in HELD_OUT), 24),
    'test': Split('test', 2000, FAMILIES, 55),
}
MAX_MASS = 0.45  # kg: held by 2 x 20 N of grip with friction 0.4 with room for torque
MAX_EXTENT = 0.20  # m: the longest side, to stay in the hand camera's view


def _ledge(holes, material, xyz=(0.0, 0.0, 0.0), yaw=0.0):
    return {
        'type': 'ledge',
        'holes': int(holes),
        'material': str(material),
        'xyz': [float(v) for v in xyz],
        'rpy': [0.0, 0.0, float(yaw)],
    }


def _box(size, xyz, material, yaw=0.0):
    return {
        'type': 'box',
        'size': [float(v) for v in size],
        'xyz': [float(v) for v in xyz],
        'rpy': [0.0, 0.0, float(yaw)],
        'material': str(material),
    }


def _cylinder(radius, length, xyz, material):
    return {
        'type': 'cylinder',
        'radius': float(radius),
        'length': float(length),
        'xyz': [float(v) for v in xyz],
        'material': str(material),
    }


def _hole_x(holes, k):
    return (k - (holes - 1) / 2.0) * LEDGE['pitch']


def _attachment(rng, holes, k):
    """A cube, nut or bolt(+nut) standing on hole ``k`` of a ledge lying along x."""
    x, top = _hole_x(holes, k), LEDGE['thickness']
    kind = rng.choice(['cube', 'nut', 'bolt'])
    if kind == 'cube':
        return [_box((0.025, 0.025, 0.025), (x, 0, top + 0.0125), 'yellow_plastic')]
    if kind == 'nut':
        return [_box((0.020, 0.020, 0.012), (x, 0, top + 0.006), 'blue_plastic')]
    return [
        _cylinder(0.0035, 0.030, (x, 0, top + 0.015), 'red_plastic'),
        _cylinder(0.010, 0.008, (x, 0, top + 0.034), 'red_plastic'),
        _box((0.020, 0.020, 0.012), (x, 0, top + 0.006), 'blue_plastic'),
    ]


def straight(rng):
    holes = int(rng.integers(3, 8))
    parts = [_ledge(holes, rng.choice(WOODS))]
    on = rng.choice(holes, size=int(rng.integers(0, 3)), replace=False)
    for k in on:
        parts += _attachment(rng, holes, int(k))
    return f'ledge of {holes} holes with {len(on)} parts on it', parts


def _butted(rng, x_of_b, sides, longest_arm=4):
    """Ledge a along x, ledge b along y butted against a's side(s) at x = x_of_b(a)."""
    a, b = int(rng.integers(3, 8)), int(rng.integers(2, longest_arm + 1))
    wood = rng.choice(WOODS)
    x = x_of_b(a)
    half = LEDGE['width'] / 2 + b * LEDGE['pitch'] / 2
    parts = [_ledge(a, wood)] + [
        _ledge(b, wood, (x, side * half, 0.0), math.pi / 2) for side in sides
    ]
    return a, b, parts


def l_shape(rng):
    end = float(rng.choice([-1.0, 1.0]))
    a, b, parts = _butted(rng, lambda a: end * _hole_x(a, a - 1), [float(rng.choice([-1.0, 1.0]))])
    return f'L of a {a}-hole and a {b}-hole ledge', parts


def t_shape(rng):
    a, b, parts = _butted(rng, lambda a: _hole_x(a, int(rng.integers(1, a - 1))), [1.0])
    return f'T of a {a}-hole and a {b}-hole ledge', parts


def cross(rng):
    a, b, parts = _butted(rng, lambda a: _hole_x(a, a // 2), [-1.0, 1.0], longest_arm=3)
    return f'cross of a {a}-hole ledge and two {b}-hole arms', parts


def offset(rng):
    a, b = int(rng.integers(3, 8)), int(rng.integers(3, 8))
    wood = rng.choice(WOODS)
    shift = float(rng.integers(1, max(2, min(a, b)))) * LEDGE['pitch']
    parts = [
        _ledge(a, wood, (-shift / 2, -LEDGE['width'] / 2, 0.0)),
        _ledge(b, wood, (shift / 2, LEDGE['width'] / 2, 0.0)),
    ]
    return f'a {a}-hole and a {b}-hole ledge side by side, {shift * 1000:.0f} mm apart', parts


def dense_insert(rng):
    holes = int(rng.integers(3, 8))
    metal = str(rng.choice(['steel', 'lead']))
    side = float(rng.choice([-1.0, 1.0]))
    count = int(rng.integers(1, 3)) if holes > 4 else 1
    chosen = [holes - 1 - k for k in range(count)]  # from the end on the +x side
    parts = [_ledge(holes, rng.choice(WOODS))]
    for k in chosen:
        parts.append(
            _cylinder(
                LEDGE['hole'] / 2 * 0.95,
                LEDGE['thickness'],
                (side * _hole_x(holes, k), 0.0, LEDGE['thickness'] / 2),
                metal,
            )
        )
    return f'ledge of {holes} holes with {count} {metal} plug(s) at one end', parts


def heavy_end(rng):
    """A short ledge with a steel bolt, its head and a steel nut on an end hole: most of the
    weight at one tip and the tallest part there, where a descent meets it first."""
    holes = int(rng.integers(3, 6))
    x, top = _hole_x(holes, holes - 1) * float(rng.choice([-1.0, 1.0])), LEDGE['thickness']
    shank = float(rng.uniform(0.025, 0.040))
    parts = [
        _ledge(holes, rng.choice(WOODS)),
        _box((0.020, 0.020, 0.012), (x, 0, top + 0.006), 'steel'),
        _cylinder(0.0035, shank, (x, 0, top + shank / 2), 'steel'),
        _cylinder(0.010, 0.008, (x, 0, top + shank + 0.004), 'steel'),
    ]
    return f'ledge of {holes} holes with a steel bolt of {shank * 1000:.0f} mm at one end', parts


def u_shape(rng):
    """A U of ledges: a base along x and two arms along y at its ends, on one side. The
    shape is concave (the fingers can close on one arm, a thin part of a wide object) and
    its centre of mass lies off the material, between the arms."""
    a, b = int(rng.integers(4, 8)), int(rng.integers(2, 4))
    wood = rng.choice(WOODS)
    side = float(rng.choice([-1.0, 1.0]))
    y = side * (LEDGE['width'] / 2 + b * LEDGE['pitch'] / 2)
    end = _hole_x(a, a - 1)
    parts = [_ledge(a, wood)] + [_ledge(b, wood, (x, y, 0.0), math.pi / 2) for x in (-end, end)]
    return f'U of a {a}-hole ledge and two {b}-hole arms', parts


def _random_material(rng, name):
    density = float(np.exp(rng.uniform(math.log(300.0), math.log(3000.0))))
    friction = float(rng.uniform(0.35, 0.6))
    grey = float(rng.uniform(0.3, 0.9))
    return name, (density, friction, 0.001, (grey, float(rng.uniform(0.2, 0.9)), 0.3, 1.0))


def box(rng):
    size = (rng.uniform(0.025, 0.15), rng.uniform(0.015, 0.06), rng.uniform(0.010, 0.04))
    return f'box {size[0] * 1000:.0f} x {size[1] * 1000:.0f} x {size[2] * 1000:.0f} mm', [
        _box(size, (0, 0, size[2] / 2), 'own')
    ]


def cylinder(rng):
    radius, height = rng.uniform(0.010, 0.03), rng.uniform(0.010, 0.04)
    return f'cylinder of radius {radius * 1000:.0f} mm, {height * 1000:.0f} mm tall', [
        _cylinder(radius, height, (0, 0, height / 2), 'own')
    ]


def cone(rng, slices=9):
    """A bar along x of ``slices`` boxes whose width runs from w0 to w1 along a quadratic
    profile and whose height is proportional to the width."""
    length = rng.uniform(0.08, 0.16)
    w0, w1 = rng.uniform(0.012, 0.025), rng.uniform(0.03, 0.055)
    bulge = rng.uniform(-0.3, 0.3)
    ratio = rng.uniform(0.4, 0.7)
    sign = float(rng.choice([-1.0, 1.0]))
    parts = []
    for i in range(slices):
        t = (i + 0.5) / slices
        width = w0 + (w1 - w0) * t + bulge * (w1 - w0) * t * (1 - t) * 4
        height = max(0.008, ratio * width)
        x = sign * (t - 0.5) * length
        parts.append(_box((length / slices, width, height), (x, 0, height / 2), 'own'))
    return (
        f'generalized cone {length * 1000:.0f} mm, {w0 * 1000:.0f} to {w1 * 1000:.0f} mm wide',
        parts,
    )


MAKERS = {
    'straight': straight,
    'l_shape': l_shape,
    't_shape': t_shape,
    'cross': cross,
    'offset': offset,
    'dense_insert': dense_insert,
    'box': box,
    'cylinder': cylinder,
    'cone': cone,
    'heavy_end': heavy_end,
    'u_shape': u_shape,
}


@dataclasses.dataclass
class WorldObject:
    name: str
    family: str
    split: str
    description: str
    entry: catalog.CatalogObject

    def summary(self):
        """The manifest row: name, family, mass (kg), centre of mass and bounding box (m,
        in the object's frame: origin at its footprint's centre, z up)."""
        mass, com, _ = self.entry.mass_properties()
        low, high = footprint_bounds(self.entry)
        return dict(
            name=self.name,
            family=self.family,
            split=self.split,
            description=self.description,
            mass=round(float(mass), 6),
            center_of_mass=[round(float(v), 6) for v in com],
            bbox_min=[round(float(v), 6) for v in low],
            bbox_max=[round(float(v), 6) for v in high],
        )


def footprint_bounds(obj):
    """Axis-aligned bounds ``(low, high)`` of an object's primitives (yaw-only rotations)."""
    low, high = np.full(3, np.inf), np.full(3, -np.inf)
    for p in obj.primitives:
        if p.kind == 'box':
            half = np.abs(p.rotation) @ (np.asarray(p.size) / 2)
        else:
            radius, length = p.size
            half = np.array([radius, radius, length / 2])
        low, high = np.minimum(low, p.xyz - half), np.maximum(high, p.xyz + half)
    return low, high


def occupancy(obj, resolution=0.001):
    """The object's footprint on a grid: ``(mask, x0, y0)``, mask[i, j] covers the cell at
    x0 + j * resolution, y0 + i * resolution."""
    low, high = footprint_bounds(obj)
    xs = np.arange(low[0] - 0.002, high[0] + 0.002, resolution)
    ys = np.arange(low[1] - 0.002, high[1] + 0.002, resolution)
    gx, gy = np.meshgrid(xs, ys)
    mask = np.zeros(gx.shape, bool)
    for p in obj.primitives:
        dx, dy = gx - p.xyz[0], gy - p.xyz[1]
        if p.kind == 'box':
            c, s = p.rotation[0, 0], p.rotation[1, 0]
            u, v = c * dx + s * dy, -s * dx + c * dy
            mask |= (np.abs(u) <= p.size[0] / 2) & (np.abs(v) <= p.size[1] / 2)
        else:
            mask |= dx * dx + dy * dy <= p.size[0] ** 2
    return mask, xs[0], ys[0]


def fits_the_hand(obj):
    """Why an object is not a fair part for this hand and camera (too heavy, too long), or
    '' when it is; whether the fingers span it somewhere is the physics check's
    (:mod:`grasp_sim.graspability`)."""
    mass, _, _ = obj.mass_properties()
    low, high = footprint_bounds(obj)
    extent = float(max((high - low)[:2]))
    if mass > MAX_MASS:
        return f'mass {mass:.3f} kg > {MAX_MASS} kg'
    if extent > MAX_EXTENT:
        return f'{extent * 1000:.0f} mm long > {MAX_EXTENT * 1000:.0f} mm'
    return ''


def _catalog_data(entries):
    materials = {
        k: dict(density=d, lateral_friction=f, spinning_friction=s, rgba=list(c))
        for k, (d, f, s, c) in MATERIALS.items()
    }
    objects = {}
    for name, description, parts, own in entries:
        if own is not None:
            key, (d, f, s, c) = own
            materials[key] = dict(density=d, lateral_friction=f, spinning_friction=s, rgba=list(c))
            parts = [dict(p, material=key) if p['material'] == 'own' else p for p in parts]
        objects[name] = {'description': description, 'parts': parts}
    return {'materials': materials, 'ledge': dict(LEDGE), 'objects': objects}


def draw(split, family, index, attempt=0):
    """One object of ``family``: ``(name, description, parts, own material or None)``,
    drawn from the split's seed, the family and the index (and a retry count)."""
    rng = np.random.default_rng([split.seed, FAMILIES.index(family), index, attempt])
    name = f'{split.name}_{family}_{index:02d}'
    own = (
        _random_material(rng, f'{name}_material')
        if family in ('box', 'cylinder', 'cone')
        else None
    )
    description, parts = MAKERS[family](rng)
    return name, description, parts, own


def generate(split, accept=None, max_attempts=20):
    """The objects of a split: ``count`` objects spread over its families in turn, each
    redrawn until it fits the hand and ``accept(world_object)`` (a physics check) says
    ''; returns ``(objects, catalog_data, rejected)``, rejected a list of (name, reason)."""
    objects, entries, rejected = [], [], []
    for index in range(split.count):
        family = split.families[index % len(split.families)]
        for attempt in range(max_attempts):
            entry = draw(split, family, index, attempt)
            parsed = catalog.parse(_catalog_data([entry]))[entry[0]]
            candidate = WorldObject(entry[0], family, split.name, entry[1], parsed)
            reason = fits_the_hand(parsed) or (accept(candidate) if accept else '')
            if not reason:
                objects.append(candidate)
                entries.append(entry)
                break
            rejected.append((entry[0], reason))
        else:
            raise RuntimeError(
                f'{split.name} {family} #{index}: no object passed in {max_attempts} draws'
            )
    return objects, _catalog_data(entries), rejected

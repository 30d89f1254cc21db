"""The object catalog: Baufix-like parts defined in a data file, turned into URDF.

No pybullet or rclpy import. Each catalog object is a list of primitive parts (boxes,
cylinders, ledges with square holes) with materials; :func:`object_urdf` writes one
rigid URDF link with a collision and visual element per primitive and an ``<inertial>``
computed from the primitives' volumes and densities (so the centre of mass of an
aggregate lies where its heavy parts are).
"""

import dataclasses
import math

import numpy as np
import yaml

from grasp_common.angles import rpy_matrix


class CatalogError(ValueError):
    """The catalog file or an object in it is malformed."""


@dataclasses.dataclass
class Primitive:
    kind: str  # 'box' or 'cylinder' (axis along the part's z)
    size: tuple  # box: (x, y, z); cylinder: (radius, length)
    xyz: np.ndarray  # m, part origin (its centre) in the object frame
    rotation: np.ndarray  # 3x3, part frame in the object frame
    rpy: tuple
    material: str

    def volume(self):
        if self.kind == 'box':
            return float(np.prod(self.size))
        radius, length = self.size
        return math.pi * radius**2 * length

    def inertia_about_centre(self, mass):
        """Inertia tensor about the part's centre, in the object frame."""
        if self.kind == 'box':
            x, y, z = self.size
            local = np.diag([y * y + z * z, x * x + z * z, x * x + y * y]) * mass / 12.0
        else:
            r, h = self.size
            side = mass * (3 * r * r + h * h) / 12.0
            local = np.diag([side, side, mass * r * r / 2.0])
        return self.rotation @ local @ self.rotation.T


@dataclasses.dataclass
class CatalogObject:
    name: str
    description: str
    primitives: list
    materials: dict

    def mass_properties(self):
        """Return ``(mass, centre_of_mass, inertia_about_com)`` in the object frame."""
        masses = [self.materials[p.material]['density'] * p.volume() for p in self.primitives]
        mass = sum(masses)
        com = sum(m * p.xyz for m, p in zip(masses, self.primitives, strict=True)) / mass
        inertia = np.zeros((3, 3))
        for m, p in zip(masses, self.primitives, strict=True):
            r = p.xyz - com
            inertia += p.inertia_about_centre(m) + m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
        return mass, com, inertia

    def friction(self):
        """Friction of the object: that of its heaviest material."""
        volume = {}
        for p in self.primitives:
            volume[p.material] = (
                volume.get(p.material, 0.0) + p.volume() * self.materials[p.material]['density']
            )
        main = max(volume, key=volume.get)
        return (
            self.materials[main]['lateral_friction'],
            self.materials[main]['spinning_friction'],
        )


_rotation = rpy_matrix  # URDF's rpy (grasp_common.angles)


def _vector(value, where, length=3):
    if (
        not isinstance(value, (list, tuple))
        or len(value) != length
        or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in value)
    ):
        raise CatalogError(f'{where}: expected {length} finite numbers, got {value!r}')
    return tuple(float(v) for v in value)


def _positive(value, where):
    if not isinstance(value, (int, float)) or not value > 0 or not math.isfinite(value):
        raise CatalogError(f'{where}: expected a positive number, got {value!r}')
    return float(value)


def _ledge_boxes(holes, geometry):
    """Boxes (centre x, length x, y offset, width y) of a ledge with square holes.

    Two rails the ledge's whole length and, between them, a block before, between and
    after the holes: the same solid as a row of rail pieces beside each hole, with
    ``holes + 3`` boxes instead of ``3 holes + 1``. Each box is one more compound child
    that meets the table and the fingers (a box on a face makes up to four contact
    points), so fewer boxes make every physics step cheaper; the long faces the fingers
    close on are one box each, with no seams between pieces.
    """
    pitch, width, hole = geometry['pitch'], geometry['width'], geometry['hole']
    length = holes * pitch
    rail = (width - hole) / 2.0
    boxes = [(0.0, length, side * (hole + rail) / 2.0, rail) for side in (-1, 1)]
    edges = [-length / 2.0]
    for i in range(holes):
        centre = (i - (holes - 1) / 2.0) * pitch
        edges += [centre - hole / 2.0, centre + hole / 2.0]
    edges.append(length / 2.0)
    for k in range(0, len(edges), 2):  # between the rails: solid blocks between the holes
        a, b = edges[k], edges[k + 1]
        boxes.append(((a + b) / 2.0, b - a, 0.0, hole))
    return boxes


def _primitives(part, where, catalog):
    kind = part.get('type')
    material = part.get('material')
    if material not in catalog['materials']:
        raise CatalogError(f'{where}: unknown material {material!r}')
    xyz = np.array(_vector(part.get('xyz', [0, 0, 0]), f'{where}.xyz'))
    rpy = _vector(part.get('rpy', [0, 0, 0]), f'{where}.rpy')
    rotation = _rotation(rpy)
    if kind == 'box':
        size = tuple(
            _positive(v, f'{where}.size') for v in _vector(part.get('size'), f'{where}.size')
        )
        return [Primitive('box', size, xyz, rotation, rpy, material)]
    if kind == 'cylinder':
        size = (
            _positive(part.get('radius'), f'{where}.radius'),
            _positive(part.get('length'), f'{where}.length'),
        )
        return [Primitive('cylinder', size, xyz, rotation, rpy, material)]
    if kind == 'ledge':
        holes = part.get('holes')
        if not isinstance(holes, int) or not 1 <= holes <= 20:
            raise CatalogError(f'{where}: ledge holes must be an integer from 1 to 20')
        geometry = catalog['ledge']
        thickness = geometry['thickness']
        result = []
        for cx, lx, cy, wy in _ledge_boxes(holes, geometry):
            centre = xyz + rotation @ np.array([cx, cy, thickness / 2.0])
            result.append(Primitive('box', (lx, wy, thickness), centre, rotation, rpy, material))
        return result
    raise CatalogError(f'{where}: unknown part type {kind!r} (box, cylinder, ledge)')


def load(path):
    """Read a catalog file; returns ``{name: CatalogObject}``."""
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as error:
        raise CatalogError(f'cannot read catalog {path}: {error}') from None
    return parse(data)


def parse(data):
    if not isinstance(data, dict) or not isinstance(data.get('objects'), dict):
        raise CatalogError("catalog must be a mapping with 'materials', 'ledge' and 'objects'")
    materials = data.get('materials') or {}
    for name, material in materials.items():
        for key in ('density', 'lateral_friction', 'spinning_friction'):
            _positive(material.get(key), f'materials.{name}.{key}')
        material['rgba'] = list(
            _vector(material.get('rgba', [0.5, 0.5, 0.5, 1]), f'materials.{name}.rgba', 4)
        )
    data['materials'] = materials
    ledge = data.get('ledge') or {}
    for key in ('pitch', 'width', 'thickness', 'hole'):
        _positive(ledge.get(key), f'ledge.{key}')
    if ledge['hole'] >= ledge['width'] or ledge['hole'] >= ledge['pitch']:
        raise CatalogError('ledge.hole must be smaller than the width and the pitch')
    objects = {}
    for name, entry in data['objects'].items():
        parts = (entry or {}).get('parts')
        if not isinstance(parts, list) or not parts:
            raise CatalogError(f'objects.{name}: needs a non-empty list of parts')
        primitives = []
        for i, part in enumerate(parts):
            if not isinstance(part, dict):
                raise CatalogError(f'objects.{name}.parts[{i}]: must be a mapping')
            primitives += _primitives(part, f'objects.{name}.parts[{i}]', data)
        objects[name] = CatalogObject(name, entry.get('description', ''), primitives, materials)
    return objects


def object_urdf(obj):
    """URDF text of one catalog object: one link, its true mass properties."""
    mass, com, inertia = obj.mass_properties()
    lines = [
        '<?xml version="1.0"?>',
        f'<robot name="{obj.name}">',
        '  <link name="base">',
        '    <inertial>',
        f'      <origin xyz="{com[0]:.6g} {com[1]:.6g} {com[2]:.6g}" rpy="0 0 0"/>',
        f'      <mass value="{mass:.6g}"/>',
        f'      <inertia ixx="{inertia[0, 0]:.6g}" ixy="{inertia[0, 1]:.6g}" '
        f'ixz="{inertia[0, 2]:.6g}" iyy="{inertia[1, 1]:.6g}" iyz="{inertia[1, 2]:.6g}" '
        f'izz="{inertia[2, 2]:.6g}"/>',
        '    </inertial>',
    ]
    # friction in the file too, so that the URDF spawned by path behaves as by name
    lateral, spinning = obj.friction()
    lines += [
        '    <contact>',
        f'      <lateral_friction value="{lateral:.6g}"/>',
        f'      <spinning_friction value="{spinning:.6g}"/>',
        '    </contact>',
    ]
    for k, p in enumerate(obj.primitives):
        if p.kind == 'box':
            geometry = '<box size="{:.6g} {:.6g} {:.6g}"/>'.format(*p.size)
        else:
            geometry = '<cylinder radius="{:.6g}" length="{:.6g}"/>'.format(*p.size)
        origin = '<origin xyz="{:.6g} {:.6g} {:.6g}" rpy="{:.6g} {:.6g} {:.6g}"/>'.format(
            *p.xyz, *p.rpy
        )
        rgba = ' '.join(f'{c:.3g}' for c in obj.materials[p.material]['rgba'])
        lines += [
            f'    <visual name="v{k}">',
            f'      {origin}',
            f'      <geometry>{geometry}</geometry>',
            f'      <material name="{p.material}"><color rgba="{rgba}"/></material>',
            '    </visual>',
            f'    <collision name="c{k}">',
            f'      {origin}',
            f'      <geometry>{geometry}</geometry>',
            '    </collision>',
        ]
    lines += ['  </link>', '</robot>', '']
    return '\n'.join(lines)

"""The object catalog: mass properties from primitives, URDF that pybullet loads as is."""

import math
import os

import numpy as np
import pybullet as pb
import pytest

from grasp_sim import catalog

CATALOG = os.path.join(os.path.dirname(__file__), '..', 'objects', 'catalog.yaml')
MATERIALS = {'wood': {'density': 500.0, 'lateral_friction': 0.5, 'spinning_friction': 0.001}}
LEDGE = {'pitch': 0.025, 'width': 0.022, 'thickness': 0.010, 'hole': 0.012}


def one(parts):
    data = {
        'materials': {k: dict(v) for k, v in MATERIALS.items()},
        'ledge': dict(LEDGE),
        'objects': {'x': {'parts': parts}},
    }
    return catalog.parse(data)['x']


def test_box_mass_and_inertia_by_hand():
    obj = one(
        [{'type': 'box', 'size': [0.1, 0.02, 0.01], 'xyz': [0, 0, 0.005], 'material': 'wood'}]
    )
    mass, com, inertia = obj.mass_properties()
    assert mass == pytest.approx(500.0 * 0.1 * 0.02 * 0.01)
    assert com == pytest.approx([0, 0, 0.005])
    assert inertia[0, 0] == pytest.approx(mass * (0.02**2 + 0.01**2) / 12)
    assert inertia[2, 2] == pytest.approx(mass * (0.1**2 + 0.02**2) / 12)


def test_ledge_volume_leaves_out_the_holes():
    obj = one([{'type': 'ledge', 'holes': 3, 'material': 'wood'}])
    mass, com, _ = obj.mass_properties()
    volume = 0.075 * 0.022 * 0.010 - 3 * 0.012**2 * 0.010
    assert mass == pytest.approx(500.0 * volume)
    assert com == pytest.approx([0, 0, 0.005])


@pytest.mark.parametrize('holes', [1, 3, 7])
def test_ledge_is_its_solid_in_few_boxes(holes):
    """holes + 3 boxes (each one more compound child, up to four contacts on a face), none
    overlapping, that cover the ledge's outline except its holes, point for point."""
    boxes = one([{'type': 'ledge', 'holes': holes, 'material': 'wood'}]).primitives
    assert len(boxes) == holes + 3
    length = holes * LEDGE['pitch']
    xs = np.linspace(-length / 2, length / 2, 6 * holes * 25 + 1)[1:-1] + 1e-6
    ys = np.linspace(-LEDGE['width'] / 2, LEDGE['width'] / 2, 45)[1:-1] + 1e-6
    x, y = np.meshgrid(xs, ys)
    covering = np.zeros(x.shape, int)
    for box in boxes:
        (cx, cy, _), (lx, wy, _) = box.xyz, box.size
        covering += (np.abs(x - cx) < lx / 2) & (np.abs(y - cy) < wy / 2)
    centres = (np.arange(holes) - (holes - 1) / 2) * LEDGE['pitch']
    in_hole = np.zeros(x.shape, bool)
    for c in centres:
        in_hole |= (np.abs(x - c) < LEDGE['hole'] / 2) & (np.abs(y) < LEDGE['hole'] / 2)
    assert np.array_equal(covering, (~in_hole).astype(int))


def test_two_parts_parallel_axis_and_com():
    obj = one(
        [
            {
                'type': 'box',
                'size': [0.02, 0.02, 0.02],
                'xyz': [-0.05, 0, 0.01],
                'material': 'wood',
            },
            {
                'type': 'box',
                'size': [0.02, 0.02, 0.02],
                'xyz': [0.05, 0, 0.01],
                'material': 'wood',
            },
        ]
    )
    mass, com, inertia = obj.mass_properties()
    part = mass / 2
    assert com == pytest.approx([0, 0, 0.01])
    assert inertia[2, 2] == pytest.approx(2 * (part * 2 * 0.02**2 / 12 + part * 0.05**2))


def test_ledge_with_bolt_has_its_centre_of_mass_off_the_ledge_centre():
    objects = catalog.load(CATALOG)
    assert {
        'ledge_3',
        'ledge_5',
        'ledge_7',
        'cube',
        'bolt',
        'nut',
        'ledge_bolt',
        'l_shape',
        't_shape',
    } <= set(objects)
    _, com, _ = objects['ledge_bolt'].mass_properties()
    assert com[0] > 0.015 and abs(com[1]) < 1e-9


def test_urdf_loads_with_the_computed_mass_and_com(tmp_path):
    obj = catalog.load(CATALOG)['ledge_bolt']
    mass, com, _ = obj.mass_properties()
    path = tmp_path / 'ledge_bolt.urdf'
    path.write_text(catalog.object_urdf(obj))
    client = pb.connect(pb.DIRECT)
    try:
        body = pb.loadURDF(
            str(path), [0, 0, 0], flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client
        )
        info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
        assert info[0] == pytest.approx(mass, rel=1e-4)
        assert np.array(info[3]) == pytest.approx(com, abs=1e-5)
        assert len(pb.getCollisionShapeData(body, -1, physicsClientId=client)) == len(
            obj.primitives
        )
    finally:
        pb.disconnect(client)


@pytest.mark.parametrize(
    'part, message',
    [
        ({'type': 'box', 'size': [0.1, 0.02, -0.01], 'material': 'wood'}, 'positive number'),
        ({'type': 'box', 'size': [0.1, 0.02], 'material': 'wood'}, 'expected 3 finite numbers'),
        ({'type': 'sphere', 'radius': 0.01, 'material': 'wood'}, 'unknown part type'),
        ({'type': 'box', 'size': [0.1, 0.1, 0.1], 'material': 'steel'}, 'unknown material'),
        ({'type': 'ledge', 'holes': 0, 'material': 'wood'}, 'integer from 1 to 20'),
        ({'type': 'box', 'size': [0.1, 0.1, math.nan], 'material': 'wood'}, 'finite'),
    ],
)
def test_malformed_parts_are_rejected(part, message):
    with pytest.raises(catalog.CatalogError, match=message):
        one([part])


def test_unreadable_catalog_file_is_an_error(tmp_path):
    with pytest.raises(catalog.CatalogError, match='cannot read catalog'):
        catalog.load(str(tmp_path / 'none.yaml'))

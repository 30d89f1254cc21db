"""Mesh objects made elsewhere: pieces, true mass properties, the resting face, the hand's
fit, lead inserts, and the files pybullet loads (``./cell objects import``)."""

import json
import math
import os
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest

from grasp_sim import mesh_objects, world_files
from grasp_sim.cell_sim import CellSim, SimConfig


def box_vertices(low, high):
    return np.array(
        [
            [x, y, z]
            for x in (low[0], high[0])
            for y in (low[1], high[1])
            for z in (low[2], high[2])
        ]
    )


def write_obj(path, boxes):
    """An OBJ file of convex pieces (``o convex_k``), each a box, in the benchmark's units
    (metres / SCALE_IN_FILE), as random_urdfs' files are."""
    lines, offset = [], 1
    for k, (low, high) in enumerate(boxes):
        lines.append(f'o convex_{k}')
        vertices = box_vertices(low, high) / mesh_objects.SCALE_IN_FILE
        lines += [f'v {x} {y} {z}' for x, y, z in vertices]
        lines += [f'f {offset} {offset + 1} {offset + 3} {offset + 2}']
        lines += [f'f {offset + 4} {offset + 5} {offset + 7} {offset + 6}']
        offset += 8
    path.write_text('\n'.join(lines) + '\n')
    return str(path)


# An L of two overlapping boxes, 60 x 20 x 10 mm and 20 x 40 x 10 mm, sharing a 20 x 20
# square: 12 + 8 - 4 = 16 cm^3 of union; lying flat on its 10 mm height.
L_BOXES = [((0.0, 0.0, 0.0), (0.06, 0.02, 0.01)), ((0.0, 0.0, 0.0), (0.02, 0.04, 0.01))]
L_VOLUME = 16e-6
L_COM_XY = np.array(
    [(12 * 0.03 + 8 * 0.01 - 4 * 0.01) / 16, (12 * 0.01 + 8 * 0.02 - 4 * 0.01) / 16]
)


def imported_l(tmp_path, insert=False, seed=3):
    source = write_obj(tmp_path / 'l.obj', L_BOXES)
    rng = np.random.default_rng(seed)
    return mesh_objects.import_object(source, 'l_part', rng, insert=insert)


def test_the_benchmark_test_set_is_the_numbers_ending_in_0():
    assert [mesh_objects.benchmark_split(n) for n in ('000', '010', '011', '999', '990')] == [
        'test',
        'test',
        'train',
        'train',
        'test',
    ]


def test_an_obj_file_gives_one_vertex_set_per_piece(tmp_path):
    pieces = mesh_objects.obj_pieces(write_obj(tmp_path / 'l.obj', L_BOXES))
    assert [len(p) for p in pieces] == [8, 8]
    assert np.allclose(pieces[0].max(axis=0) * mesh_objects.SCALE_IN_FILE, L_BOXES[0][1])
    (tmp_path / 'empty.obj').write_text('v 0 0 0\n')
    with pytest.raises(ValueError, match='no faces'):
        mesh_objects.obj_pieces(str(tmp_path / 'empty.obj'))


def test_mass_properties_are_the_union_of_the_pieces_not_their_sum(tmp_path):
    part = imported_l(tmp_path)
    density = mesh_objects.BODY_MATERIALS[part.material][0]
    s = part.scale / mesh_objects.SCALE_IN_FILE  # the scale the import chose
    assert part.mass == pytest.approx(density * L_VOLUME * s**3, rel=1e-6)
    # the part frame: footprint box centred on the origin, bottom on the table; the L's
    # centre of mass lies off its box's centre by the analytic distance, times the scale
    # (the resting pose may turn or flip the L about z)
    low, high = part.bounds()
    assert low[2] == pytest.approx(0.0, abs=1e-9)
    assert (low[:2] + high[:2]) == pytest.approx([0.0, 0.0], abs=1e-9)
    off_centre = np.linalg.norm(L_COM_XY - [0.03, 0.02]) * s
    assert np.linalg.norm(part.center_of_mass[:2]) == pytest.approx(off_centre, rel=1e-6)
    assert part.center_of_mass[2] == pytest.approx(0.005 * s, abs=1e-6)
    assert np.allclose(part.inertia, part.inertia.T) and np.all(
        np.linalg.eigvalsh(part.inertia) > 0
    )


def test_a_part_is_scaled_to_the_hand(tmp_path):
    part = imported_l(tmp_path)
    points = np.vstack(part.pieces)
    width, _ = mesh_objects.narrowest_width(points[:, :2])
    extent = max(np.ptp(points[:, 0]), np.ptp(points[:, 1]))
    assert width <= mesh_objects.OPENING - mesh_objects.SPAN_MARGIN + 1e-9
    assert np.ptp(points[:, 2]) <= mesh_objects.MAX_HEIGHT + 1e-9
    assert mesh_objects.EXTENT[0] - 1e-9 <= extent <= mesh_objects.EXTENT[1] + 1e-9


def test_the_part_lies_on_its_most_probable_face(tmp_path):
    # a tall box standing on end in the file: imported, it lies on a broad face
    source = write_obj(tmp_path / 'post.obj', [((0, 0, 0), (0.03, 0.02, 0.09))])
    part = mesh_objects.import_object(source, 'post', np.random.default_rng(0))
    size = np.ptp(np.vstack(part.pieces), axis=0)
    assert size[2] == pytest.approx(min(size), rel=1e-6)


def test_a_lead_insert_pulls_the_centre_of_mass_off_the_centroid(tmp_path):
    plain, weighted = imported_l(tmp_path), imported_l(tmp_path, insert=True)
    assert weighted.insert is not None
    centre, radius = weighted.insert
    density = mesh_objects.BODY_MATERIALS[weighted.material][0]
    extra = (mesh_objects.LEAD - density) * 4 / 3 * math.pi * radius**3
    assert weighted.material == plain.material
    assert weighted.mass == pytest.approx(plain.mass + extra, rel=1e-9)
    shift = weighted.center_of_mass - plain.center_of_mass
    toward = np.asarray(centre) - plain.center_of_mass
    assert np.linalg.norm(shift) == pytest.approx(
        extra / weighted.mass * np.linalg.norm(toward), rel=1e-6
    )
    assert np.dot(shift, toward) > 0
    assert mesh_objects.INSERT_RADIUS[0] <= radius <= mesh_objects.INSERT_RADIUS[1]
    assert np.all(np.linalg.eigvalsh(weighted.inertia) > 0)


def test_a_part_too_light_to_weigh_is_refused(tmp_path):
    source = write_obj(tmp_path / 'sliver.obj', [((0, 0, 0), (0.06, 0.003, 0.001))])
    with pytest.raises(ValueError, match='too light'):
        mesh_objects.import_object(source, 'sliver', np.random.default_rng(0))


def test_pybullet_loads_the_written_part_with_its_true_mass_properties(tmp_path):
    part = imported_l(tmp_path, insert=True)
    (tmp_path / 'l_part.obj').write_text(mesh_objects.part_obj(part))
    (tmp_path / 'l_part.urdf').write_text(mesh_objects.part_urdf(part, 'l_part.obj'))
    client = pb.connect(pb.DIRECT)
    try:
        body = pb.loadURDF(
            str(tmp_path / 'l_part.urdf'),
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=client,
        )
        info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
        assert info[0] == pytest.approx(part.mass, rel=1e-5)
        assert info[3] == pytest.approx(tuple(part.center_of_mass), abs=1e-6)
        # pybullet diagonalizes the inertia: the same principal moments
        assert sorted(info[2]) == pytest.approx(sorted(np.linalg.eigvalsh(part.inertia)), rel=1e-4)
        # vertical rays over the footprint hit the top of the pieces and miss the L's
        # notch: pybullet collides with the compound of the pieces, not with their hull
        position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=client)
        to_link = pb.invertTransform(info[3], info[4])
        link = pb.multiplyTransforms(position, orientation, *to_link)
        low, high = part.bounds()
        boxes = [(p.min(axis=0), p.max(axis=0)) for p in part.pieces]
        hits = misses = 0
        for x in np.linspace(low[0], high[0], 13)[1:-1]:
            for y in np.linspace(low[1], high[1], 9)[1:-1]:
                margins = [min(x - a[0], b[0] - x, y - a[1], b[1] - y) for a, b in boxes]
                start = pb.multiplyTransforms(*link, [x, y, 0.1], [0, 0, 0, 1])[0]
                end = pb.multiplyTransforms(*link, [x, y, -0.01], [0, 0, 0, 1])[0]
                hit = pb.rayTest(start, end, physicsClientId=client)[0]
                if max(margins) > 0.002:
                    assert hit[0] == body and hit[3][2] == pytest.approx(high[2], abs=0.002)
                    hits += 1
                elif max(margins) < -0.004:
                    assert hit[0] == -1, (x, y)
                    misses += 1
        assert hits > 10 and misses > 3
    finally:
        pb.disconnect(client)


def test_import_writes_a_split_of_parts_that_rest_and_keeps_the_benchmark_test_set(tmp_path):
    source = tmp_path / 'random_urdfs'
    for number, boxes in (('010', L_BOXES), ('011', L_BOXES), ('020', [L_BOXES[0]])):
        (source / number).mkdir(parents=True)
        write_obj(source / number / f'{number}.obj', boxes)
    rows = world_files.import_split('test', str(tmp_path / 'world'), str(source))
    assert [r['name'] for r in rows] == ['ru_010', 'ru_020']  # 011 is a training object
    manifest = json.loads(
        Path(tmp_path / 'world' / 'random_urdfs_test' / 'manifest.json').read_text()
    )
    assert manifest['split'] == 'random_urdfs_test' and manifest['checked'] is True
    assert world_files.load_manifest(str(tmp_path / 'world'), 'random_urdfs_test') == rows
    for row in rows:
        assert row['family'] in ('random_urdfs', 'random_urdfs_insert')
        assert os.path.isfile(row['urdf'])


def test_a_part_that_does_not_rest_is_named(tmp_path):
    # a post leaning over its narrow foot: its centre of mass is outside the foot
    foot = [(x, y, 0.0) for x in (0.0, 0.01) for y in (-0.01, 0.01)]
    top = [(x, y, 0.08) for x in (0.05, 0.06) for y in (-0.01, 0.01)]
    (tmp_path / 'edge.obj').write_text(
        'o convex_0\n' + ''.join(f'v {x} {y} {z}\n' for x, y, z in foot + top) + 'f 1 2 4 3\n'
    )
    (tmp_path / 'edge.urdf').write_text(
        '<?xml version="1.0"?><robot name="edge"><link name="base"><inertial>'
        '<origin xyz="0.03 0 0.04"/><mass value="0.05"/>'
        '<inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>'
        '<collision><geometry><mesh filename="edge.obj"/></geometry></collision>'
        '</link></robot>'
    )
    sim = CellSim(SimConfig(object_dirs=(os.path.realpath(tmp_path),)))
    try:
        assert 'does not rest' in world_files.rests(sim, str(tmp_path / 'edge.urdf'))
        assert sim.objects == {}
    finally:
        sim.close()


def test_a_compound_part_is_placed_on_the_table_not_above_it(tmp_path):
    # pybullet's box around a compound of hulls in a turned inertial frame is loose (37 mm
    # too low for one benchmark part): the placement measures the gap instead
    part = imported_l(tmp_path, insert=True)
    (tmp_path / 'l_part.obj').write_text(mesh_objects.part_obj(part))
    (tmp_path / 'l_part.urdf').write_text(mesh_objects.part_urdf(part, 'l_part.obj'))
    sim = CellSim(SimConfig(object_dirs=(os.path.realpath(tmp_path),)))
    try:
        for yaw in (0.0, 0.7, 2.0):
            object_id = sim.spawn(str(tmp_path / 'l_part.urdf'), (0.5, 0.0, yaw))
            body = sim.objects[object_id].body
            gap = min(
                c[8]
                for c in pb.getClosestPoints(body, sim.table, 0.1, physicsClientId=sim._client)
            )
            assert 0.0 <= gap <= 2e-4
            sim.remove(object_id)
    finally:
        sim.close()

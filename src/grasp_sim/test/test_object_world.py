"""The procedural object world: splits, true mass properties, graspable by construction."""

import json

import numpy as np
import pybullet as pb
import pytest

from grasp_sim import catalog, graspability, object_world, world_files


@pytest.fixture(scope='module')
def test_split():
    return object_world.generate(object_world.SPLITS['test'])


def test_splits_are_seeded_and_the_test_split_holds_families_train_lacks(test_split):
    objects, _, _ = test_split
    again, _, _ = object_world.generate(object_world.SPLITS['test'])
    assert [o.summary() for o in objects] == [o.summary() for o in again]
    train, test = object_world.SPLITS['train'], object_world.SPLITS['test']
    assert train.seed != test.seed
    assert set(test.families) - set(train.families) == set(object_world.HELD_OUT) != set()
    assert {o.family for o in objects} == set(test.families) and len(objects) >= 40
    assert len({o.name for o in objects}) == len(objects)


def test_inserts_cones_and_heavy_ends_put_the_centre_of_mass_off_the_centre_of_area(test_split):
    objects, _, _ = test_split
    for obj in objects:
        if obj.family in ('dense_insert', 'cone', 'heavy_end', 'u_shape'):
            mask, x0, y0 = object_world.occupancy(obj.entry)
            ys, xs = np.nonzero(mask)
            centre_of_area = np.array([x0 + xs.mean() * 0.001, y0 + ys.mean() * 0.001])
            _, com, _ = obj.entry.mass_properties()
            off = np.hypot(*(com[:2] - centre_of_area))
            if obj.family == 'u_shape':  # concave: the centre of mass lies between the arms
                i, j = round((com[1] - y0) / 0.001), round((com[0] - x0) / 0.001)
                assert not mask[i, j], obj.name
            else:  # a heavy end: most of the weight at a tip, 15 mm or more from the centre
                assert off > (0.015 if obj.family == 'heavy_end' else 0.003), obj.name


def test_every_object_fits_the_hand_and_the_view(test_split):
    objects, _, _ = test_split
    for obj in objects:
        assert object_world.fits_the_hand(obj.entry) == ''
        low, high = object_world.footprint_bounds(obj.entry)
        assert low[2] == pytest.approx(0.0, abs=1e-9), obj.name  # it stands on the table
        assert graspability.candidate_grasps(obj.entry), obj.name


def test_mass_properties_equal_what_pybullet_loads(test_split, tmp_path):
    objects, _, _ = test_split
    client = pb.connect(pb.DIRECT)
    try:
        for obj in objects[: 2 * len(object_world.FAMILIES)]:  # two of every family
            mass, com, inertia = obj.entry.mass_properties()
            path = tmp_path / f'{obj.name}.urdf'
            path.write_text(catalog.object_urdf(obj.entry))
            body = pb.loadURDF(
                str(path), [0, 0, 0], flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client
            )
            info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
            assert info[0] == pytest.approx(mass, rel=1e-4), obj.name
            assert np.array(info[3]) == pytest.approx(com, abs=1e-5), obj.name
            # pybullet keeps the principal moments (its inertia frame is info[4])
            assert sorted(info[2]) == pytest.approx(
                sorted(np.linalg.eigvalsh(inertia)), rel=1e-3, abs=1e-10
            )
            assert info[1] == pytest.approx(obj.entry.friction()[0])  # the URDF's <contact>
    finally:
        pb.disconnect(client)


@pytest.mark.slow
def test_one_object_of_every_family_is_lifted_by_a_scripted_grasp(test_split):
    objects, _, _ = test_split
    checker = graspability.Checker()
    try:
        for family in object_world.FAMILIES:
            obj = next(o for o in objects if o.family == family)
            assert checker(obj) == '', obj.name
    finally:
        checker.close()


def test_a_part_too_heavy_for_the_hand_is_rejected():
    data = object_world._catalog_data(
        [
            (
                'lump',
                'lead brick',
                [object_world._box((0.1, 0.05, 0.05), (0, 0, 0.025), 'lead')],
                None,
            )
        ]
    )
    assert 'mass' in object_world.fits_the_hand(catalog.parse(data)['lump'])


def test_manifest_files_and_clear_errors(tmp_path):
    split = object_world.Split('mini', 7, ('box', 'cone'), 2)
    rows = world_files.write_split(split, str(tmp_path), check=False, log=lambda _m: None)
    assert [r['family'] for r in rows] == ['box', 'cone']
    document = json.loads((tmp_path / 'mini' / 'manifest.json').read_text())
    assert document['seed'] == 7 and len(document['objects']) == 2
    assert world_files.load_manifest(str(tmp_path), 'mini')[1]['name'] == 'mini_cone_01'
    loaded = catalog.load(str(tmp_path / 'mini' / 'catalog.yaml'))
    assert set(loaded) == {'mini_box_00', 'mini_cone_01'}
    with pytest.raises(FileNotFoundError, match='objects generate'):
        world_files.load_manifest(str(tmp_path), 'nothing')
    (tmp_path / 'mini' / 'manifest.json').write_text('{"objects": 3')
    with pytest.raises(ValueError, match='not a manifest'):
        world_files.load_manifest(str(tmp_path), 'mini')

"""A cell whose hand camera streams (a real camera driver: no trigger service needed): the
supervisor takes the first observation of an image taken after the camera came to rest."""

import csv
import os
from pathlib import Path

import pytest
import yaml

from grasp_bringup.testing import ROOT, run_cell_command

DEFAULT = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')


def streaming_cell(tmp_path):
    """The default cell, its simulator's hand camera streaming at 5 Hz of sim time, the
    supervisor told not to trigger it and given no trigger service to call."""
    cell = yaml.safe_load(Path(DEFAULT).read_text())
    overrides = {
        'sim': {'hand_camera.rate': 5.0},
        'grasp_supervisor': {'camera_trigger': False},
    }
    for node in cell['nodes']:
        node['parameters'] = [
            p if p.startswith(('package://', '/')) else os.path.join(os.path.dirname(DEFAULT), p)
            for p in node.get('parameters', [])
        ]
        if node['name'] in overrides:
            extra = tmp_path / f'{node["name"]}_streaming.yaml'
            extra.write_text(yaml.safe_dump({'/**': {'ros__parameters': overrides[node['name']]}}))
            node['parameters'].append(str(extra))
        if node['name'] == 'grasp_supervisor':  # as on a real camera: no trigger to call
            node['remappings'] = {'hand_camera/trigger': 'hand_camera/no_trigger_here'}
    path = tmp_path / 'streaming.yaml'
    path.write_text(yaml.safe_dump(cell))
    return str(path)


@pytest.mark.slow
def test_a_streaming_hand_camera_needs_no_trigger(tmp_path):
    job = run_cell_command(
        'learn',
        '--cell',
        streaming_cell(tmp_path),
        '--out',
        str(tmp_path),
        *['--objects', 'ledge_3', '--presentations', '1', '--strategy', 'centroid'],
        timeout=600,
    )
    assert job.returncode == 0, (job.stdout + job.stderr)[-3000:]
    with open(tmp_path / 'learn.csv') as f:
        rows = list(csv.DictReader(f))
    assert [r['trials'] for r in rows] == ['1'], rows
    log = (tmp_path / 'cell.log').read_text()
    assert 'triggering again' not in log and 'no observation' not in log

"""Cell descriptions: what parses, and the error for what does not."""

import pytest

from grasp_bringup.cell_description import CellDescriptionError, parse


def node(**extra):
    entry = {'name': 'sim', 'package': 'grasp_sim', 'executable': 'sim_node'}
    entry.update(extra)
    return entry


def test_parses_nodes_parameters_and_namespace(tmp_path):
    params = tmp_path / 'p.yaml'
    params.write_text('/**:\n  ros__parameters: {}\n')
    cell = parse(
        {
            'namespace': 'cell_a',
            'use_sim_time': True,
            'nodes': [
                node(parameters=['p.yaml'], remappings={'a': 'b'}),
                node(name='other', use_sim_time=False),
            ],
        },
        str(tmp_path),
    )
    assert cell.namespace == '/cell_a'
    first, second = cell.nodes
    assert first.parameters == [str(params)]
    args = first.ros_arguments(cell.namespace)
    assert args[:3] == ['--ros-args', '-r', '__node:=sim']
    assert args[3:5] == ['-r', '__ns:=/cell_a']
    assert args[5:7] == ['--enclave', '/cell_a/sim']  # its SROS2 identity
    assert ['--params-file', str(params)] == args[7:9]
    assert 'use_sim_time:=true' in args and 'a:=b' in args
    assert 'use_sim_time:=false' in second.ros_arguments('')


@pytest.mark.parametrize(
    'data, message',
    [
        ([], 'must be a YAML mapping'),
        ({'nodes': [node()], 'extra': 1}, 'unknown top-level keys'),
        ({'nodes': [node(), node()]}, 'node names used twice'),
        ({'nodes': [node(colour='red')]}, 'unknown keys'),
        ({'nodes': [node(parameters=['missing.yaml'])]}, 'parameter file missing.yaml not found'),
        ({'nodes': [node(arguments='x')]}, "'arguments' must be a list of strings"),
        ({'nodes': [node(use_sim_time='yes')]}, "'use_sim_time' must be true or false"),
        ({'namespace': 'a b', 'nodes': [node()]}, 'not a valid ROS namespace'),
        ({'nodes': ['sim']}, 'must be a mapping'),
    ],
)
def test_rejects_malformed_descriptions(tmp_path, data, message):
    with pytest.raises(CellDescriptionError, match=message):
        parse(data, str(tmp_path))

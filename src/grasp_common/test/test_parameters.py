"""grasp_common.parameters: declared from one table, with ranges and choices enforced."""

import math

import pytest
import rclpy
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node
from rclpy.parameter import Parameter as RosParameter

from grasp_common.parameters import Parameter, build, declare, flatten, markdown

TABLE = (
    Parameter('rate', 10.0, 'how often', 'Hz', 0.1, 100.0),
    Parameter('count', 3, 'how many', '', 1),
    Parameter('mode', 'a', 'which', choices=('a', 'b')),
    Parameter('xyz', (0.0, 1.0, 2.0), 'where', 'm'),
    Parameter('dirs', [], 'where from', element=str),
    Parameter('on', True, 'whether'),
)


@pytest.fixture(scope='module', autouse=True)
def ros():
    rclpy.init()
    yield
    rclpy.shutdown()


def node_with(**overrides):
    values = [RosParameter(k, value=v) for k, v in overrides.items()]
    return Node('parameters_test', parameter_overrides=values)


def test_defaults_and_overrides():
    node = node_with(rate=20.0, mode='b', dirs=['/tmp'])
    try:
        values = declare(node, TABLE)
        assert values == {
            'rate': 20.0,
            'count': 3,
            'mode': 'b',
            'xyz': [0.0, 1.0, 2.0],
            'dirs': ['/tmp'],
            'on': True,
        }
        described = node.describe_parameter('rate')
        assert described.description == 'how often [Hz]'
        assert described.floating_point_range[0].to_value == 100.0
    finally:
        node.destroy_node()


@pytest.mark.parametrize(
    'overrides, error',
    [
        ({'rate': 1000.0}, InvalidParameterValueException),
        ({'rate': math.nan}, InvalidParameterValueException),
        ({'count': 0}, InvalidParameterValueException),
        ({'rate': 'fast'}, InvalidParameterTypeException),
        ({'mode': 'c'}, ValueError),
    ],
)
def test_bad_values_are_rejected_with_the_name(overrides, error):
    node = node_with(**overrides)
    try:
        with pytest.raises(error) as raised:
            declare(node, TABLE)
        assert next(iter(overrides)) in str(raised.value)
    finally:
        node.destroy_node()


def test_empty_list_default_needs_its_element_type():
    with pytest.raises(ValueError, match='element'):
        Parameter('names', [], 'no type')


def test_build_fills_a_dataclass_and_keeps_tuples():
    import dataclasses

    @dataclasses.dataclass
    class Settings:
        rate: float = 1.0
        xyz: tuple = (0.0, 0.0, 0.0)
        other: int = 7

    built = build(Settings, {'rate': 2.0, 'xyz': [1.0, 2.0, 3.0], 'unrelated': 1})
    assert built == Settings(rate=2.0, xyz=(1.0, 2.0, 3.0), other=7)


def test_flatten_and_markdown():
    document = {
        '/**': {'ros__parameters': {'a': {'b': 1}, 'c': 2}},
        'n': {'ros__parameters': {'c': 3}},
    }
    assert flatten(document, 'n') == {'a.b': 1, 'c': 3}
    text = markdown('n', TABLE, {'rate': 20.0})
    assert '| `rate` | float | `10` | `20` | [0.1, 100] | Hz | how often |' in text
    assert '`a`, `b`' in text

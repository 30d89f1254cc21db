"""One home for every parameter: a node's parameters are one table of `Parameter`s.

The table gives each parameter its name, default, unit, range and one-line description.
`declare` turns it into ROS parameters with `ParameterDescriptor`s (so `ros2 param describe`
shows the same text and rclpy rejects a value out of range or of the wrong type at start);
`markdown` renders it for docs/parameters.md, which tests/test_parameters.py regenerates;
`flatten` reads a parameter YAML file so that the same test can check that the YAML files
only override declared parameters. A default is stated once: in the table, or in the
algorithm's dataclass that the table reads it from.
"""

import dataclasses
import math


@dataclasses.dataclass(frozen=True)
class Parameter:
    name: str
    default: object
    description: str
    unit: str = ''
    low: float | None = None  # inclusive bounds for numbers
    high: float | None = None
    choices: tuple = ()  # the allowed values of a string
    element: type | None = None  # the element type of a list whose default is empty

    def __post_init__(self):
        if isinstance(self.default, tuple):
            object.__setattr__(self, 'default', list(self.default))
        if isinstance(self.default, list) and not self.default and self.element is None:
            raise ValueError(f'{self.name}: an empty list default needs element=')
        if self.choices and self.default not in self.choices:
            raise ValueError(f'{self.name}: default {self.default!r} not in {self.choices}')

    @property
    def kind(self):
        """The value's type name: bool, int, float, str or list[...]."""
        if isinstance(self.default, list):
            element = self.element or type(self.default[0])
            return f'list[{element.__name__}]'
        return type(self.default).__name__

    def range_text(self):
        if self.choices:
            return ', '.join(f'`{c}`' for c in self.choices)
        if self.low is None and self.high is None:
            return ''
        low = '−∞' if self.low is None else _number(self.low)
        high = '∞' if self.high is None else _number(self.high)
        return f'[{low}, {high}]'

    def descriptor_text(self):
        unit = f' [{self.unit}]' if self.unit else ''
        return self.description + unit

    def check(self, value):
        """Why `value` is not acceptable for this parameter, or '' if it is."""
        if self.choices and value not in self.choices:
            return f'{self.name}: {value!r} is not one of {", ".join(map(str, self.choices))}'
        numbers = value if isinstance(value, list) else [value]
        for v in numbers:
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                if math.isnan(v):
                    return f'{self.name}: NaN'
                if (self.low is not None and v < self.low) or (
                    self.high is not None and v > self.high
                ):
                    return f'{self.name}: {v} is outside {self.range_text()}'
        return ''


def _number(value):
    return f'{value:g}' if isinstance(value, float) else str(value)


def _value_text(value):
    if isinstance(value, str):
        return f'`"{value}"`' if value == '' else f'`{value}`'
    if isinstance(value, bool):
        return f'`{str(value).lower()}`'
    if isinstance(value, float):
        return f'`{value:.6g}`'
    if isinstance(value, list):
        return '`[' + ', '.join(_value_text(v).strip('`') for v in value) + ']`'
    return f'`{value}`'


def declare(node, table):
    """Declare every parameter of `table` on `node`; return {name: value}.

    Raises ValueError naming the parameter when a value breaks its range or choices
    (rclpy itself rejects a value of the wrong type)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.parameter import Parameter as RosParameter

    values = {}
    for p in table:
        descriptor = ParameterDescriptor(description=p.descriptor_text())
        if p.kind == 'float' and (p.low is not None or p.high is not None):
            descriptor.floating_point_range = [
                FloatingPointRange(
                    from_value=-math.inf if p.low is None else float(p.low),
                    to_value=math.inf if p.high is None else float(p.high),
                )
            ]
        elif p.kind == 'int' and (p.low is not None or p.high is not None):
            descriptor.integer_range = [
                IntegerRange(
                    from_value=-(2**63) if p.low is None else int(p.low),
                    to_value=2**63 - 1 if p.high is None else int(p.high),
                )
            ]
        if isinstance(p.default, list) and not p.default:
            ros_type = {
                float: RosParameter.Type.DOUBLE_ARRAY,
                int: RosParameter.Type.INTEGER_ARRAY,
                str: RosParameter.Type.STRING_ARRAY,
            }[p.element]
            value = node.declare_parameter(p.name, ros_type, descriptor).value
            value = [] if value is None else value
        else:
            value = node.declare_parameter(p.name, p.default, descriptor).value
        if isinstance(value, (list, tuple)) or type(value).__name__ == 'array':
            value = list(value)
        reason = p.check(value)
        if reason:
            raise ValueError(f'parameter {reason}')
        values[p.name] = value
    return values


def flatten(document, node_name):
    """{dotted name: value} of a parameter YAML document for node `node_name`."""
    out = {}
    for key in ('/**', node_name, f'/{node_name}'):
        section = (document or {}).get(key, {}) or {}
        out.update(_flatten(section.get('ros__parameters', {}) or {}))
    return out


def _flatten(mapping, prefix=''):
    out = {}
    for key, value in mapping.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            out.update(_flatten(value, name + '.'))
        else:
            out[name] = value
    return out


def markdown(node_name, table, overrides=None):
    """A Markdown table of a node's parameters; `overrides`: {name: value} of the cell's YAML."""
    overrides = overrides or {}
    lines = [
        '| parameter | type | default | cell | range | unit | meaning |',
        '|---|---|---|---|---|---|---|',
    ]
    for p in table:
        cell = _value_text(overrides[p.name]) if p.name in overrides else ''
        description = p.description.replace('|', '\\|')
        lines.append(
            f'| `{p.name}` | {p.kind} | {_value_text(p.default)} | {cell} | '
            f'{p.range_text()} | {p.unit} | {description} |'
        )
    return '\n'.join(lines)


def build(cls, values, prefix=''):
    """A `cls` dataclass whose fields are taken from `values` ({name: value}) where declared,
    under `prefix`; lists become tuples where the field's default is a tuple."""
    defaults = cls()
    fields = {}
    for field in dataclasses.fields(cls):
        name = prefix + field.name
        if name in values:
            value = values[name]
            if isinstance(getattr(defaults, field.name), tuple):
                value = tuple(value)
            fields[field.name] = value
    return cls(**fields)

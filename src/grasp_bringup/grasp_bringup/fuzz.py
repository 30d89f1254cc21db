"""Hypothesis strategies for any ROS message, and the tally of a fuzz campaign on a cell.

`message(cls)` builds instances of any generated message, service request or action goal
type from its rosidl introspection (`SLOT_TYPES`): every number anywhere in its range and
beyond what a node expects (NaN, ±inf, 1e308, negative times), strings of any text,
sequences of any length up to `max_length`, nested messages recursively. `hints` replace
the strategy of single fields (by dotted path) with ones that reach deeper than random text
can: a learner id that exists, the arm's joint names.

Used by tests/test_fuzz.py (a bounded campaign in `./cell test`) and
`./cell bench fuzz` (a longer one whose figures go to docs/results/fuzz/). No rclpy here.
"""

import importlib
import math

from hypothesis import strategies as st

# Numbers a node has to refuse or survive, beside what hypothesis draws by itself.
NASTY_FLOATS = (math.nan, math.inf, -math.inf, 1e308, -1e308, 1.7e308, 5e-324, -0.0)

_INTEGER_RANGES = {
    'int8': (-(2**7), 2**7 - 1),
    'uint8': (0, 2**8 - 1),
    'char': (0, 2**8 - 1),
    'octet': (0, 2**8 - 1),
    'byte': (0, 2**8 - 1),
    'int16': (-(2**15), 2**15 - 1),
    'uint16': (0, 2**16 - 1),
    'int32': (-(2**31), 2**31 - 1),
    'uint32': (0, 2**32 - 1),
    'int64': (-(2**63), 2**63 - 1),
    'uint64': (0, 2**64 - 1),
}

# printable or not, any plane, but no lone surrogates (they have no UTF-8: the message
# could not be sent at all, so they test nothing of the node)
TEXT = st.text(st.characters(exclude_categories=('Cs',)), max_size=24)


def _float(width):
    drawn = st.floats(width=width, allow_nan=True, allow_infinity=True)
    if width == 32:  # a float32 field cannot hold 1e308: rosidl refuses it on assignment
        return drawn
    return st.one_of(drawn, st.sampled_from(NASTY_FLOATS))


def _basic(typename):
    if typename == 'boolean':
        return st.booleans()
    if typename in ('float', 'float32'):
        return _float(32)
    if typename in ('double', 'float64', 'long double'):
        return _float(64)
    if typename in _INTEGER_RANGES:
        low, high = _INTEGER_RANGES[typename]
        return st.integers(low, high)
    raise TypeError(f'no strategy for the basic type {typename!r}')


def message_class(namespaced):
    """The Python class of a rosidl NamespacedType (('grasp_msgs', 'msg'), 'Segment')."""
    module = importlib.import_module('.'.join(namespaced.namespaces))
    return getattr(module, namespaced.name)


def _element(slot, path, max_length, hints):
    from rosidl_parser import definition as d

    if isinstance(slot, d.BasicType):
        return _basic(slot.typename)
    if isinstance(slot, (d.UnboundedString, d.UnboundedWString)):
        return TEXT
    if isinstance(slot, (d.BoundedString, d.BoundedWString)):
        return st.text(st.characters(exclude_categories=('Cs',)), max_size=slot.maximum_size)
    if isinstance(slot, d.NamespacedType):
        return message(message_class(slot), max_length=max_length, hints=hints, prefix=path)
    if isinstance(slot, d.Array):
        inner = _element(slot.value_type, path, max_length, hints)
        return st.lists(inner, min_size=slot.size, max_size=slot.size)
    if isinstance(slot, (d.UnboundedSequence, d.BoundedSequence)):
        inner = _element(slot.value_type, path, max_length, hints)
        bound = getattr(slot, 'maximum_size', max_length)
        return st.lists(inner, max_size=min(bound, max_length))
    raise TypeError(f'no strategy for {slot!r} at {path}')


def message(cls, *, max_length=8, hints=None, prefix=''):
    """A strategy of `cls` instances (a message, a service's Request, an action's Goal).

    max_length: the longest sequence drawn (an image's data included: fuzz, not images).
    hints: {'field.path': strategy}; a hint replaces that field's own strategy.
    """
    hints = hints or {}
    fields = {}
    for name, slot in zip(cls.get_fields_and_field_types(), cls.SLOT_TYPES, strict=True):
        path = f'{prefix}.{name}' if prefix else name
        fields[name] = hints[path] if path in hints else _element(slot, path, max_length, hints)

    def build(values):
        instance = cls()
        for name, value in values.items():
            setattr(instance, name, value)
        return instance

    return st.fixed_dictionaries(fields).map(build)


class Tally:
    """Outcomes per interface: how many inputs were tried and what became of them."""

    OUTCOMES = ('accepted', 'rejected', 'unexplained', 'crash', 'hang')

    def __init__(self):
        self.rows = {}

    def add(self, interface, outcome):
        if outcome not in self.OUTCOMES:
            raise ValueError(f'unknown outcome {outcome!r}')
        row = self.rows.setdefault(interface, dict.fromkeys(self.OUTCOMES, 0))
        row[outcome] += 1

    def total(self, outcome=None):
        if outcome is None:
            return sum(sum(r.values()) for r in self.rows.values())
        return sum(r[outcome] for r in self.rows.values())

    def markdown(self):
        lines = [
            '| interface | tried | accepted | rejected with a reason | refused without one'
            ' | crashes | hangs |',
            '|---|---|---|---|---|---|---|',
        ]
        for interface, row in sorted(self.rows.items()):
            tried = sum(row.values())
            lines.append(
                f'| `{interface}` | {tried} | {row["accepted"]} | {row["rejected"]} '
                f'| {row["unexplained"]} | {row["crash"]} | {row["hang"]} |'
            )
        lines.append(
            f'| all | {self.total()} | {self.total("accepted")} | {self.total("rejected")} '
            f'| {self.total("unexplained")} | {self.total("crash")} | {self.total("hang")} |'
        )
        return '\n'.join(lines)

"""A fleet: N cells that learn into one knowledge (issue 18). No rclpy.

A fleet description (YAML) names a cell description, how many cells run it and which of
its nodes hold the knowledge::

    cells: 2                    # cell_0 .. cell_1, each in the namespace /cell_K
    cell: package://grasp_bringup/config/cell.yaml
    knowledge: [orientation_learner, position_learner, object_similarity, kamon_learner]

:func:`expand` turns it into one cell description for the runner (``./cell up --fleet``)
and for ``cell.launch.py``: the knowledge nodes once, in the root namespace, on the store
every cell shares (``store_url`` / ``$CELL_STORE``: a SQLite file on one machine,
PostgreSQL across machines); every other node once per cell in ``/cell_K``, its simulator's
``/clock`` remapped to ``/cell_K/clock`` and the knowledge services remapped to the shared
nodes. Each cell's supervisor learns with its own eligibility traces (its fully qualified
name is its episode id), and the store applies the cells' updates one after another.
:func:`part` picks what one machine runs when the knowledge and the cells are on several
(``./cell up --fleet F --part knowledge``, ``--part cell_0``; docs/fleet.md).
"""

import dataclasses
import os

import yaml

from grasp_bringup import cell_description
from grasp_bringup.cell_description import CellDescriptionError

# the services each knowledge node offers, by node name (relative to the node's
# namespace; tests/test_fleet.py checks them against a running fleet)
KNOWLEDGE_SERVICES = {
    'orientation_learner': ('select_action', 'learn', 'learn_trail'),
    'position_learner': ('select_action', 'learn', 'learn_trail', 'create'),
    'object_similarity': ('query', 'store'),
    'kamon_learner': ('choose', 'learn'),
}
_KEYS = {'cells', 'cell', 'knowledge'}


def cell_namespace(index):
    return f'/cell_{index}'


def expand(cell, cells, knowledge=tuple(KNOWLEDGE_SERVICES)):
    """The cell description of a fleet of ``cells`` copies of ``cell`` sharing the nodes
    named in ``knowledge``."""
    if not isinstance(cells, int) or isinstance(cells, bool) or cells < 1:
        raise CellDescriptionError(f"'cells' must be a whole number of at least 1, not {cells!r}")
    names = {n.name for n in cell.nodes}
    unknown = [k for k in knowledge if k not in KNOWLEDGE_SERVICES]
    if unknown:
        raise CellDescriptionError(
            f'knowledge nodes {unknown} are not among {sorted(KNOWLEDGE_SERVICES)}'
        )
    absent = [k for k in knowledge if k not in names]
    if absent:
        raise CellDescriptionError(f'knowledge nodes {absent} are not in the cell description')
    if cell.namespace:
        raise CellDescriptionError('a fleet gives each cell its namespace: the cell has its own')
    to_shared = {
        f'{node}/{service}': f'/{node}/{service}'
        for node in knowledge
        for service in KNOWLEDGE_SERVICES[node]
    }
    nodes = [dataclasses.replace(n, namespace='/') for n in cell.nodes if n.name in knowledge]
    for index in range(cells):
        namespace = cell_namespace(index)
        for node in cell.nodes:
            if node.name in knowledge:
                continue
            remappings = {'/clock': f'{namespace}/clock', **to_shared, **node.remappings}
            nodes.append(dataclasses.replace(node, namespace=namespace, remappings=remappings))
    return cell_description.CellDescription(namespace='', nodes=nodes)


KNOWLEDGE_PART = 'knowledge'


def part(description, name):
    """The nodes of one part of an expanded fleet: ``'knowledge'`` (the shared nodes, in the
    root namespace) or a cell (``'cell_K'``): what one machine of a fleet runs."""
    if name == KNOWLEDGE_PART:
        nodes = [n for n in description.nodes if n.namespace == '/']
    else:
        nodes = [n for n in description.nodes if n.namespace == f'/{name}']
    if not nodes:
        cells = sorted({n.namespace.strip('/') for n in description.nodes} - {''})
        raise CellDescriptionError(
            f"no part '{name}' in the fleet (its parts: {KNOWLEDGE_PART}, {', '.join(cells)})"
        )
    return cell_description.CellDescription(namespace=description.namespace, nodes=nodes)


def with_recorders(description, path):
    """``description`` (a fleet, or a part of one) with a cell_recorder in each of its
    cells' namespaces: cell K's topics to ``BASE_cell_K.mcap`` for ``path`` BASE.mcap."""
    base = os.path.splitext(path)[0]
    namespaces = sorted({n.namespace for n in description.nodes} - {'/', '', None})
    nodes = list(description.nodes)
    for namespace in namespaces:
        spec = cell_description.recorder_node(f'{base}_{namespace.strip("/")}.mcap')
        remappings = {'/clock': f'{namespace}/clock'}
        nodes.append(dataclasses.replace(spec, namespace=namespace, remappings=remappings))
    return cell_description.CellDescription(namespace=description.namespace, nodes=nodes)


def load(path, cells=None):
    """Read a fleet description (``cells``: overrides its count) and expand it."""
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
    except OSError as error:
        raise CellDescriptionError(f'cannot read {path}: {error.strerror}') from None
    except yaml.YAMLError:
        raise CellDescriptionError(f'{path} is not valid YAML') from None
    if not isinstance(data, dict):
        raise CellDescriptionError(f'{path}: a fleet description is a YAML mapping')
    unknown = set(data) - _KEYS
    if unknown:
        raise CellDescriptionError(f'{path}: unknown keys {sorted(unknown)}')
    base = os.path.dirname(os.path.abspath(path))
    cell_path = data.get('cell', 'package://grasp_bringup/config/cell.yaml')
    if not isinstance(cell_path, str) or not cell_path:
        raise CellDescriptionError(f"{path}: 'cell' must name a cell description")
    if cell_path.startswith('package://'):
        cell_path = cell_description.resolve_package_path(cell_path, path)
    elif not os.path.isabs(cell_path):
        cell_path = os.path.join(base, cell_path)
    knowledge = data.get('knowledge', list(KNOWLEDGE_SERVICES))
    if not isinstance(knowledge, list) or not all(isinstance(k, str) for k in knowledge):
        raise CellDescriptionError(f"{path}: 'knowledge' must be a list of node names")
    count = data.get('cells', 1) if cells is None else cells
    return expand(cell_description.load(cell_path), count, tuple(knowledge))

"""The SROS2 policy of a cell, from what its running nodes use (``./cell policy``).

    ./cell policy [CELL.yaml] [--fleet FLEET.yaml [--cells N]] [--out FILE]

starts the cell (or fleet) in a private network namespace, reads the graph once every
node is up and the graph has stood still, and writes the policy (grasp_bringup.security):
one enclave per node process, granted exactly what its nodes publish, subscribe, serve
and call, plus the operator's enclave. It refuses a graph that breaks a guard (a node
other than the executor commanding the arm, say). The default cell's policy is
``config/sros2/cell_policy.xml``; ``tests/test_security_policy.py`` checks it against the
running cell.
"""

import argparse
import os
import sys
import tempfile
import threading
import time

from grasp_bringup import security

_ACTION = '/_action/'


def snapshot(node, ignore=()):
    """``{enclave: {kind: {name}}}`` of every node on the graph that runs under an enclave
    of its own (not ``/``), but those named in ``ignore``. Services and topics of an
    action count as the action (``execute`` on its server's side, ``call`` on its
    client's)."""
    from rclpy.action import graph as action_graph

    def plain(entries):
        return {n for n, _ in entries if _ACTION not in n}

    used = {}
    for name, namespace, enclave in node.get_node_names_and_namespaces_with_enclaves():
        if enclave in ('', '/') or name in ignore:
            continue
        grants = used.setdefault(enclave, security.empty())
        grants['publish'] |= plain(node.get_publisher_names_and_types_by_node(name, namespace))
        grants['subscribe'] |= plain(node.get_subscriber_names_and_types_by_node(name, namespace))
        grants['reply'] |= plain(node.get_service_names_and_types_by_node(name, namespace))
        grants['request'] |= plain(node.get_client_names_and_types_by_node(name, namespace))
        grants['execute'] |= {
            n
            for n, _ in action_graph.get_action_server_names_and_types_by_node(
                node, name, namespace
            )
        }
        grants['call'] |= {
            n
            for n, _ in action_graph.get_action_client_names_and_types_by_node(
                node, name, namespace
            )
        }
    return used


def settled_snapshot(node, expected, timeout=120.0, still=3.0, ignore=()):
    """A snapshot once every enclave of ``expected`` is on the graph and nothing changed
    for ``still`` s of wall time; raises TimeoutError after ``timeout`` s."""
    deadline = time.monotonic() + timeout
    last, since = None, time.monotonic()
    while time.monotonic() < deadline:
        current = snapshot(node, ignore)
        if current != last:
            last, since = current, time.monotonic()
        elif set(expected) <= set(current) and time.monotonic() - since >= still:
            return current
        time.sleep(0.5)
    absent = sorted(set(expected) - set(last or {}))
    raise TimeoutError(
        f'the graph did not settle in {timeout:g} s' + (f'; not up: {absent}' if absent else '')
    )


def policy_of_running(description, namespaces, timeout=120.0):
    """Start ``description``'s nodes (runner.Cell), read the settled graph, stop them;
    returns the policy, with the operator's enclave for ``namespaces``."""
    import rclpy

    from grasp_bringup import runner

    expected = {spec.enclave(description.namespace) for spec in description.nodes}
    with tempfile.TemporaryDirectory(prefix='cell_policy_') as scratch:
        env = dict(os.environ, CELL_STORE=os.path.join(scratch, 'cell.db'))
        cell = runner.Cell(description, env=env, output=sys.stderr.buffer)  # stdout: the policy
        thread = threading.Thread(target=cell.run, daemon=True)
        context = rclpy.Context()
        rclpy.init(context=context)
        probe = rclpy.create_node(f'cell_policy_probe_{os.getpid()}', context=context)
        thread.start()
        try:
            used = settled_snapshot(probe, expected, timeout, ignore={probe.get_name()})
        finally:
            probe.destroy_node()
            rclpy.try_shutdown(context=context)
            cell.request_stop('policy read')
            thread.join(60.0)
    return security.with_operator(used, namespaces)


def _resolve(path):
    """``package://PKG/PATH``: PATH in PKG's share directory; any other path as it is."""
    from grasp_bringup import cell_description

    if path.startswith('package://'):
        return cell_description.resolve_package_path(path, './cell policy')
    return path


def main(argv=None):
    from grasp_bringup import cell_description, fleet, isolation

    parser = argparse.ArgumentParser(prog='./cell policy', description=__doc__.split('\n')[0])
    parser.add_argument('cell', nargs='?', default='package://grasp_bringup/config/cell.yaml')
    parser.add_argument('--fleet', default='', help='a fleet description instead of a cell')
    parser.add_argument('--cells', type=int, default=None, help="the fleet's number of cells")
    parser.add_argument('--out', default='-', help='the policy file (default: standard output)')
    parser.add_argument('--timeout', type=float, default=120.0, help='s to wait for the graph')
    args = parser.parse_args(argv)
    try:  # a bad description is refused before a cell starts
        if args.fleet:
            description = fleet.load(_resolve(args.fleet), args.cells)
            namespaces = sorted(
                {s.namespace for s in description.nodes if s.namespace and s.name == 'sim'}
            )
        else:
            description = cell_description.load(_resolve(args.cell))
            namespaces = [description.namespace]
    except cell_description.CellDescriptionError as error:
        print(f'cell policy: {error}', file=sys.stderr)
        return 2
    isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    try:
        policy = policy_of_running(description, namespaces, args.timeout)
    except TimeoutError as error:
        print(f'cell policy: {error}', file=sys.stderr)
        return 1
    wrong = security.guard_violations(policy, namespaces)
    if wrong:
        print('cell policy: the running cell breaks its guards:', file=sys.stderr)
        for enclave, kind, name in wrong:
            print(f'  {enclave} may {kind} {name}', file=sys.stderr)
        return 1
    text = security.to_xml(policy)
    if args.out == '-':
        sys.stdout.write(text)
    else:
        with open(args.out, 'w') as out:
            out.write(text)
        print(f'cell policy: {len(policy)} enclaves written to {args.out}', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())

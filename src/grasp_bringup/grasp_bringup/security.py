"""DDS security (SROS2) for the cell: an enclave per node process, and a policy that grants
each enclave what its nodes use on the graph and nothing else. No rclpy.

On a ROS install, ``ros2 security generate_artifacts`` turns the policy into a keystore
(one identity and one signed permissions file per enclave); with
``ROS_SECURITY_ENABLE=true`` and ``ROS_SECURITY_STRATEGY=Enforce`` a participant then
joins only with its enclave's certificate, and DDS refuses every publication, subscription,
service and action that the enclave's permissions do not name (docs/fleet.md).

Every node of a cell description runs under the enclave of its fully qualified name
(``cell_description.NodeSpec.enclave``): ``/grasp_executor``, ``/cell_1/grasp_executor``.
The policy is made from what a running cell uses (``graph_policy.snapshot``): the nodes'
publishers, subscriptions, service servers and clients and action servers and clients,
with the companion nodes of a process under that process's enclave. :data:`GUARDS` are
the rules the policy must keep: who alone may command the arm and the gripper, and who
alone may ask the executor for a grasp.

A policy here is ``{enclave: {kind: {fully qualified name}}}`` with the kinds of
:data:`KINDS`, as SROS2's policy format (version 0.2.0) names them.
"""

import fnmatch
import xml.etree.ElementTree as ElementTree

# kind -> (the policy's list element, its item element); the attribute is the kind
KINDS = {
    'publish': ('topics', 'topic'),
    'subscribe': ('topics', 'topic'),
    'reply': ('services', 'service'),
    'request': ('services', 'service'),
    'execute': ('actions', 'action'),
    'call': ('actions', 'action'),
}
# (kind, name in the cell's namespace) -> the node names that alone may use it: the arm
# and the gripper take commands from the executor only, and the executor takes grasps
# from the supervisor only (issue 18). A name is checked in every cell namespace.
GUARDS = {
    ('publish', 'arm_controller/joint_trajectory'): {'grasp_executor'},
    ('call', 'arm_controller/follow_joint_trajectory'): {'grasp_executor'},
    ('call', 'gripper_controller/gripper_cmd'): {'grasp_executor'},
    ('call', 'execute_grasp'): {'grasp_supervisor'},
}
# What a person or a script that runs the cell (``ros2 action send_goal``, ``./cell
# learn``'s job) needs, under the enclave ``/operator``: learn goals and the cell's status,
# objects placed in the simulator, and the simulator's ground truth that the learn job
# reports outcomes by (evaluation, never the learning loop). Names in the cell's namespace.
OPERATOR = '/operator'
OPERATOR_USES = {
    'call': {'learn_grasp'},
    'request': {'sim/spawn_object', 'sim/remove_object', 'sim/get_object_state'},
    'subscribe': {'cell/status'},
}


class PolicyError(ValueError):
    """A policy file that cannot be read, or a policy that breaks a guard."""


def in_namespace(namespace, name):
    """``name`` (relative) in ``namespace``, fully qualified: ``/cell_1/execute_grasp``."""
    parts = [p for p in (namespace or '').split('/') if p] + [name]
    return '/' + '/'.join(parts)


def enclave_of(namespace, name):
    """The enclave of node ``name`` in ``namespace``: its fully qualified name."""
    return in_namespace(namespace, name)


def empty():
    return {kind: set() for kind in KINDS}


def with_operator(policy, namespaces):
    """``policy`` and the operator's enclave for the cells in ``namespaces``."""
    grants = policy.setdefault(OPERATOR, empty())
    for namespace in namespaces:
        for kind, names in OPERATOR_USES.items():
            grants[kind] |= {in_namespace(namespace, n) for n in names}
    return policy


def guard_violations(policy, namespaces):
    """Every grant that breaks a guard: ``[(enclave, kind, name)]``."""
    wrong = []
    for (kind, name), allowed in GUARDS.items():
        for namespace in namespaces:
            full = in_namespace(namespace, name)
            mine = {enclave_of(namespace, node) for node in allowed}
            for enclave, grants in policy.items():
                if enclave in mine:
                    continue
                if any(fnmatch.fnmatchcase(full, pattern) for pattern in grants.get(kind, ())):
                    wrong.append((enclave, kind, full))
    return sorted(wrong)


def missing(policy, used):
    """What ``used`` (a snapshot: the same form as a policy) needs that ``policy`` does
    not grant: ``[(enclave, kind, name)]``. A granted name may be a DDS pattern (``*``)."""
    lacking = []
    for enclave, kinds in used.items():
        grants = policy.get(enclave)
        for kind, names in kinds.items():
            for name in names:
                patterns = grants.get(kind, ()) if grants is not None else ()
                if not any(fnmatch.fnmatchcase(name, p) for p in patterns):
                    lacking.append((enclave, kind, name))
    return sorted(lacking)


def to_xml(policy):
    """The policy as SROS2's policy XML (version 0.2.0): one profile per enclave, every
    name fully qualified, ALLOW only (DDS denies what is not granted)."""
    root = ElementTree.Element('policy', version='0.2.0')
    enclaves = ElementTree.SubElement(root, 'enclaves')
    for path in sorted(policy):
        enclave = ElementTree.SubElement(enclaves, 'enclave', path=path)
        profiles = ElementTree.SubElement(enclave, 'profiles')
        namespace, _, node = path.rpartition('/')
        profile = ElementTree.SubElement(profiles, 'profile', ns=namespace or '/', node=node)
        for kind, (listing, item) in KINDS.items():
            names = sorted(policy[path].get(kind, ()))
            if names:
                element = ElementTree.SubElement(profile, listing, {kind: 'ALLOW'})
                for name in names:
                    ElementTree.SubElement(element, item).text = name
    ElementTree.indent(root)
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        + ElementTree.tostring(root, encoding='unicode')
        + '\n'
    )


def from_xml(text):
    """A policy from SROS2's policy XML as :func:`to_xml` writes it (ALLOW rules, fully
    qualified names); raises :class:`PolicyError` on anything else."""
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as error:
        raise PolicyError(f'not a policy: {error}') from None
    if root.tag != 'policy' or root.get('version') != '0.2.0':
        raise PolicyError('not an SROS2 policy of version 0.2.0')
    policy = {}
    for enclave in root.iter('enclave'):
        path = enclave.get('path', '')
        if not path.startswith('/'):
            raise PolicyError(f'enclave path {path!r} is not absolute')
        grants = policy.setdefault(path, empty())
        for profile in enclave.iter('profile'):
            for element in profile:
                for kind, value in element.attrib.items():
                    if kind not in KINDS or KINDS[kind][0] != element.tag:
                        raise PolicyError(f'{path}: <{element.tag} {kind}=...> is not a rule')
                    if value != 'ALLOW':
                        raise PolicyError(f'{path}: only ALLOW rules are read, not {value}')
                    for item in element:
                        name = (item.text or '').strip()
                        if item.tag != KINDS[kind][1] or not name.startswith('/'):
                            raise PolicyError(
                                f'{path}: {kind} {name!r} is not a fully qualified name'
                            )
                        grants[kind].add(name)
    if not policy:
        raise PolicyError('the policy has no enclave')
    return policy

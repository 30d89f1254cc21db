"""Present objects to a running cell, one learn_grasp goal each, and report every
presentation against the simulator's ground truth (the learn job's and the experiments'
driver; the learning loop never sees that truth).

An object is a catalog name or a URDF file. A URDF file is spawned by its path and
learned under its label (the file name without ``.urdf``), as ``./cell eval`` names it:
the store, the similarity library and the report then use the same names in both.
With ``final`` set, each presentation ends as ``./cell eval``'s does: the object is put
back at the presentation's pose and the learned grasp is tried once more, graded by the
side camera (a ``use_learned`` goal).
"""

import contextlib
import math
import os
import sys
import time

import yaml
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient

from grasp_bringup.graph_calls import call_service, spin_until
from grasp_common.store import Store
from grasp_common.truth import TRUE_LINE
from grasp_learner.supervisor_core import distance_from_line
from grasp_msgs.action import LearnGrasp
from grasp_msgs.srv import GetObjectState, RemoveObject, ResetObject, SpawnObject

# mm: a grasp the cell calls optimal that lies farther from the true centre of mass is
# reported not optimal (grasp_common.truth, shared with ./cell eval)
TRULY_OPTIMAL_MM = TRUE_LINE


def label_of(name):
    """The name an object is learned and reported under: a URDF file's name without
    ``.urdf``, a catalog name as it is."""
    return os.path.basename(name).removesuffix('.urdf') if name.endswith('.urdf') else name


def resolved(objects):
    """``objects`` with every URDF path made absolute (the simulator runs elsewhere)."""
    return [os.path.abspath(n) if n.endswith('.urdf') else n for n in objects]


def object_dirs_file(objects, path):
    """Write a parameter file that lets the simulator load the URDF ``objects`` (its
    ``extra_object_dirs``: each file's directory) and return its path; None when every
    object is a catalog name. Duplicate labels are refused: two files of one name would
    share what is learned."""
    files = [n for n in objects if n.endswith('.urdf')]
    if not files:
        return None
    labels = [label_of(n) for n in objects]
    twice = sorted({n for n in labels if labels.count(n) > 1})
    if twice:
        raise ValueError(f'objects named twice: {", ".join(twice)}')
    missing = [n for n in files if not os.path.isfile(n)]
    if missing:
        raise ValueError(f'URDF file not found: {", ".join(missing)}')
    dirs = []
    for n in files:
        d = os.path.dirname(os.path.realpath(n))
        if d not in dirs:
            dirs.append(d)
    with open(path, 'w') as out:
        yaml.safe_dump({'/**': {'ros__parameters': {'extra_object_dirs': dirs}}}, out)
    return path


def progress(name, feedback, steps_max):
    width = 24
    done = min(width, int(width * feedback.step / max(steps_max, 1)))
    bar = '#' * done + '.' * (width - done)
    sys.stdout.write(
        f'\r  {name:12s} [{bar}] step {feedback.step:3d}/{steps_max} '
        f'{feedback.learner:11s} last penalty {feedback.last_penalty:7.3f}'
    )
    sys.stdout.flush()


class CellStopped(Exception):
    """The cell stopped (a node died) while the job waited on it."""


class GoalAborted(RuntimeError):
    """The supervisor aborted a learn_grasp goal: the cell runs, but could not do it."""


def learn_object(node, client, name, steps_max, outcome, strategy='', use_learned=False, bar=True):
    goal = LearnGrasp.Goal(
        object_name=name, steps_max=steps_max, strategy=strategy, use_learned=use_learned
    )
    sent = client.send_goal_async(
        goal, feedback_callback=(lambda f: progress(name, f.feedback, steps_max)) if bar else None
    )
    if not spin_until(node, lambda: sent.done() or 'result' in outcome, 60.0):
        raise RuntimeError('learn_grasp goal not answered')
    if 'result' in outcome:
        raise CellStopped(outcome['result'][1])
    if not sent.result().accepted:
        raise RuntimeError('learn_grasp goal not accepted')
    result = sent.result().get_result_async()
    spin_until(node, lambda: result.done() or 'result' in outcome, 3600.0)
    if bar:
        sys.stdout.write('\n')
    if 'result' in outcome and not result.done():
        raise CellStopped(outcome['result'][1])
    if not result.done():
        raise RuntimeError('learn_grasp timed out')
    if result.result().status == GoalStatus.STATUS_ABORTED:
        # the cell could not run the goal (a service or an image missing): the session
        # stops with the reason instead of reporting a presentation without trials
        raise GoalAborted(f'learn_grasp on {name} aborted: {result.result().result.message}')
    return result.result().result


def present(node, namespace, plan, args, store, outcome, log=None):
    """Present ``plan`` (``[(presentation, object name)]``, in order) to the cell in
    ``namespace`` ('' for a lone cell): spawn at a random pose (or at ``(x, y, yaw)``, m and
    rad in the table frame, as a third item of the entry), one learn_grasp goal, the
    report's row from the result and the simulator's ground truth, remove. ``args``:
    ``steps``, ``strategy``, ``use_learned``, ``timeout`` and (optional) ``final``.
    Returns the rows."""
    prefix = f'{namespace}/' if namespace else ''
    services = (
        node.create_client(SpawnObject, f'{prefix}sim/spawn_object'),
        node.create_client(RemoveObject, f'{prefix}sim/remove_object'),
        node.create_client(GetObjectState, f'{prefix}sim/get_object_state'),
        node.create_client(ResetObject, f'{prefix}sim/reset_object'),
    )
    client = ActionClient(node, LearnGrasp, f'{prefix}learn_grasp')
    # this process's own discovery of the cell's servers, as long as the cell's bring-up
    # may take (``--timeout``): on a loaded machine a new participant finds 20-odd nodes
    # slowly, and a cell that is up is worth the wait
    for waiting in services:
        if not waiting.wait_for_service(timeout_sec=args.timeout):
            raise RuntimeError(f'{waiting.srv_name} not available after {args.timeout:g} s')
    if not client.wait_for_server(timeout_sec=args.timeout):
        raise RuntimeError(f'{prefix}learn_grasp not available after {args.timeout:g} s')
    rows = []
    with contextlib.closing(Store(store)) as stored:
        for presentation, name, *pose in plan:
            pose = pose[0] if pose else None
            rows.append(
                _present_one(
                    node, (*services, client), presentation, name, pose, args, stored, outcome, log
                )
            )
            if namespace:
                rows[-1]['cell'] = namespace
            if log is not None:
                row = rows[-1]
                log(
                    f'[{namespace.strip("/")}] {row["object"]} #{presentation}: '
                    f'{row["trials"]} trials, {"optimal" if row["success"] else "not optimal"}'
                )
    return rows


def _present_one(node, clients, presentation, name, pose, args, store, outcome, log):
    """One presentation of ``present`` (``pose``: None, a random one): its report row."""
    spawn, remove, truth, reset, client = clients
    final = getattr(args, 'final', False)
    label = label_of(name)
    request = SpawnObject.Request(name=name, random_pose=pose is None)
    if pose is not None:
        request.pose.x, request.pose.y, request.pose.yaw = (float(v) for v in pose)
    spawned = call_service(node, spawn, request)
    if not spawned.success:
        raise RuntimeError(spawned.message)
    if final and pose is None:  # the final trial starts where the presentation did
        placed = call_service(node, reset, ResetObject.Request(object_id=spawned.object_id))
        if not placed.success:
            raise RuntimeError(placed.message)
        pose = placed.pose.x, placed.pose.y, placed.pose.yaw
    t0 = time.monotonic()
    result = learn_object(
        node, client, label, args.steps, outcome, args.strategy, args.use_learned, not log
    )
    wall = time.monotonic() - t0
    state = call_service(node, truth, GetObjectState.Request(object_id=spawned.object_id))
    com = state.center_of_mass
    trials = store.trials(label)
    centre = trials[-1]['centre_of_area'] if trials else {'x': math.nan, 'y': math.nan}
    g = result.grasp
    case = 'ABC'[result.similarity_decision] if result.similarity_decision <= 2 else '?'
    similar = (
        f'{case} ({result.similar_object} at {result.tree_distance * 1000:.0f} mm)'
        if result.similar_object
        else 'C (library empty)'
    )
    row = {
        'object': label,
        'presentation': presentation,
        'trials': result.trials,
        'best_trial': result.best_trial,
        'known': result.known_object,
        'similarity': similar,
        'position_learner': result.position_learner_id,
        'success': result.success,
        'grade': result.grade,
        'hold_torque_mNm': result.hold_torque * 1000,
        'grasp_to_centre_of_area_mm': math.hypot(g.x - centre['x'], g.y - centre['y']) * 1000,
        'grasp_to_centre_of_mass_mm': math.hypot(g.x - com.x, g.y - com.y) * 1000,
        # the hold torque depends on the centre of mass's distance from the line
        'centre_of_mass_to_line_mm': 1000 * distance_from_line((com.x, com.y), g.x, g.y, g.yaw),
        'wall_s': wall,
        'message': result.message,
        'orientation_penalties': list(result.orientation_penalties),
        'position_penalties': list(result.position_penalties),
    }
    # the report checks the cell's own 'optimal' against the ground truth (issue 43): the
    # grasp line on the true centre of mass, as ./cell eval judges it (an L's centre of mass
    # lies off the material: the fingers cannot close on it, the line can pass through it)
    row['truly_optimal'] = bool(
        result.success and row['centre_of_mass_to_line_mm'] <= TRULY_OPTIMAL_MM
    )
    if final:
        row.update(_final(node, reset, client, spawned.object_id, label, pose, outcome))
    call_service(node, remove, RemoveObject.Request(object_id=spawned.object_id))
    return row


def _final(node, reset, client, object_id, label, pose, outcome):
    """The learned grasp once more from the presentation's pose, graded (``./cell eval``'s
    final trial): ``final_grade`` (-1: not graded) and ``final_success`` (graded 80 or
    more)."""
    request = ResetObject.Request(object_id=object_id, random_pose=False)
    request.pose.x, request.pose.y, request.pose.yaw = (float(v) for v in pose)
    placed = call_service(node, reset, request)
    if not placed.success:
        raise RuntimeError(placed.message)
    result = learn_object(node, client, label, 1, outcome, use_learned=True, bar=False)
    return {'final_grade': result.grade, 'final_success': bool(result.success)}


def report(rows):
    """The learn job's table of ``rows`` (``present``'s), and why a row is not optimal."""
    lines = []
    lines.append(
        '\nThe grasp of each row is the goal\'s best by the cell\'s own valuation (trial "best").'
    )
    lines.append(
        f'{"object":13s} {"#":>2s} {"trials":>6s} {"best":>4s} {"optimal":>7s} {"grade":>5s} '
        f'{"|T| mNm":>8s} '
        f'{"to CoA mm":>9s} {"to CoM mm":>9s} {"CoM-line":>8s} {"wall s":>7s}  similarity case '
        '-> position learner'
    )
    for r in rows:
        grade = f'{r["grade"]:5.0f}' if r['grade'] >= 0 else '    -'
        optimal = 'False*' if r['success'] and not r['truly_optimal'] else str(r['success'])
        lines.append(
            f'{r["object"]:13s} {r["presentation"]:2d} {r["trials"]:6d} {r["best_trial"]:4d} '
            f'{optimal:>7s} {grade} '
            f'{abs(r["hold_torque_mNm"]):8.2f} {r["grasp_to_centre_of_area_mm"]:9.1f} '
            f'{r["grasp_to_centre_of_mass_mm"]:9.1f} {r["centre_of_mass_to_line_mm"]:8.1f} '
            f'{r["wall_s"]:7.1f}  '
            f'{r["similarity"]} -> '
            f'{r["position_learner"]}'
        )
    for r in rows:
        if not r['success']:
            lines.append(f'  {r["object"]} #{r["presentation"]}: {r["message"]}')
        elif not r['truly_optimal']:
            lines.append(
                f'  {r["object"]} #{r["presentation"]}: False*: valued optimal by the cell, but '
                f'its grasp line {r["centre_of_mass_to_line_mm"]:.1f} mm from the true centre '
                f'of mass (more than {TRULY_OPTIMAL_MM:g} mm: not optimal)'
            )
    return '\n'.join(lines)

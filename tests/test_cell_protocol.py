"""The three cells that Algorithm 1 drives implement supervisor_core.Cell."""

import importlib.util
import os

from grasp_evaluation.in_process_cell import InProcessCell
from grasp_learner.grasp_supervisor import Supervisor
from grasp_learner.supervisor_core import Cell

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scripted_cell():
    path = os.path.join(ROOT, 'src', 'grasp_learner', 'test', 'test_supervisor_core.py')
    spec = importlib.util.spec_from_file_location('supervisor_core_tests', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.ScriptedCell


def test_every_cell_implements_the_protocol():
    for cls in (Supervisor, InProcessCell, scripted_cell()):
        assert issubclass(cls, Cell), cls.__name__


def test_the_protocol_is_what_algorithm_1_calls():
    class Partial:
        def features(self, grasp, obs):
            return None

    assert not issubclass(Partial, Cell)

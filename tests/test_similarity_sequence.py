"""Zhang & Roessler's Fig. 5 with catalog objects seen by the simulated hand camera:
C for the first ledge, B from it for a similar ledge, C for a very different aggregate,
B from that aggregate for its variant."""

import importlib.util
import os

from grasp_similarity.library import CASE_B, CASE_C

EXPERIMENT = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
    'experiments',
    'fig5_similarity_sequence.py',
)
_spec = importlib.util.spec_from_file_location('fig5_similarity_sequence', EXPERIMENT)
fig5 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fig5)
SEQUENCE, run = fig5.SEQUENCE, fig5.run


def test_the_fig5_sequence_of_decisions():
    rows = run(SEQUENCE, steps=1, seed=3)
    (_, first, _, case1, learner1, _, _), second, third, fourth = rows
    assert not first and case1 == CASE_C and learner1 == 'ledge_5'
    assert second[1] == 'ledge_5' and second[3] == CASE_B and second[4] == 'ledge_3'
    assert third[3] == CASE_C and third[4] == 't_shape'
    assert fourth[1] == 't_shape' and fourth[3] == CASE_B and fourth[4] == 't_shape_short'

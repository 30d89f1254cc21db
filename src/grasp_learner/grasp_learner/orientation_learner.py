"""orientation_learner: the orientation learner's node (grasp_learner.learner_node.LearnerNode)."""

from grasp_common import node_main
from grasp_learner.learner_core import ORIENTATION
from grasp_learner.learner_node import PARAMETERS, LearnerNode

__all__ = ['PARAMETERS', 'main']  # PARAMETERS: the node's table, for docs/parameters.md


def main(args=None):
    node_main.entry(lambda: LearnerNode(ORIENTATION), args=args)


if __name__ == '__main__':
    main()

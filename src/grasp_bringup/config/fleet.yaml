# A fleet on one machine: two copies of the default cell, each in its own namespace
# (/cell_0, /cell_1: simulator, executor, vision, valuation, supervisor, monitor), around
# one set of knowledge nodes in the root namespace that every cell calls. The store is
# $CELL_STORE (./cell up --fleet sets it: a SQLite file on one machine; postgresql://...
# when the knowledge nodes serve cells on several machines). Format: grasp_bringup/fleet.py.
cells: 2
cell: package://grasp_bringup/config/cell.yaml
knowledge: [orientation_learner, position_learner, object_similarity, kamon_learner]

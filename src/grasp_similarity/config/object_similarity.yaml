/**:
  ros__parameters:
    distance: edit          # edit (Zhang-Shasha) or alignment (Jiang-Wang-Zhang)
    d_min: 0.015            # m: case A (reuse the learner) within this tree distance
    d_max: 0.075            # m: case B (start from a copy) within this; case C beyond
    store_path: ""          # SQLite store; empty: $CELL_STORE or ./var/cell.db

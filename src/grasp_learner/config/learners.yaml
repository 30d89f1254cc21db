# orientation_learner and position_learner
/**:
  ros__parameters:
    store_path: ""            # empty: $CELL_STORE, else ./var/cell.db
    seed: 0

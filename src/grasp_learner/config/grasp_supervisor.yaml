/**:
  ros__parameters:
    strategy: zhang                 # zhang (the two learners), hybrid (Kamon's proposal refined by them),
                                    # kamon, heuristic or centroid (one trial each)
    steps_max: 30
    orientation_steps: 4
    position_steps: 6
    orientation_tolerance: 0.3      # locally optimal when the penalty is above -this
    torque_threshold: 0.002         # N m: globally optimal below
    search_view: [0.52, 0.0, 0.45]  # m: x, y, height
    view_height: 0.40               # m
    second_view_area: 3.0e-5        # m^2 hidden behind tall parts: look again from over them
    max_opening: 0.08               # m
    gripper_force: 20.0             # N
    hold_time: 0.8                  # s
    approach_height: 0.10           # m
    grasp_offset: 0.007             # m above half the object's height
    grasp_limit: 0.06               # m
    start_on_part: true             # first grasp on the medial axis when the centre of area is off the part
    optimal_after_orientation: true # Algorithm 1's final test also after the orientation episode
    optimal_needs_both: true        # the final test also needs the object not moved; false: |T| alone (Results)
    hand_on: stable                 # what an episode that misses its goal hands on: last, stable
                                    # (the last grasp that held, when the last did not) or best
    start_from_learned: true        # a known object's goal starts from its learned grasp, tried first
    call_timeout: 120.0             # s (wall)
    use_similarity: true            # position learner by tree distance (object_similarity)
    finger_reach: 0.012             # m: fingertips below the tool frame (the side-view grade's reference)
    side_view_timeout: 10.0         # s (wall) to wait for the side view of a graded trial
    store_path: ""

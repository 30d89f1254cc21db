# Parameters of grasp_learner kamon_learner (Kamon, Flash & Edelman's scheme). Grades
# 0..100; angles in rad; the quality space is (a1, a2, d) scaled by quality_scale.
/**:
  ros__parameters:
    estimator: ranges+nn        # none, ranges, nn, rbf, ranges+nn, ranges+rbf, ranges+nn+rbf
    success_grade: 80.0         # an estimate at least this is a go
    store_grade: 90.0           # store a trial graded at least this
    keep_grade: 90.0            # delete an example whose average falls below
    fail_grade: 70.0            # delete an example that matches a trial graded below
    radius: 0.12                # initial matching radius of an example
    radius_shrink: 0.7          # its factor after each failure it matched
    min_separation: 0.05        # a new example is stored only this far from the others
    quality_scale: [1.0, 1.0, 2.0]
    margin_rate: 0.1            # ranges margins (possible - example) exp(-rate n)
    rbf_width: 0.15
    f1_sigma: 0.15              # S3: f1 ~ N(0, sigma) in main-axis lengths
    f2_mean: 0.0873             # S3: rad (5 deg) towards the centre of mass
    f2_sigma: 0.1745            # rad (10 deg)
    heuristic_tries: 60
    seed: 0
    store_path: ""              # empty: $CELL_STORE or ./var/cell.db

# Parameters of grasp_learner self_valuation. SI units, radians.
# Only what the default cell sets differently from the node's defaults, each with the reason.
# Every parameter, its default, range and meaning: docs/parameters.md (./cell params).
/**:
  ros__parameters: {}

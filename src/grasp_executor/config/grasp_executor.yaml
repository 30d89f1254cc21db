# Parameters of grasp_executor grasp_executor. SI units, radians.
# Only what the default cell sets differently from the node's defaults, each with the reason.
# Every parameter, its default, range and meaning: docs/parameters.md (./cell params).
/**:
  ros__parameters: {}

# One n-finger force-closure grasp.
fcgrasp/GraspContact[] contacts  # the last one is the nth finger; see each one's `observed`
float64 basis_quality       # eq. 4 quality of the best basis of the first n-1 fingers
float64 epsilon             # largest-ball quality (exact checker); NaN when not computed
string test                 # the nth-finger test that accepted it: "basis" or "classic"
float64 normal_tolerance_deg  # normal error (deg) at every contact at once that keeps it force closure
float64 min_mu                # smallest friction coefficient at which it is force closure

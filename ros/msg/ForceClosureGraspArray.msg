# The grasps planned for one cloud.
uint8 OK = 0               # grasps found
uint8 NO_GRASP = 1         # none found within the planner's limits (message says which)
uint8 NO_GRASP_EXISTS = 2  # every friction cone in one open half-space, or all the contacts' wrenches (cones narrowed by their bounds) together not force closure
uint8 BAD_INPUT = 3        # the cloud or the request is invalid (message names the problem)

std_msgs/Header header              # frame_id and stamp of the input cloud
fcgrasp/ForceClosureGrasp[] grasps
geometry_msgs/Point torque_reference  # c of the wrenches (w = (f; (p - c) x f / rho))
float64 torque_scale                  # rho
uint32 points                       # points the planner used
float64 mu                          # the friction coefficient planned with (normal_tolerance_deg's)
uint32 cone_edges                   # edges of each linearised friction cone
uint32 excluded_orientation         # points left out: their normals may point inward
uint32 excluded_normal_error        # points left out: their normal's error bound reaches atan(mu)
uint32 views                        # registered views merged (~views, through tf2 into ~fixed_frame)
string completion                   # the completion used: none, symmetry, horizontal symmetry, two symmetries, cylinder, sphere or box
uint32 predicted_points             # of `points`, those the completion predicted (not seen)
float64 planning_time               # seconds from the cloud's arrival to this result
string[] stage_names                # where that time went, step by step: convert, the front end's steps (finite, plane, cluster, outliers, normals, orientation_check, completion, crop, downsampling, confidence), plan, epsilon
float64[] stage_times               # seconds, one per stage_names
uint8 status
string message                      # one line: what happened

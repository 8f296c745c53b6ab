# One n-finger force-closure grasp.
fcgrasp/GraspContact[] contacts  # the last one is the nth finger; see each one's `observed`
float64 basis_quality       # eq. 4 quality of the best basis of the first n-1 fingers
float64 epsilon             # largest-ball quality (exact checker); NaN when not computed
string test                 # the nth-finger test that accepted it: "basis", "cone", "cone-full" or "classic"
float64 normal_tolerance_deg  # normal error (deg) at every contact at once that keeps it force closure
float64 min_mu                # smallest friction coefficient at which it is force closure
# With ~hand_description: the hand that reaches this grasp (DESIGN.md's hand card). All false or
# empty without a hand.
bool has_hand
string hand_root_link              # the frame of palm_pose's child: the URDF's root link (the palm)
geometry_msgs/Pose palm_pose       # the hand's root link in the cloud's frame
string[] hand_tips                 # the fingertip links, in the hand's finger order
int32[] finger_contacts            # per finger (hand_tips' order), its contact's position in `contacts`
float64[] tip_errors               # per finger, its tip sphere's centre from that contact's p + r n
sensor_msgs/JointState hand_state  # every finger joint at the grasp (radians, or metres if prismatic)
sensor_msgs/JointState pre_grasp_state  # the same joints with each tip 2 cm back along its contact's normal
float64 joint_limit_margin         # the smallest distance of a joint from either of its limits
float64 hand_clearance             # the smallest distance from the object's points to the palm and the non-distal links

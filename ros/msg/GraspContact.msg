# One finger contact of a grasp (conventions of fcgrasp's DESIGN.md).
int32 index                          # point index in the cloud the planner used (after downsampling)
int32 source_index                   # index of that point in the input cloud (row-major if organised)
geometry_msgs/Point position         # in the input's frame and units
geometry_msgs/Vector3 normal         # outward unit normal
geometry_msgs/Vector3[] force_edges  # the m edge forces of the linearised friction cone (into the object)
bool observed                        # seen by the sensor (true), or predicted by ~complete (false)

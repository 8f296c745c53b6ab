<library path="libfcgrasp_nodelet">
  <class name="fcgrasp/GraspPlannerNodelet" type="fcgrasp::ros1::GraspPlannerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Plans n-finger force-closure grasps for each sensor_msgs/PointCloud2 on ~input; publishes
      fcgrasp/ForceClosureGraspArray on ~grasps and visualization_msgs/MarkerArray on ~markers,
      and offers the service ~plan (fcgrasp/PlanForceClosureGrasps).
    </description>
  </class>
</library>

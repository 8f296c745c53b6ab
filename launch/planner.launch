<launch>
  <!-- The grasp planner as a nodelet. manager: the name of a running nodelet manager to load it
       into; empty (the default) starts a manager of its own. input: the PointCloud2 topic. -->
  <arg name="manager" default=""/>
  <arg name="input" default="/camera/depth/points"/>
  <arg name="name" default="planner"/>
  <arg name="fingers" default="4"/>
  <arg name="mu" default="0.5"/>
  <arg name="grasps" default="5"/>
  <!-- Seconds from a cloud's arrival to its answer, the front end included. -->
  <arg name="time_limit" default="2.0"/>
  <!-- A depth camera over a table: the table removed and the largest cluster kept by default
       (remove_plane:=false cluster:=none for a cloud of the object alone). -->
  <arg name="remove_plane" default="true"/>
  <arg name="cluster" default="largest"/>
  <!-- nth-finger test: basis (the paper's), cone, cone-full (complete) or classic (qhull). -->
  <arg name="test" default="basis"/>
  <!-- Keep the deepest completion of a scan instead of the first (with test cone or cone-full). -->
  <arg name="deepest" default="false"/>
  <!-- Bound each estimated normal's error and narrow each contact's cone by it (README, "Normal
       confidence"); noise: the sensor's depth noise in metres, 0 to estimate it. -->
  <arg name="normal_confidence" default="true"/>
  <arg name="noise" default="0.0"/>
  <!-- A single view's unseen side: default (auto on one view over a removed table, or with an
       ~up parameter; nothing on merged views), none, symmetry, primitive or auto (README,
       "Single views"). max_predicted: contacts per grasp on predicted points;
       table_clearance: metres above the table that are no contact. -->
  <arg name="complete" default="default"/>
  <arg name="max_predicted" default="2"/>
  <arg name="table_clearance" default="0.01"/>
  <!-- Views merged through tf2: each cloud moved into fixed_frame, the last `views` merged;
       empty fixed_frame: each cloud alone in its own frame. -->
  <arg name="fixed_frame" default=""/>
  <arg name="views" default="1"/>
  <arg name="tf_timeout" default="0.5"/>
  <!-- Only grasps this hand reaches (README, "Hands"): its URDF file (empty: contacts alone, no
       hand), its fingertip links separated by commas (empty: the URDF's leaf links) and the
       clearance of its palm and non-distal links in metres. A stack that has the URDF as a
       string sets the nodelet's ~hand_description instead. -->
  <arg name="hand_description_file" default=""/>
  <arg name="hand_tips" default=""/>
  <arg name="hand_clearance" default="0.002"/>
  <!-- The manager's process keeps freed memory for the next cloud (process-wide; README). -->
  <arg name="keep_memory" default="true"/>

  <arg name="own_manager" value="$(eval manager == '')"/>
  <arg name="manager_name" value="$(eval (name + '_manager') if manager == '' else manager)"/>
  <node if="$(arg own_manager)" pkg="nodelet" type="nodelet" name="$(arg manager_name)"
        args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="$(arg name)"
        args="load fcgrasp/GraspPlannerNodelet $(arg manager_name)" output="screen">
    <remap from="~input" to="$(arg input)"/>
    <param name="fingers" value="$(arg fingers)"/>
    <param name="mu" value="$(arg mu)"/>
    <param name="grasps" value="$(arg grasps)"/>
    <param name="time_limit" value="$(arg time_limit)"/>
    <param name="remove_plane" value="$(arg remove_plane)"/>
    <param name="cluster" value="$(arg cluster)"/>
    <param name="test" value="$(arg test)"/>
    <param name="deepest" value="$(arg deepest)"/>
    <param name="normal_confidence" value="$(arg normal_confidence)"/>
    <param name="noise" value="$(arg noise)"/>
    <param name="complete" value="$(arg complete)"/>
    <param name="max_predicted" value="$(arg max_predicted)"/>
    <param name="table_clearance" value="$(arg table_clearance)"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="views" value="$(arg views)"/>
    <param name="tf_timeout" value="$(arg tf_timeout)"/>
    <param name="keep_memory" value="$(arg keep_memory)"/>
    <param if="$(eval hand_description_file != '')" name="hand_description_file"
           value="$(arg hand_description_file)"/>
    <param if="$(eval hand_description_file != '')" name="hand_clearance"
           value="$(arg hand_clearance)"/>
    <param if="$(eval hand_tips != '')" name="hand_tips" value="$(arg hand_tips)"/>
  </node>
</launch>

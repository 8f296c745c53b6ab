<launch>
  <!-- Plays the bundled sample (data/025_mug.ply, the YCB mug, as a cloud without normals) at
       1 Hz, plans grasps for each cloud, and opens RViz (Debian's rviz package) with demo.rviz
       when a display is there; rviz:=false turns it off. -->
  <arg name="rviz" default="$(eval optenv('DISPLAY', '') != '')"/>
  <arg name="file" default="$(find fcgrasp)/data/025_mug.ply"/>
  <arg name="time_limit" default="2.0"/>
  <node pkg="fcgrasp" type="cloud_file_publisher" name="sample_cloud" output="screen">
    <param name="file" value="$(arg file)"/>
    <param name="frame_id" value="object"/>
    <param name="rate" value="1.0"/>
  </node>
  <!-- The sample is the object alone, not a camera over a table. -->
  <include file="$(find fcgrasp)/launch/planner.launch">
    <arg name="input" value="/sample_cloud/output"/>
    <arg name="remove_plane" value="false"/>
    <arg name="cluster" value="none"/>
    <arg name="time_limit" value="$(arg time_limit)"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find fcgrasp)/launch/demo.rviz"/>
</launch>

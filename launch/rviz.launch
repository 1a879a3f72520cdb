<launch>
  <!-- rviz on the LiStereo outputs: config/listereo.rviz with its topics and fixed frame taken
       from these arguments (nodes/listereo_rviz writes the configured copy and starts rviz). -->
  <arg name="fixed_frame" default="base_link" doc="REP 105 vehicle frame; velo_link for bags without base_link" />
  <arg name="ns" default="listereo" doc="the nodelet's namespace (listereo.launch's ns)" />
  <arg name="left_image" default="/stereo/left/image_rect_color" />
  <arg name="velodyne_points" default="/velodyne_points" />
  <arg name="required" default="false" doc="true: closing rviz ends the launch" />
  <arg name="view" default="chase" doc="the camera: chase (behind and above) or side (from the right, level with the lens)" />
  <node pkg="listereo" type="listereo_rviz" name="rviz" required="$(arg required)"
        args="--fixed-frame $(arg fixed_frame) --ns $(arg ns) --left-image $(arg left_image) --velodyne-points $(arg velodyne_points) --view $(arg view)" />
</launch>

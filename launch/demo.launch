<launch>
  <!-- The README's main job: replays a bag through the LiStereo nodelet and records what it
       publishes (colourized depth, 16-bit depth, PLY clouds, panels) into `out`.
       scripts/demo.sh makes the bags from the bundled KITTI frames and runs this per bag. -->
  <arg name="bag" />
  <arg name="out" />
  <arg name="model" default="$(find listereo)/models/listereo_lite.pt" />
  <arg name="lidar_input" default="cloud" doc="cloud, or sparse_depth for bags with projected depth only" />
  <arg name="rate" default="0.2" doc="slow enough that no frame is dropped on 2 cores (10 Hz bags: 2 frames/s)" />
  <arg name="rviz" default="false" />
  <!-- replay.launch plays the bag once the nodelet listens: a one-frame bag played while the model
       still loads would lose its only frame. -->
  <arg name="max_frames" default="3" doc="PLY clouds and panels for the first N frames" />
  <!-- Online adaptation (listereo.launch): empty keeps the params file's value. -->
  <arg name="online_adaptation" default="" doc="true: fine-tune the network on the incoming frames" />
  <arg name="adaptation_period" default="" />
  <arg name="adaptation_threads" default="" />
  <arg name="adaptation_save_period" default="" />
  <arg name="adaptation_output" default="" />

  <include file="$(find listereo)/launch/replay.launch">
    <arg name="bag" value="$(arg bag)" />
    <arg name="model" value="$(arg model)" />
    <arg name="lidar_input" value="$(arg lidar_input)" />
    <arg name="rate" value="$(arg rate)" />
    <arg name="rviz" value="$(arg rviz)" />
    <arg name="approximate_sync" value="false" />  <!-- kitti_to_bag and listereo_sim stamp a frame's topics alike -->
    <arg name="monitor" value="false" />  <!-- the recorder ends the launch, once it has written the last frame -->
    <arg name="online_adaptation" value="$(arg online_adaptation)" />
    <arg name="adaptation_period" value="$(arg adaptation_period)" />
    <arg name="adaptation_threads" value="$(arg adaptation_threads)" />
    <arg name="adaptation_save_period" value="$(arg adaptation_save_period)" />
    <arg name="adaptation_output" value="$(arg adaptation_output)" />
  </include>

  <node pkg="listereo" type="listereo_demo_recorder" name="recorder" output="screen" required="true">
    <param name="out" value="$(arg out)" />
    <param name="max_frames" value="$(arg max_frames)" />
    <param name="idle_timeout" value="8.0" />
    <remap from="left/image" to="/kitti/camera_color_left/image_raw" />
    <remap from="left/camera_info" to="/kitti/camera_color_left/camera_info" />
    <remap from="depth" to="/listereo/depth/image" />
    <remap from="sparse" to="/listereo/sparse_depth/image" />
  </node>
</launch>

<launch>
  <!-- The README's main job: replays a bag through the LiStereo nodelet and records what it
       publishes (colourized depth, 16-bit depth, PLY clouds, panels) into `out`.
       scripts/demo.sh makes the bags from the bundled KITTI frames and runs this per bag. -->
  <arg name="bag" />
  <arg name="out" />
  <arg name="profile" default="accurate" doc="accurate or fast: see listereo.launch" />
  <arg name="model" default="$(eval find('listereo') + {'accurate': '/models/listereo_lite.pt', 'fast': '/models/listereo_fast.pt'}[profile])"
      doc="see listereo.launch" />
  <arg name="lidar_input" default="cloud" doc="cloud, or sparse_depth for bags with projected depth only" />
  <arg name="rate" default="0.2" doc="slow enough that no frame is dropped on 2 cores (10 Hz bags: 2 frames/s)" />
  <arg name="rviz" default="false" />
  <!-- replay.launch plays the bag once the nodelet listens: a one-frame bag played while the model
       still loads would lose its only frame. -->
  <arg name="max_frames" default="3" doc="PLY clouds and panels for the first N frames" />
  <!-- The node's parameters, as in listereo.launch (see its docs): empty keeps the params file's value.
       The include passes every argument on (pass_all_args), so each reaches the node. -->
  <arg name="params" default="$(find listereo)/config/listereo.yaml" doc="see listereo.launch" />
  <arg name="pipeline" default="$(find listereo)/config/pipeline.yaml" doc="see listereo.launch" />
  <arg name="image_pipeline_names" default="false" doc="see listereo.launch (the recorder reads depth/image)" />

  <arg name="approximate_sync" default="false" doc="kitti_to_bag and listereo_sim stamp a frame's topics alike" />
  <!-- parameter arguments: begin (rendered from src/nodelets/node_schema.cpp by listereo_params, docs/development.md) -->
  <arg name="device" default="" />
  <arg name="precision" default="" />
  <arg name="threads" default="" />
  <arg name="image_transport" default="" />
  <arg name="tf_timeout" default="" />
  <arg name="static_extrinsic" default="" />
  <arg name="min_range" default="" />
  <arg name="max_range" default="" />
  <arg name="min_depth" default="" />
  <arg name="queue_size" default="" />
  <arg name="max_interval" default="" />
  <arg name="lidar_anchoring" default="" />
  <arg name="mask_above_scan" default="" />
  <arg name="mask_above_scan_margin" default="" />
  <arg name="mask_above_scan_min_confidence" default="" />
  <arg name="points_decimation" default="" />
  <arg name="points_max_range" default="" />
  <arg name="mask_saturated" default="" />
  <arg name="min_confidence" default="" />
  <arg name="diagnostic_window" default="" />
  <arg name="diagnostic_min_rate" default="" />
  <arg name="diagnostic_max_rate" default="" />
  <arg name="diagnostic_warn_drop_ratio" default="" />
  <arg name="diagnostic_error_drop_ratio" default="" />
  <arg name="diagnostic_warn_latency" default="" />
  <arg name="diagnostic_error_latency" default="" />
  <arg name="online_adaptation" default="" />
  <arg name="adaptation_period" default="" />
  <arg name="adaptation_threads" default="" />
  <arg name="adaptation_save_period" default="" />
  <arg name="adaptation_output" default="" />
  <!-- parameter arguments: end -->

  <include file="$(find listereo)/launch/replay.launch" pass_all_args="true">
    <arg name="bag" value="$(arg bag)" />
    <arg name="model" value="$(arg model)" />
    <arg name="lidar_input" value="$(arg lidar_input)" />
    <arg name="rate" value="$(arg rate)" />
    <arg name="rviz" value="$(arg rviz)" />
    <arg name="approximate_sync" value="$(arg approximate_sync)" />
    <arg name="monitor" value="false" />  <!-- the recorder ends the launch, once it has written the last frame -->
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

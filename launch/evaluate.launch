<launch>
  <!-- Online evaluation: plays a bag with ground truth in real time (or slower) through the
       actual nodelet, and listereo_eval_node scores depth/image against the ground-truth topic
       and records latency and drops, as the vehicle would see them. The evaluator ends the launch
       (required) once no depth image has come for idle_timeout seconds, and writes its report. -->
  <arg name="bag" />
  <arg name="rate" default="1.0" />
  <arg name="loop" default="false" doc="play the bag forever: the launch runs until Ctrl-C, and the evaluator reports then" />
  <arg name="out" default="$(env PWD)/out/eval_online" />
  <arg name="profile" default="accurate" doc="accurate or fast: see listereo.launch" />
  <arg name="model" default="$(eval find('listereo') + {'accurate': '/models/listereo_lite.pt', 'fast': '/models/listereo_fast.pt'}[profile])"
      doc="see listereo.launch" />
  <arg name="params" default="$(find listereo)/config/listereo.yaml" />
  <arg name="device" default="" doc="cpu, cuda or auto; empty: the params file's (auto)" />
  <arg name="depth_gt" default="/kitti/camera_color_left/depth_gt" />
  <arg name="lidar_input" default="cloud" doc="cloud, or sparse_depth for bags with projected depth only" />
  <!-- replay.launch plays the bag once the nodelet and the evaluator listen (the model loads first). -->
  <arg name="evaluator_required" default="true" doc="the launch ends with the evaluator" />
  <arg name="approximate_sync" default="" doc="empty: the params file's (the evaluator waits for every frame itself)" />
  <!-- The node's parameters, as in listereo.launch (see its docs): empty keeps the params file's value.
       The include passes every argument on (pass_all_args), so each reaches the node. -->
  <arg name="pipeline" default="$(find listereo)/config/pipeline.yaml" doc="see listereo.launch" />
  <arg name="image_pipeline_names" default="false" doc="see listereo.launch (the evaluator reads depth/image)" />

  <!-- parameter arguments: begin (rendered from src/nodelets/node_schema.cpp by listereo_params, docs/development.md) -->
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
    <arg name="rate" value="$(arg rate)" />
    <arg name="loop" value="$(arg loop)" />
    <arg name="model" value="$(arg model)" />
    <arg name="params" value="$(arg params)" />
    <arg name="device" value="$(arg device)" />
    <arg name="lidar_input" value="$(arg lidar_input)" />
    <arg name="extra_topics" value="$(arg depth_gt)" />
    <arg name="approximate_sync" value="$(arg approximate_sync)" />
    <arg name="monitor" value="false" />  <!-- the evaluator ends the launch, with its report -->
  </include>

  <arg name="idle_timeout" default="10.0" doc="[s] without depth after the first frame: the replay is over" />
  <node pkg="listereo" type="listereo_eval_node" name="evaluator" output="screen" required="$(arg evaluator_required)">
    <param name="idle_timeout" value="$(arg idle_timeout)" />
    <param name="out" value="$(arg out)" />
    <param name="method" value="listereo:$(arg model)" />
    <remap from="depth" to="/listereo/depth/image" />
    <remap from="depth_gt" to="$(arg depth_gt)" />
    <remap from="stats" to="/listereo/stats" />
  </node>
</launch>

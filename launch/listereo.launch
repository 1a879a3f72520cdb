<launch>
  <!-- LiStereo dense depth on a vehicle. Inputs (remap them to your drivers):
         left/image_rect_color, left/camera_info, right/image_rect_color, right/camera_info, velodyne_points
       Outputs in the node's namespace (ns): depth/image (+camera_info), disparity, points,
         confidence/image, sparse_depth/image, stats, and /diagnostics.
       Every node parameter is an argument of the same name: empty (the default) keeps the value of
       the params and pipeline files. roslaunch ignores an argument no launch file declares, so
       scripts/check_launch.py (ctest launch_files) checks that every parameter the node reads is
       declared here and in every launch file that starts the node, and reaches the node. -->
  <arg name="ns" default="listereo" />
  <arg name="profile" default="accurate" doc="accurate: models/listereo_lite.pt (20 GFLOPs per KITTI frame); fast:
       models/listereo_fast.pt (5.4 GFLOPs, for 10 Hz on 2 cores; README, node section); model:= overrides it" />
  <arg name="model" default="$(eval find('listereo') + {'accurate': '/models/listereo_lite.pt', 'fast': '/models/listereo_fast.pt'}[profile])"
      doc="LiStereo checkpoint; default: the profile's" />
  <arg name="params" default="$(find listereo)/config/listereo.yaml" doc="node parameters (README table)" />
  <arg name="pipeline" default="$(find listereo)/config/pipeline.yaml"
       doc="projection, sync, anchoring, mask: the settings listereo_train and listereo_eval read too" />
  <arg name="manager" default="" doc="nodelet manager to load into; empty: a standalone nodelet process" />
  <arg name="left" default="/stereo/left" doc="namespace of the left rectified image and camera_info" />
  <arg name="right" default="/stereo/right" />
  <arg name="left_image" default="$(arg left)/image_rect_color" />
  <arg name="right_image" default="$(arg right)/image_rect_color" />
  <arg name="left_info" default="$(arg left)/camera_info" />
  <arg name="right_info" default="$(arg right)/camera_info" />
  <arg name="velodyne_points" default="/velodyne_points" />
  <arg name="sparse_depth_in" default="sparse_depth_in" />
  <arg name="image_pipeline_names" default="false" doc="true: publish points as points2 (stereo_image_proc's
       name) and depth/image as depth_registered/image_rect (+ depth_registered/camera_info, depth_image_proc's)" />

  <!-- The node's parameters (config/listereo.yaml, config/pipeline.yaml; README's parameter table): one argument each,
       empty keeps the params files' value. The keys from min_range to mask_above_scan_margin are pipeline.yaml's,
       which listereo_train and listereo_eval read too. -->
  <!-- parameter arguments: begin (rendered from src/nodelets/node_schema.cpp by listereo_params, docs/development.md) -->
  <!-- network -->
  <arg name="device" default="" doc="`cpu`, `cuda`, `cuda:N` or `auto` (CUDA when LibTorch has it and a GPU is present)" />
  <arg name="precision" default="" doc="`auto`: bfloat16 layers where the CPU has avx512_bf16 or amx_bf16, float32 elsewhere and on CUDA; the disparity distribution and soft argmax are float32 either way" />
  <arg name="threads" default="" doc="LibTorch intra-op threads; more than the cores present are lowered to them" />
  <!-- inputs -->
  <arg name="lidar_input" default="" doc="`cloud` (PointCloud2 on velodyne_points) or `sparse_depth` (32FC1 on sparse_depth_in)" />
  <arg name="image_transport" default="" doc="transport of the image inputs (`compressed`, ...); one whose plugin is not installed (Debian 12 ships no `compressed`) falls back to `raw` with an error naming the plugin and a WARN diagnostic" />
  <!-- extrinsic -->
  <arg name="tf_timeout" default="" doc="[s] wait for the LiDAR -&gt; left optical transform at the cloud stamp" />
  <arg name="static_extrinsic" default="" doc="look the transform up once and reuse it (a rigid mount)" />
  <!-- projection -->
  <arg name="min_range" default="" doc="[m] LiDAR returns closer than this are dropped (the ego vehicle, mount)" />
  <arg name="max_range" default="" doc="[m] LiDAR returns farther than this are dropped (an HDL-64E's rated range)" />
  <arg name="min_depth" default="" doc="[m] returns with a camera depth below this are behind the camera" />
  <!-- sync -->
  <arg name="approximate_sync" default="" doc="message_filters ApproximateTime; false: ExactTime, for bags whose topics share one stamp per frame" />
  <arg name="queue_size" default="" doc="messages kept per input while waiting for a match" />
  <arg name="max_interval" default="" doc="[s] largest stamp spread within one synced set (ApproximateTime)" />
  <!-- output -->
  <arg name="lidar_anchoring" default="" doc="multiply the network's depth by the locally smoothed LiDAR/prediction ratio (core/lidar_anchoring.h, not in the paper); false: the network's own output, after its fill fusion" />
  <arg name="mask_above_scan" default="" doc="NaN depth, disparity and points (confidence 0) above the LiDAR's top ring (core/scan_coverage.h); false: the fills extended upwards, blended with the network" />
  <arg name="mask_above_scan_margin" default="" doc="[px] rows kept above the highest return, besides half the ring spacing measured in the scan" />
  <arg name="mask_above_scan_min_confidence" default="" doc="with mask_above_scan false and a validity head: above the top ring, where only the stereo constrains the network, NaN depth and disparity where `confidence/image` is below this" />
  <arg name="points_decimation" default="" doc="[px] every n-th pixel in each direction goes into `points`" />
  <arg name="points_max_range" default="" doc="[m] deeper pixels become NaN points" />
  <arg name="mask_saturated" default="" doc="NaN (not d_max) where the network's depth saturates (README, &quot;Depth range&quot;)" />
  <arg name="min_confidence" default="" doc="with a validity head (the shipped model has one): NaN depth and disparity, and no point, where `confidence/image`, the probability that the depth is within max(1 m, 5 %), is below this; a model without one is never thresholded (README, &quot;Confidence&quot;)" />
  <!-- diagnostics -->
  <arg name="diagnostic_window" default="" doc="[s] sliding window of wall time of the values below (not /clock: under a replay it starts at 0 and stops with the bag)" />
  <arg name="diagnostic_min_rate" default="" doc="[Hz] output rate below: WARN (once a full window has passed and an output has subscribers)" />
  <arg name="diagnostic_max_rate" default="" doc="[Hz] output rate above: WARN" />
  <arg name="diagnostic_warn_drop_ratio" default="" doc="dropped / (dropped + published) at or above: WARN" />
  <arg name="diagnostic_error_drop_ratio" default="" doc="dropped / (dropped + published) at or above: ERROR" />
  <arg name="diagnostic_warn_latency" default="" doc="[s] mean latency, left stamp -&gt; outputs out, at or above: WARN" />
  <arg name="diagnostic_error_latency" default="" doc="[s] mean latency, left stamp -&gt; outputs out, at or above: ERROR" />
  <!-- adaptation -->
  <arg name="online_adaptation" default="" doc="fine-tune the network on the incoming frames in a background thread (README, &quot;Adapting to your vehicle&quot;)" />
  <arg name="adaptation_period" default="" doc="[frames] a self-supervised step on every n-th synced frame" />
  <arg name="adaptation_threads" default="" doc="LibTorch intra-op threads of the adapter thread (the Engine keeps `threads`); at most the cores present" />
  <arg name="adaptation_save_period" default="" doc="[s] between saves of the adapted weights (atomic), and one at shutdown" />
  <arg name="adaptation_output" default="" doc="file of the adapted weights; empty = not saved (a warning); the model file is refused" />
  <!-- parameter arguments: end -->

  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="dense_depth" output="screen"
          args="$(eval ('standalone listereo/DenseDepthNodelet' if manager == '' else 'load listereo/DenseDepthNodelet ' + manager))">
      <rosparam file="$(arg pipeline)" command="load" />
      <rosparam file="$(arg params)" command="load" />
      <param name="model" value="$(arg model)" />
      <!-- parameter values: begin (rendered from src/nodelets/node_schema.cpp by listereo_params, docs/development.md) -->
      <param if="$(eval device != '')" name="device" type="str" value="$(arg device)" />
      <param if="$(eval precision != '')" name="precision" type="str" value="$(arg precision)" />
      <param if="$(eval threads != '')" name="threads" type="int" value="$(arg threads)" />
      <param if="$(eval lidar_input != '')" name="lidar_input" type="str" value="$(arg lidar_input)" />
      <param if="$(eval image_transport != '')" name="image_transport" type="str" value="$(arg image_transport)" />
      <param if="$(eval tf_timeout != '')" name="tf_timeout" type="double" value="$(arg tf_timeout)" />
      <param if="$(eval static_extrinsic != '')" name="static_extrinsic" type="bool" value="$(arg static_extrinsic)" />
      <param if="$(eval min_range != '')" name="min_range" type="double" value="$(arg min_range)" />
      <param if="$(eval max_range != '')" name="max_range" type="double" value="$(arg max_range)" />
      <param if="$(eval min_depth != '')" name="min_depth" type="double" value="$(arg min_depth)" />
      <param if="$(eval approximate_sync != '')" name="approximate_sync" type="bool" value="$(arg approximate_sync)" />
      <param if="$(eval queue_size != '')" name="queue_size" type="int" value="$(arg queue_size)" />
      <param if="$(eval max_interval != '')" name="max_interval" type="double" value="$(arg max_interval)" />
      <param if="$(eval lidar_anchoring != '')" name="lidar_anchoring" type="bool" value="$(arg lidar_anchoring)" />
      <param if="$(eval mask_above_scan != '')" name="mask_above_scan" type="bool" value="$(arg mask_above_scan)" />
      <param if="$(eval mask_above_scan_margin != '')" name="mask_above_scan_margin" type="int" value="$(arg mask_above_scan_margin)" />
      <param if="$(eval mask_above_scan_min_confidence != '')" name="mask_above_scan_min_confidence" type="double" value="$(arg mask_above_scan_min_confidence)" />
      <param if="$(eval points_decimation != '')" name="points_decimation" type="int" value="$(arg points_decimation)" />
      <param if="$(eval points_max_range != '')" name="points_max_range" type="double" value="$(arg points_max_range)" />
      <param if="$(eval mask_saturated != '')" name="mask_saturated" type="bool" value="$(arg mask_saturated)" />
      <param if="$(eval min_confidence != '')" name="min_confidence" type="double" value="$(arg min_confidence)" />
      <param if="$(eval diagnostic_window != '')" name="diagnostic_window" type="double" value="$(arg diagnostic_window)" />
      <param if="$(eval diagnostic_min_rate != '')" name="diagnostic_min_rate" type="double" value="$(arg diagnostic_min_rate)" />
      <param if="$(eval diagnostic_max_rate != '')" name="diagnostic_max_rate" type="double" value="$(arg diagnostic_max_rate)" />
      <param if="$(eval diagnostic_warn_drop_ratio != '')" name="diagnostic_warn_drop_ratio" type="double" value="$(arg diagnostic_warn_drop_ratio)" />
      <param if="$(eval diagnostic_error_drop_ratio != '')" name="diagnostic_error_drop_ratio" type="double" value="$(arg diagnostic_error_drop_ratio)" />
      <param if="$(eval diagnostic_warn_latency != '')" name="diagnostic_warn_latency" type="double" value="$(arg diagnostic_warn_latency)" />
      <param if="$(eval diagnostic_error_latency != '')" name="diagnostic_error_latency" type="double" value="$(arg diagnostic_error_latency)" />
      <param if="$(eval online_adaptation != '')" name="online_adaptation" type="bool" value="$(arg online_adaptation)" />
      <param if="$(eval adaptation_period != '')" name="adaptation_period" type="int" value="$(arg adaptation_period)" />
      <param if="$(eval adaptation_threads != '')" name="adaptation_threads" type="int" value="$(arg adaptation_threads)" />
      <param if="$(eval adaptation_save_period != '')" name="adaptation_save_period" type="double" value="$(arg adaptation_save_period)" />
      <param if="$(eval adaptation_output != '')" name="adaptation_output" type="str" value="$(arg adaptation_output)" />
      <!-- parameter values: end -->
      <remap from="left/image_rect_color" to="$(arg left_image)" />
      <remap from="right/image_rect_color" to="$(arg right_image)" />
      <remap from="left/camera_info" to="$(arg left_info)" />
      <remap from="right/camera_info" to="$(arg right_info)" />
      <remap from="velodyne_points" to="$(arg velodyne_points)" />
      <remap from="sparse_depth_in" to="$(arg sparse_depth_in)" />
      <remap if="$(arg image_pipeline_names)" from="points" to="points2" />
      <remap if="$(arg image_pipeline_names)" from="depth/image" to="depth_registered/image_rect" />
    </node>
  </group>
</launch>

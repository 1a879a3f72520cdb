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

  <!-- The node's parameters (config/listereo.yaml, config/pipeline.yaml; README's parameter table). -->
  <!-- Network -->
  <arg name="device" default="" doc="cpu, cuda or auto" />
  <arg name="precision" default="" doc="auto, float32 or bfloat16" />
  <arg name="threads" default="" doc="LibTorch intra-op threads; 0 = all cores" />
  <!-- Inputs and sync (approximate_sync, queue_size, max_interval and the rest down to mask_above_scan_margin
       are pipeline.yaml's keys, which listereo_train and listereo_eval read too) -->
  <arg name="lidar_input" default="" doc="cloud (velodyne_points), or sparse_depth (a 32FC1 image on sparse_depth_in)" />
  <arg name="image_transport" default="" doc="raw, compressed, ... for the image inputs" />
  <arg name="approximate_sync" default="" doc="false = ExactTime, for bags whose topics share one stamp per frame (kitti_to_bag, listereo_sim): ApproximateTime holds a bag's last frame back" />
  <arg name="queue_size" default="" doc="messages kept per input while waiting for a match" />
  <arg name="max_interval" default="" doc="[s] largest stamp spread within one synced set (ApproximateTime)" />
  <!-- LiDAR to sparse depth in the left camera -->
  <arg name="min_range" default="" doc="[m] LiDAR returns closer than this are dropped" />
  <arg name="max_range" default="" doc="[m] LiDAR returns farther than this are dropped" />
  <arg name="min_depth" default="" doc="[m] returns with a camera depth below this are behind the camera" />
  <arg name="tf_timeout" default="" doc="[s] to wait for the LiDAR to left optical transform" />
  <arg name="static_extrinsic" default="" doc="look the transform up once (a rigid mount)" />
  <!-- Outputs -->
  <arg name="lidar_anchoring" default="" doc="correct the network's depth towards the LiDAR returns" />
  <arg name="mask_above_scan" default="" doc="true: NaN depth, disparity and points above the LiDAR's top ring" />
  <arg name="mask_above_scan_margin" default="" doc="[px] rows kept above the highest return" />
  <arg name="mask_above_scan_min_confidence" default="" doc="with a validity head: NaN above the top ring where the confidence is below this; 0 = off" />
  <arg name="mask_saturated" default="" doc="true: NaN (not d_max) where the network's depth saturates" />
  <arg name="min_confidence" default="" doc="NaN depth, disparity and points where the confidence is below this; 0 = off" />
  <arg name="points_decimation" default="" doc="every n-th pixel in each direction goes into points" />
  <arg name="points_max_range" default="" doc="[m] deeper pixels become NaN points" />
  <!-- Diagnostics (/diagnostics, over a window of wall time) -->
  <arg name="diagnostic_window" default="" doc="[s]" />
  <arg name="diagnostic_min_rate" default="" doc="[Hz] output rate below: WARN" />
  <arg name="diagnostic_max_rate" default="" doc="[Hz] output rate above: WARN" />
  <arg name="diagnostic_warn_drop_ratio" default="" doc="drop ratio at or above: WARN" />
  <arg name="diagnostic_error_drop_ratio" default="" doc="drop ratio at or above: ERROR" />
  <arg name="diagnostic_warn_latency" default="" doc="[s] mean latency at or above: WARN" />
  <arg name="diagnostic_error_latency" default="" doc="[s] mean latency at or above: ERROR" />
  <!-- Online adaptation (README, 'Adapting to your vehicle') -->
  <arg name="online_adaptation" default="" doc="true: fine-tune the network on the incoming frames" />
  <arg name="adaptation_period" default="" doc="a step on every n-th synced frame" />
  <arg name="adaptation_threads" default="" doc="LibTorch threads of the adapter thread" />
  <arg name="adaptation_save_period" default="" doc="[s] between saves of the adapted weights (and one at shutdown)" />
  <arg name="adaptation_output" default="" doc="file for the adapted weights (never the model file)" />

  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="dense_depth" output="screen"
          args="$(eval ('standalone listereo/DenseDepthNodelet' if manager == '' else 'load listereo/DenseDepthNodelet ' + manager))">
      <rosparam file="$(arg pipeline)" command="load" />
      <rosparam file="$(arg params)" command="load" />
      <param name="model" value="$(arg model)" />
      <param if="$(eval device != '')" name="device" type="str" value="$(arg device)" />
      <param if="$(eval precision != '')" name="precision" type="str" value="$(arg precision)" />
      <param if="$(eval threads != '')" name="threads" type="int" value="$(arg threads)" />
      <param if="$(eval lidar_input != '')" name="lidar_input" type="str" value="$(arg lidar_input)" />
      <param if="$(eval image_transport != '')" name="image_transport" type="str" value="$(arg image_transport)" />
      <param if="$(eval approximate_sync != '')" name="approximate_sync" type="bool" value="$(arg approximate_sync)" />
      <param if="$(eval queue_size != '')" name="queue_size" type="int" value="$(arg queue_size)" />
      <param if="$(eval max_interval != '')" name="max_interval" type="double" value="$(arg max_interval)" />
      <param if="$(eval min_range != '')" name="min_range" type="double" value="$(arg min_range)" />
      <param if="$(eval max_range != '')" name="max_range" type="double" value="$(arg max_range)" />
      <param if="$(eval min_depth != '')" name="min_depth" type="double" value="$(arg min_depth)" />
      <param if="$(eval tf_timeout != '')" name="tf_timeout" type="double" value="$(arg tf_timeout)" />
      <param if="$(eval static_extrinsic != '')" name="static_extrinsic" type="bool" value="$(arg static_extrinsic)" />
      <param if="$(eval lidar_anchoring != '')" name="lidar_anchoring" type="bool" value="$(arg lidar_anchoring)" />
      <param if="$(eval mask_above_scan != '')" name="mask_above_scan" type="bool" value="$(arg mask_above_scan)" />
      <param if="$(eval mask_above_scan_margin != '')" name="mask_above_scan_margin" type="int" value="$(arg mask_above_scan_margin)" />
      <param if="$(eval mask_above_scan_min_confidence != '')" name="mask_above_scan_min_confidence" type="double" value="$(arg mask_above_scan_min_confidence)" />
      <param if="$(eval mask_saturated != '')" name="mask_saturated" type="bool" value="$(arg mask_saturated)" />
      <param if="$(eval min_confidence != '')" name="min_confidence" type="double" value="$(arg min_confidence)" />
      <param if="$(eval points_decimation != '')" name="points_decimation" type="int" value="$(arg points_decimation)" />
      <param if="$(eval points_max_range != '')" name="points_max_range" type="double" value="$(arg points_max_range)" />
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

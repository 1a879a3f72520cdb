<launch>
  <!-- LiStereo on a vehicle, everything in one nodelet manager: a Velodyne (velodyne_driver +
       velodyne_pointcloud), a stereo camera (uvc_camera's stereo node), stereo_image_proc's
       rectification (image_proc debayer + rectify per camera), the LiStereo nodelet and optionally
       rviz. Frames follow REP 105: base_link -> velodyne, base_link -> the left camera's optical
       frame, from the *_pose arguments ("x y z yaw pitch roll" [m, rad], or "x y z qx qy qz qw").
       The drivers are not dependencies of this package, and Debian 12 packages neither velodyne nor
       uvc_camera: build them in your workspace (or use ros-noetic-velodyne, ros-noetic-uvc-camera), or
       driver:=false (both off; camera_driver / velodyne_driver for one) with your own drivers or a bag
       publishing /velodyne_points (PointCloud2) and stereo/{left,right}/image_raw + camera_info
       (README, "A whole vehicle"). On Debian the transforms need tf2-tools and the rectification
       libimage-proc-dev (its nodelets' plugin description); package.xml declares both. -->
  <arg name="manager" default="vehicle_manager" />
  <arg name="profile" default="accurate" doc="accurate or fast: see listereo.launch" />
  <arg name="model" default="$(eval find('listereo') + {'accurate': '/models/listereo_lite.pt', 'fast': '/models/listereo_fast.pt'}[profile])"
      doc="see listereo.launch" />
  <arg name="params" default="$(find listereo)/config/listereo.yaml" />
  <arg name="device" default="" doc="cpu, cuda or auto; empty: the params file's (auto)" />
  <arg name="rviz" default="false" />
  <arg name="image_pipeline_names" default="false" doc="also see listereo.launch" />
  <!-- The node's parameters, as in listereo.launch (see its docs): empty keeps the params file's value.
       The include passes every argument on (pass_all_args), so each reaches the node. -->
  <arg name="pipeline" default="$(find listereo)/config/pipeline.yaml" doc="see listereo.launch" />

  <!-- parameter arguments: begin (rendered from src/nodelets/node_schema.cpp by listereo_params, docs/development.md) -->
  <arg name="precision" default="" />
  <arg name="threads" default="" />
  <arg name="lidar_input" default="" />
  <arg name="image_transport" default="" />
  <arg name="tf_timeout" default="" />
  <arg name="static_extrinsic" default="" />
  <arg name="min_range" default="" />
  <arg name="max_range" default="" />
  <arg name="min_depth" default="" />
  <arg name="approximate_sync" default="" />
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

  <!-- Velodyne -->
  <arg name="velodyne_model" default="64E" doc="velodyne_driver's model: 64E, 64E_S3, 32E, VLP16, ..." />
  <arg name="driver" default="true" doc="false: start neither driver (yours, or a bag, publish their topics)" />
  <arg name="velodyne_driver" default="$(arg driver)" doc="velodyne_driver + velodyne_pointcloud, publishing /velodyne_points" />
  <arg name="velodyne_calibration" default="" doc="velodyne_pointcloud's calibration YAML (needed with velodyne_driver), e.g.
       the 64e_utexas.yaml (HDL-64E) or VLP16db.yaml in velodyne_pointcloud/params" />
  <arg name="velodyne_ip" default="" doc="empty: the first device that sends" />
  <arg name="velodyne_port" default="2368" />
  <arg name="velodyne_rpm" default="600.0" />
  <arg name="velodyne_frame" default="velodyne" />
  <arg name="velodyne_pose" default="0 0 1.73 0 0 0" doc="base_link -> velodyne: x y z yaw pitch roll" />

  <!-- Stereo camera -->
  <arg name="camera_driver" default="$(arg driver)" doc="uvc_camera's stereo node; false: your driver publishes stereo/*" />
  <arg name="left_device" default="/dev/video0" />
  <arg name="right_device" default="/dev/video1" />
  <arg name="width" default="1280" />
  <arg name="height" default="720" />
  <arg name="fps" default="10" />
  <arg name="left_info_url" default="" doc="camera_info_manager URL of the left calibration, e.g. file:///path/left.yaml" />
  <arg name="right_info_url" default="" />
  <arg name="camera_frame" default="stereo_left_optical" />
  <arg name="camera_pose" default="0.27 0.06 1.65 -1.5708 0 -1.5708" doc="base_link -> left optical frame (z forward, x right)" />

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" />

  <node pkg="tf2_ros" type="static_transform_publisher" name="base_to_velodyne"
        args="$(arg velodyne_pose) base_link $(arg velodyne_frame)" />
  <node pkg="tf2_ros" type="static_transform_publisher" name="base_to_camera"
        args="$(arg camera_pose) base_link $(arg camera_frame)" />

  <node if="$(arg velodyne_driver)" pkg="nodelet" type="nodelet" name="velodyne_driver" args="load velodyne_driver/DriverNodelet $(arg manager)">
    <param name="model" value="$(arg velodyne_model)" />
    <param name="device_ip" value="$(arg velodyne_ip)" />
    <param name="port" value="$(arg velodyne_port)" />
    <param name="rpm" value="$(arg velodyne_rpm)" />
    <param name="frame_id" value="$(arg velodyne_frame)" />
  </node>
  <node if="$(arg velodyne_driver)" pkg="nodelet" type="nodelet" name="velodyne_transform" args="load velodyne_pointcloud/TransformNodelet $(arg manager)">
    <param name="model" value="$(arg velodyne_model)" />
    <param name="calibration" value="$(arg velodyne_calibration)" />
    <param name="min_range" value="0.9" />
    <param name="max_range" value="130.0" />
    <param name="organize_cloud" value="false" />
    <param name="target_frame" value="$(arg velodyne_frame)" />
    <param name="fixed_frame" value="" />
  </node>

  <group ns="stereo">
    <node if="$(arg camera_driver)" pkg="uvc_camera" type="uvc_stereo_node" name="camera">
      <param name="left/device" value="$(arg left_device)" />
      <param name="right/device" value="$(arg right_device)" />
      <param name="width" value="$(arg width)" />
      <param name="height" value="$(arg height)" />
      <param name="fps" value="$(arg fps)" />
      <param name="frame_id" value="$(arg camera_frame)" />
      <param name="left/camera_info_url" value="$(arg left_info_url)" />
      <param name="right/camera_info_url" value="$(arg right_info_url)" />
    </node>
    <!-- stereo_image_proc's rectification, per camera: image_raw -> image_color -> image_rect_color -->
    <node pkg="nodelet" type="nodelet" name="left_debayer" args="load image_proc/debayer /$(arg manager)">
      <remap from="image_raw" to="left/image_raw" />
      <remap from="image_mono" to="left/image_mono" />
      <remap from="image_color" to="left/image_color" />
    </node>
    <node pkg="nodelet" type="nodelet" name="left_rectify_color" args="load image_proc/rectify /$(arg manager)">
      <remap from="image_mono" to="left/image_color" />
      <remap from="camera_info" to="left/camera_info" />
      <remap from="image_rect" to="left/image_rect_color" />
    </node>
    <node pkg="nodelet" type="nodelet" name="right_debayer" args="load image_proc/debayer /$(arg manager)">
      <remap from="image_raw" to="right/image_raw" />
      <remap from="image_mono" to="right/image_mono" />
      <remap from="image_color" to="right/image_color" />
    </node>
    <node pkg="nodelet" type="nodelet" name="right_rectify_color" args="load image_proc/rectify /$(arg manager)">
      <remap from="image_mono" to="right/image_color" />
      <remap from="camera_info" to="right/camera_info" />
      <remap from="image_rect" to="right/image_rect_color" />
    </node>
  </group>

  <include file="$(find listereo)/launch/listereo.launch" pass_all_args="true">
    <arg name="manager" value="/$(arg manager)" />
    <arg name="model" value="$(arg model)" />
    <arg name="params" value="$(arg params)" />
    <arg name="device" value="$(arg device)" />
    <arg name="left" value="/stereo/left" />
    <arg name="right" value="/stereo/right" />
    <arg name="velodyne_points" value="/velodyne_points" />
    <arg name="image_pipeline_names" value="$(arg image_pipeline_names)" />
  </include>

  <include if="$(arg rviz)" file="$(find listereo)/launch/rviz.launch">
    <arg name="fixed_frame" value="base_link" />
    <arg name="left_image" value="/stereo/left/image_rect_color" />
    <arg name="velodyne_points" value="/velodyne_points" />
  </include>
</launch>

<launch>
  <!-- LiStereo dense depth on a vehicle. Inputs (remap them to your drivers):
         left/image_rect_color, left/camera_info, right/image_rect_color, right/camera_info, velodyne_points
       Outputs in the node's namespace (ns): depth/image (+camera_info), disparity, points,
         confidence/image, sparse_depth/image, stats, and /diagnostics. -->
  <arg name="ns" default="listereo" />
  <arg name="model" default="$(find listereo)/models/listereo_lite.pt" doc="LiStereo checkpoint" />
  <arg name="params" default="$(find listereo)/config/listereo.yaml" doc="node parameters (README table)" />
  <arg name="pipeline" default="$(find listereo)/config/pipeline.yaml"
       doc="projection, sync, anchoring, mask: the settings listereo_train and listereo_eval read too" />
  <arg name="device" default="auto" doc="cpu, cuda or auto" />
  <!-- Online adaptation (README, 'Adapting to your vehicle'); each argument left empty keeps the params file's value. -->
  <arg name="online_adaptation" default="" doc="true: fine-tune the network on the incoming frames" />
  <arg name="adaptation_period" default="" doc="a step on every n-th synced frame" />
  <arg name="adaptation_threads" default="" doc="LibTorch threads of the adapter thread" />
  <arg name="adaptation_save_period" default="" doc="[s] between saves of the adapted weights (and one at shutdown)" />
  <arg name="adaptation_output" default="" doc="file for the adapted weights (never the model file); empty = the params file's" />
  <arg name="manager" default="" doc="nodelet manager to load into; empty: a standalone nodelet process" />
  <arg name="left" default="/stereo/left" doc="namespace of the left rectified image and camera_info" />
  <arg name="right" default="/stereo/right" />
  <arg name="left_image" default="$(arg left)/image_rect_color" />
  <arg name="right_image" default="$(arg right)/image_rect_color" />
  <arg name="left_info" default="$(arg left)/camera_info" />
  <arg name="right_info" default="$(arg right)/camera_info" />
  <arg name="velodyne_points" default="/velodyne_points" />
  <arg name="lidar_input" default="cloud" doc="cloud, or sparse_depth (a 32FC1 image on sparse_depth_in)" />
  <arg name="sparse_depth_in" default="sparse_depth_in" />
  <arg name="image_transport" default="raw" doc="raw, compressed, ... for the image inputs" />
  <arg name="approximate_sync" default="" doc="true/false overrides the params file; false = ExactTime, for bags whose
       topics share one stamp per frame (kitti_to_bag, listereo_sim): ApproximateTime holds a bag's last frame back" />

  <arg name="image_pipeline_names" default="false" doc="true: publish points as points2 (stereo_image_proc's
       name) and depth/image as depth_registered/image_rect (+ depth_registered/camera_info, depth_image_proc's)" />

  <group ns="$(arg ns)">
    <node pkg="nodelet" type="nodelet" name="dense_depth" output="screen"
          args="$(eval ('standalone listereo/DenseDepthNodelet' if manager == '' else 'load listereo/DenseDepthNodelet ' + manager))">
      <rosparam file="$(arg pipeline)" command="load" />
      <rosparam file="$(arg params)" command="load" />
      <param name="model" value="$(arg model)" />
      <param name="device" value="$(arg device)" />
      <param if="$(eval online_adaptation != '')" name="online_adaptation" value="$(arg online_adaptation)" />
      <param if="$(eval adaptation_period != '')" name="adaptation_period" value="$(arg adaptation_period)" />
      <param if="$(eval adaptation_threads != '')" name="adaptation_threads" value="$(arg adaptation_threads)" />
      <param if="$(eval adaptation_save_period != '')" name="adaptation_save_period" value="$(arg adaptation_save_period)" />
      <param if="$(eval adaptation_output != '')" name="adaptation_output" value="$(arg adaptation_output)" />
      <param name="lidar_input" value="$(arg lidar_input)" />
      <param name="image_transport" value="$(arg image_transport)" />
      <param if="$(eval approximate_sync != '')" name="approximate_sync" value="$(arg approximate_sync)" />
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

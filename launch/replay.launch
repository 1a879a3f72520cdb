<launch>
  <!-- Replays a bag through the LiStereo nodelet, optionally with rviz. Works on every bag the
       package's tools write (kitti_to_bag, listereo_sim: kitti2bag's names), one frame or many:
       the player starts once the nodelet listens (the model loads first), ExactTime releases each
       frame's set as soon as it is complete (the last one included), and the launch ends when
       listereo_replay_monitor has seen the outputs of the bag's last frame (the player is held
       until then); with rviz:=true it stays up until rviz is closed. kitti2bag's own newer layout
       (/kitti/camera_color/left/image_rect_color, ...): layout:=camera_color; any other names: the
       *_topic arguments. -->
  <arg name="bag" doc="the bag to play" />
  <arg name="rate" default="1.0" doc="rosbag play rate" />
  <arg name="profile" default="accurate" doc="accurate or fast: see listereo.launch" />
  <arg name="model" default="$(eval find('listereo') + {'accurate': '/models/listereo_lite.pt', 'fast': '/models/listereo_fast.pt'}[profile])"
      doc="see listereo.launch" />
  <arg name="params" default="$(find listereo)/config/listereo.yaml" />
  <arg name="device" default="" doc="cpu, cuda or auto; empty: the params file's (auto)" />
  <arg name="rviz" default="false" />
  <arg name="rviz_view" default="chase" doc="rviz's camera: chase (behind and above) or side (from the right, level with the lens)" />
  <arg name="lidar_input" default="cloud" doc="cloud, or sparse_depth for bags with projected depth only" />
  <arg name="loop" default="false" doc="play forever (no monitor: the launch runs until Ctrl-C)" />
  <arg name="approximate_sync" default="false" doc="false: ExactTime, for bags whose topics share one stamp per
       frame (this package's); true for bags whose camera and LiDAR stamps differ (kitti2bag's own): a bag's last
       set then waits for a later message and is lost" />
  <arg name="monitor" default="$(eval str(loop).lower() not in ('true', '1') and str(rviz).lower() not in ('true', '1'))"
       doc="end the launch once the last frame's outputs are out; off by default with loop or rviz (with rviz the launch
       stays up until rviz is closed)" />
  <arg name="player_required" default="false" doc="end the launch when the player ends (the monitor does it better)" />
  <arg name="layout" default="kitti_to_bag" doc="kitti_to_bag (this package's tools, kitti2bag's first names) or camera_color (newer kitti2bag)" />
  <arg name="left_image_topic" default="$(eval '/kitti/camera_color/left/image_rect_color' if layout == 'camera_color' else '/kitti/camera_color_left/image_raw')" />
  <arg name="left_info_topic" default="$(eval '/kitti/camera_color/left/camera_info' if layout == 'camera_color' else '/kitti/camera_color_left/camera_info')" />
  <arg name="right_image_topic" default="$(eval '/kitti/camera_color/right/image_rect_color' if layout == 'camera_color' else '/kitti/camera_color_right/image_raw')" />
  <arg name="right_info_topic" default="$(eval '/kitti/camera_color/right/camera_info' if layout == 'camera_color' else '/kitti/camera_color_right/camera_info')" />
  <arg name="velodyne_topic" default="/kitti/velo/pointcloud" />
  <arg name="sparse_depth_topic" default="/kitti/camera_color_left/depth_sparse" />
  <arg name="extra_topics" default="" doc="more bag topics to play (e.g. a ground-truth depth for evaluate.launch)" />
  <arg name="play_args" default="" doc="more rosbag play options" />
  <arg name="fixed_frame" default="velo_link" doc="rviz's fixed frame (base_link in bags written since REP 105 frames)" />
  <!-- The node's parameters, as in listereo.launch (see its docs): empty keeps the params file's value.
       The include passes every argument on (pass_all_args), so each reaches the node. -->
  <arg name="pipeline" default="$(find listereo)/config/pipeline.yaml" doc="see listereo.launch" />
  <arg name="image_pipeline_names" default="false" doc="see listereo.launch" />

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

  <!-- Only the topics the node reads: waiting for subscribers on every bag topic would wait forever. -->
  <arg name="lidar_topic" value="$(eval velodyne_topic if lidar_input == 'cloud' else sparse_depth_topic)" />
  <arg name="topics" value="/tf_static $(arg left_image_topic) $(arg left_info_topic) $(arg right_image_topic) $(arg right_info_topic) $(arg lidar_topic) $(arg extra_topics)" />
  <arg name="loop_flag" value="$(eval '--loop' if str(loop).lower() in ('true', '1') else '--keep-alive')" />

  <param name="use_sim_time" value="true" />
  <node pkg="rosbag" type="play" name="player" output="screen" required="$(arg player_required)"
        args="--clock --rate $(arg rate) $(arg loop_flag) --wait-for-subscribers $(arg play_args) --bags=$(arg bag) --topics $(arg topics)" />

  <include file="$(find listereo)/launch/listereo.launch" pass_all_args="true">
    <arg name="model" value="$(arg model)" />
    <arg name="params" value="$(arg params)" />
    <arg name="device" value="$(arg device)" />
    <arg name="lidar_input" value="$(arg lidar_input)" />
    <arg name="approximate_sync" value="$(arg approximate_sync)" />
    <arg name="left_image" value="$(arg left_image_topic)" />
    <arg name="right_image" value="$(arg right_image_topic)" />
    <arg name="left_info" value="$(arg left_info_topic)" />
    <arg name="right_info" value="$(arg right_info_topic)" />
    <arg name="velodyne_points" value="$(arg velodyne_topic)" />
    <arg name="sparse_depth_in" value="$(arg sparse_depth_topic)" />
  </include>

  <node if="$(arg monitor)" pkg="listereo" type="listereo_replay_monitor" name="replay_monitor" output="screen" required="true">
    <param name="bag" value="$(arg bag)" />
    <param name="left_topic" value="$(arg left_image_topic)" />
    <remap from="stats" to="/listereo/stats" />
  </node>

  <include if="$(arg rviz)" file="$(find listereo)/launch/rviz.launch">
    <arg name="fixed_frame" value="$(arg fixed_frame)" />
    <arg name="left_image" value="$(arg left_image_topic)" />
    <arg name="velodyne_points" value="$(arg velodyne_topic)" />
    <arg name="view" value="$(arg rviz_view)" />
    <arg name="required" value="$(eval str(monitor).lower() not in ('true', '1'))" />  <!-- closing rviz ends the replay -->
  </include>
</launch>

<launch>
  <!-- Replays a bag with kitti2bag's topic and frame names (kitti_to_bag, listereo_sim, or
       kitti2bag itself) through the LiStereo nodelet, optionally with rviz. -->
  <arg name="bag" doc="the bag to play" />
  <arg name="rate" default="1.0" doc="rosbag play rate" />
  <arg name="model" default="$(find listereo)/models/listereo_lite.pt" />
  <arg name="params" default="$(find listereo)/config/listereo.yaml" />
  <arg name="device" default="auto" />
  <arg name="rviz" default="false" />
  <arg name="lidar_input" default="cloud" doc="cloud, or sparse_depth for bags with projected depth only" />
  <arg name="loop" default="false" />
  <arg name="approximate_sync" default="" doc="false: ExactTime (see listereo.launch); empty: the params file's" />
  <arg name="player_required" default="true" doc="end the launch when the bag ends" />
  <arg name="play_args" default=""
       doc="more rosbag play options, last: e.g. '--wait-for-subscribers --topics /a /b' plays once the node listens" />

  <param name="use_sim_time" value="true" />
  <node if="$(arg loop)" pkg="rosbag" type="play" name="player" output="screen" required="$(arg player_required)"
        args="--clock --rate $(arg rate) --loop --bags=$(arg bag) $(arg play_args)" />
  <node unless="$(arg loop)" pkg="rosbag" type="play" name="player" output="screen" required="$(arg player_required)"
        args="--clock --rate $(arg rate) --bags=$(arg bag) $(arg play_args)" />

  <include file="$(find listereo)/launch/listereo.launch">
    <arg name="model" value="$(arg model)" />
    <arg name="params" value="$(arg params)" />
    <arg name="device" value="$(arg device)" />
    <arg name="lidar_input" value="$(arg lidar_input)" />
    <arg name="approximate_sync" value="$(arg approximate_sync)" />
    <arg name="left_image" value="/kitti/camera_color_left/image_raw" />
    <arg name="right_image" value="/kitti/camera_color_right/image_raw" />
    <arg name="left_info" value="/kitti/camera_color_left/camera_info" />
    <arg name="right_info" value="/kitti/camera_color_right/camera_info" />
    <arg name="velodyne_points" value="/kitti/velo/pointcloud" />
    <arg name="sparse_depth_in" value="/kitti/camera_color_left/depth_sparse" />
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find listereo)/config/listereo.rviz" />
</launch>

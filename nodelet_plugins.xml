<!-- Nodelets of the listereo package (exported in package.xml). -->
<library path="lib/liblistereo_nodelets">
  <class name="listereo/DenseDepthNodelet" type="listereo::DenseDepthNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Syncs left/right rectified images and camera_info with a Velodyne cloud, projects the cloud into the
      left camera, runs the LiStereo network and publishes dense depth, disparity, confidence and an XYZRGB cloud.
    </description>
  </class>
</library>

<launch>
  <!-- Projects one KITTI object-format frame (default: the bundled real frame) into a sparse
       depth map and writes it with colour views; the README's `make demo` runs the same tool. -->
  <arg name="frame" default="$(find listereo)/test/data/kitti_object" />
  <arg name="out" default="$(env PWD)/out/demo" />
  <arg name="config" default="$(find listereo)/config/listereo.yaml" />
  <node pkg="listereo" type="listereo_project" name="listereo_project" output="screen" required="true"
        args="--frame $(arg frame) --out $(arg out) --config $(arg config)" />
</launch>

<launch>
  <!-- Offline training from bags with listereo_train (see docs/training.md). The tool
       reads the bags itself with the rosbag API: no bag is played and no topic is subscribed, so
       this launch needs no sensors. Ctrl-C writes a checkpoint; resume:=true continues the run in
       output_dir exactly. Any other key of config/train.yaml: args:="epochs=3 batch_size=4". -->
  <arg name="bags" doc="training bags, space-separated" />
  <arg name="val_bags" default="" doc="held-out bags for the per-epoch validation, comma-separated" />
  <arg name="config" default="$(find listereo)/config/train.yaml" />
  <arg name="model_config" default="$(find listereo)/config/model_lite.yaml" doc="model_paper.yaml: the paper's network" />
  <arg name="output_dir" default="$(env PWD)/train_out" />
  <arg name="gt_topic" default="" doc="ground-truth depth topic: set it to train supervised" />
  <arg name="resume" default="false" doc="continue from output_dir/checkpoint.pt" />
  <arg name="args" default="" doc="further KEY=VALUE settings" />

  <node unless="$(arg resume)" pkg="listereo" type="listereo_train" name="listereo_train" output="screen"
        required="true"
        args="--config $(arg config) model_config=$(arg model_config) val_bags=$(arg val_bags)
              gt_topic=$(arg gt_topic) output_dir=$(arg output_dir) $(arg args) $(arg bags)" />
  <node if="$(arg resume)" pkg="listereo" type="listereo_train" name="listereo_train" output="screen"
        required="true" args="--resume $(arg output_dir)/checkpoint.pt $(arg args)" />
</launch>

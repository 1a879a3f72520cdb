// listereo_node: runs listereo/DenseDepthNodelet in its own process (`rosrun listereo listereo_node`),
// for users who do not run a nodelet manager. Parameters and remappings are the nodelet's.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "listereo");
  nodelet::Loader loader;
  nodelet::M_string remappings(ros::names::getRemappings());
  nodelet::V_string my_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "listereo/DenseDepthNodelet", remappings, my_argv)) {
    ROS_FATAL("could not load listereo/DenseDepthNodelet (see the messages above)");
    return 1;
  }
  ros::spin();
  return 0;
}

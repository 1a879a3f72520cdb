// listereo_node: runs listereo/DenseDepthNodelet in its own process (`rosrun listereo listereo_node`),
// for users who do not run a nodelet manager. Parameters and remappings are the nodelet's.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include "listereo/util/command_line.h"
#include "listereo/util/write_signals.h"

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  listereo::util::CommandLine cl("listereo_node", "[_model:=FILE] [_PARAMETER:=VALUE]... [TOPIC:=REMAPPED]...",
                                 "Runs listereo/DenseDepthNodelet in its own process, for users who do not run a nodelet manager.\n"
                                 "Its parameters and topics are the nodelet's: README.md, \"Running the node\", and\n"
                                 "cfg/ListereoNode.cfg (the ones dynamic_reconfigure changes while it runs).");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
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

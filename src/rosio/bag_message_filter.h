#pragma once
// A message_filters source fed from a bag instead of a subscription, so that the bag reader
// drives the same Synchronizer as the nodelet (the rosbag cookbook's "BagSubscriber").

#include <boost/shared_ptr.hpp>
#include <message_filters/simple_filter.h>
#include <ros/message_event.h>

namespace listereo::rosio {

template <class M>
class BagMessageFilter : public message_filters::SimpleFilter<M> {
 public:
  /// Passes one message on; `receipt_time` is its bag time (an event built without it would
  /// call ros::Time::now(), which needs a running ROS time).
  void add(const boost::shared_ptr<const M>& msg, const ros::Time& receipt_time) {
    this->signalMessage(ros::MessageEvent<const M>(msg, boost::shared_ptr<ros::M_string>(), receipt_time));
  }
};

}  // namespace listereo::rosio

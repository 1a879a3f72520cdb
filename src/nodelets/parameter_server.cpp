#include "parameter_server.h"

#include <boost/any.hpp>
#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace listereo::nodelets {

ParamValues privateParameters(const ros::NodeHandle& pnh) {
  ParamValues out;
  std::vector<std::string> names;
  if (!ros::param::getParamNames(names)) return out;
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    XmlRpc::XmlRpcValue v;
    if (!ros::param::get(full, v)) continue;
    ParamValue p;
    switch (v.getType()) {
      case XmlRpc::XmlRpcValue::TypeBoolean: p = ParamValue::of(static_cast<bool>(v)); break;
      case XmlRpc::XmlRpcValue::TypeInt: p = ParamValue::of(static_cast<int>(v)); break;
      case XmlRpc::XmlRpcValue::TypeDouble: p = ParamValue::of(static_cast<double>(v)); break;
      case XmlRpc::XmlRpcValue::TypeString: p = ParamValue::of(static_cast<std::string>(v)); break;
      case XmlRpc::XmlRpcValue::TypeArray: p.s = "a list"; break;
      default: p.s = "a value of another type"; break;
    }
    out[full.substr(prefix.size())] = p;
  }
  return out;
}

ParamValues paramValuesOf(const ListereoNodeConfig& config) {
  ParamValues out;
  for (const auto& d : ListereoNodeConfig::__getParamDescriptions__()) {
    boost::any v;
    d->getValue(config, v);
    if (d->type == "bool") out[d->name] = ParamValue::of(boost::any_cast<bool>(v));
    else if (d->type == "int") out[d->name] = ParamValue::of(boost::any_cast<int>(v));
    else if (d->type == "double") out[d->name] = ParamValue::of(boost::any_cast<double>(v));
    else out[d->name] = ParamValue::of(boost::any_cast<std::string>(v));
  }
  return out;
}

}  // namespace listereo::nodelets

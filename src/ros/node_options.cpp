#include "node_options.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <ros/console.h>

#include "robot_geometry.h"

namespace yamabico_leg {
namespace {

// The tread and wheel radius not set as parameters, from the wheel joints of robot_description.
bool loadGeometryFromUrdf(const ros::NodeHandle& nh, bool has_tread, bool has_radius,
                          NodeOptions* o, std::string* error) {
  std::string xml;
  if (!nh.getParam("robot_description", xml)) {
    std::string found;
    if (nh.searchParam("robot_description", found)) nh.getParam(found, xml);
  }
  WheelGeometry geometry;
  std::string urdf_error;
  if (!wheelGeometryFromUrdf(xml, o->left_wheel_joint, o->right_wheel_joint, &geometry,
                             &urdf_error)) {
    *error = std::string(has_tread    ? "~wheel_radius"
                         : has_radius ? "~tread"
                                      : "~tread and ~wheel_radius") +
             " not set, and the geometry cannot be read from robot_description: " + urdf_error;
    return false;
  }
  if (!has_tread) o->leg.tread = geometry.tread;
  if (!has_radius) o->leg.wheel_radius = geometry.wheel_radius;
  if (std::abs(geometry.left_radius - geometry.right_radius) > 1e-12) {
    ROS_WARN("robot_description: the wheels have different radii (%g, %g); using their mean",
             geometry.left_radius, geometry.right_radius);
  }
  ROS_INFO(
      "Geometry from robot_description: tread %.6g m (between '%s' and '%s'), wheel "
      "radius %.6g m",
      o->leg.tread, o->left_wheel_joint.c_str(), o->right_wheel_joint.c_str(), o->leg.wheel_radius);
  return true;
}

}  // namespace

bool loadNodeOptions(const ros::NodeHandle& nh, const ros::NodeHandle& p, NodeOptions* options,
                     std::string* error) {
  NodeOptions o;
  const bool has_tread = p.hasParam("tread");
  const bool has_radius = p.hasParam("wheel_radius");
  p.param("tread", o.leg.tread, o.leg.tread);
  p.param("wheel_radius", o.leg.wheel_radius, o.leg.wheel_radius);
  p.param("left_wheel_joint", o.left_wheel_joint, o.left_wheel_joint);
  p.param("right_wheel_joint", o.right_wheel_joint, o.right_wheel_joint);
  p.param("max_wheel_speed", o.leg.max_wheel_speed, o.leg.max_wheel_speed);
  p.param("acceleration", o.leg.acceleration, o.leg.acceleration);
  std::string transient = core::transientModeName(o.leg.transient);
  p.param("transient", transient, transient);
  const auto mode = core::transientModeFromName(transient);
  if (!mode) {
    *error = "~transient must be 'synchronized' or 'independent', got '" + transient + "'";
    return false;
  }
  o.leg.transient = *mode;
  p.param("control_rate", o.leg.control_rate, o.leg.control_rate);
  int fifo_capacity = static_cast<int>(o.leg.fifo_capacity);
  p.param("fifo_capacity", fifo_capacity, fifo_capacity);
  if (fifo_capacity < 1) {
    *error = "~fifo_capacity must be >= 1, got " + std::to_string(fifo_capacity);
    return false;
  }
  o.leg.fifo_capacity = static_cast<std::size_t>(fifo_capacity);
  p.param("odom_rate", o.odom_rate, o.odom_rate);
  p.param("status_rate", o.status_rate, o.status_rate);
  p.param("odom_frame", o.odom_frame, o.odom_frame);
  p.param("base_frame", o.base_frame, o.base_frame);
  p.param("publish_tf", o.publish_tf, o.publish_tf);
  p.param("driver", o.driver, o.driver);
  p.param("path_rate", o.path_rate, o.path_rate);
  p.param("path_max_poses", o.path_max_poses, o.path_max_poses);
  p.param("prediction_horizon", o.prediction_horizon, o.prediction_horizon);
  p.param("prediction_step", o.prediction_step, o.prediction_step);
  p.param("prediction_min_interval", o.prediction_min_interval, o.prediction_min_interval);
  p.param("drive_clock", o.drive_clock, o.drive_clock);
  p.param("realtime_factor", o.realtime_factor, o.realtime_factor);
  p.param("request_timeout", o.request_timeout, o.request_timeout);
  for (auto [name, diagonal] : {std::make_pair("pose_covariance_diagonal", &o.pose_covariance),
                                std::make_pair("twist_covariance_diagonal", &o.twist_covariance)}) {
    std::vector<double> values;
    if (!p.getParam(name, values)) continue;
    if (values.size() != 6) {
      *error = std::string("~") + name + " must have 6 values (x y z roll pitch yaw), got " +
               std::to_string(values.size());
      return false;
    }
    std::copy(values.begin(), values.end(), diagonal->begin());
  }

  for (auto [name, value] :
       {std::make_pair("odom_rate", o.odom_rate), std::make_pair("status_rate", o.status_rate),
        std::make_pair("path_rate", o.path_rate),
        std::make_pair("realtime_factor", o.realtime_factor),
        std::make_pair("request_timeout", o.request_timeout),
        std::make_pair("prediction_step", o.prediction_step)}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      *error = std::string("~") + name + " must be > 0, got " + std::to_string(value);
      return false;
    }
  }
  if (o.odom_frame.empty() || o.base_frame.empty() || o.odom_frame == o.base_frame) {
    *error = "~odom_frame and ~base_frame must be two different non-empty frame names";
    return false;
  }

  if ((!has_tread || !has_radius) && !loadGeometryFromUrdf(nh, has_tread, has_radius, &o, error)) {
    return false;
  }
  const std::string problem = o.leg.validate();
  if (!problem.empty()) {
    *error = problem;
    return false;
  }
  *options = std::move(o);
  return true;
}

}  // namespace yamabico_leg

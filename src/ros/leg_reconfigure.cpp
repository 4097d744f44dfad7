#include "leg_reconfigure.h"

#include <ros/console.h>

#include "yamabico_leg/params/parameter_schema.h"
#include "yamabico_leg/params/parameter_values.h"

namespace yamabico_leg {
namespace {

// "" or the schema's message for `name` holding `value`, as the loaders give it.
std::string check(const char* name, const params::ParameterValue& value) {
  const params::ParameterSpec* spec = params::findParameter(name);
  if (spec == nullptr) return std::string("~") + name + " is not in the parameter schema";
  const std::string problem = params::checkParameter(*spec, value);
  return problem.empty() ? problem : "~" + problem;
}

// What differs between two configurations, for the INFO line: "acceleration 0.5 -> 0.25".
std::string changes(const LegConfig& from, const LegConfig& to) {
  std::string out;
  auto add = [&out](const char* name, const params::ParameterValue& a,
                    const params::ParameterValue& b) {
    if (a == b) return;
    if (!out.empty()) out += ", ";
    out += std::string(name) + " " + params::formatParameterValue(a) + " -> " +
           params::formatParameterValue(b);
  };
  add("max_wheel_speed", from.max_wheel_speed, to.max_wheel_speed);
  add("acceleration", from.acceleration, to.acceleration);
  add("transient", from.transient, to.transient);
  add("stop_deceleration", from.stop_deceleration, to.stop_deceleration);
  add("cmd_vel_timeout", from.cmd_vel_timeout, to.cmd_vel_timeout);
  add("cmd_vel_preempts", from.cmd_vel_preempts, to.cmd_vel_preempts);
  add("brain_timeout", from.brain_timeout, to.brain_timeout);
  add("status_rate", from.status_rate, to.status_rate);
  add("odom_rate", from.odom_rate, to.odom_rate);
  add("publish_tf", from.publish_tf, to.publish_tf);
  return out;
}

}  // namespace

std::string checkLegConfig(const LegConfig& c) {
  for (const std::string& problem : {
           check("max_wheel_speed", c.max_wheel_speed),
           check("acceleration", c.acceleration),
           check("transient", c.transient),
           check("stop_deceleration", c.stop_deceleration),
           check("cmd_vel_timeout", c.cmd_vel_timeout),
           check("cmd_vel_preempts", c.cmd_vel_preempts),
           check("brain_timeout", c.brain_timeout),
           check("status_rate", c.status_rate),
           check("odom_rate", c.odom_rate),
           check("publish_tf", c.publish_tf),
       }) {
    if (!problem.empty()) return problem;
  }
  return "";
}

LegConfig legConfigFrom(const NodeOptions& o) {
  LegConfig c = LegConfig::__getDefault__();
  c.max_wheel_speed = o.leg.max_wheel_speed;
  c.acceleration = o.leg.acceleration;
  c.transient = core::transientModeName(o.leg.transient);
  c.stop_deceleration = o.leg.stop_deceleration;
  c.cmd_vel_timeout = o.leg.cmd_vel_timeout;
  c.cmd_vel_preempts = o.leg.cmd_vel_preempts;
  c.brain_timeout = o.leg.brain_timeout;
  c.status_rate = o.status_rate;
  c.odom_rate = o.odom_rate;
  c.publish_tf = o.publish_tf;
  return c;
}

core::LegParameters legParametersFrom(const core::LegParameters& base, const LegConfig& c) {
  core::LegParameters p = base;
  p.max_wheel_speed = c.max_wheel_speed;
  p.acceleration = c.acceleration;
  p.transient = core::transientModeFromName(c.transient).value_or(base.transient);
  p.stop_deceleration = c.stop_deceleration;
  p.cmd_vel_timeout = c.cmd_vel_timeout;
  p.cmd_vel_preempts = c.cmd_vel_preempts;
  p.brain_timeout = c.brain_timeout;
  return p;
}

LegReconfigure::LegReconfigure(const ros::NodeHandle& private_nh, const NodeOptions& options,
                               ControlLoop* control_loop, TickPublishers* publishers)
    : private_nh_(private_nh),
      base_(options.leg),
      control_loop_(control_loop),
      publishers_(publishers),
      applied_(legConfigFrom(options)) {}

void LegReconfigure::start() {
  server_ = std::make_unique<dynamic_reconfigure::Server<LegConfig>>(mutex_, private_nh_);
  server_->setCallback([this](LegConfig& config, uint32_t level) { onConfig(config, level); });
}

void LegReconfigure::onConfig(LegConfig& config, uint32_t /*level*/) {
  boost::recursive_mutex::scoped_lock lock(mutex_);
  if (!started_) {
    // The server's first values come from the parameter server, which the node read at start:
    // the settings in force, as the node holds them.
    started_ = true;
    config = applied_;
    return;
  }
  std::string error = checkLegConfig(config);
  if (error.empty()) {
    const core::LegParameters next = legParametersFrom(base_, config);
    core::ExecuteResult result;
    const double status_rate = config.status_rate;
    const double odom_rate = config.odom_rate;
    std::string call_error;
    if (!control_loop_->call(
            [&](ControlLoop::OnLoop& loop) {
              result = loop.reconfigure(next, status_rate, odom_rate);
            },
            &call_error)) {
      error = call_error;
    } else if (!result.success) {
      error = result.message;
    }
  }
  if (!error.empty()) {
    ROS_ERROR("leg_node: dynamic_reconfigure refused: %s; the settings in force are kept",
              error.c_str());
    config = applied_;
    return;
  }
  publishers_->setPublishTf(config.publish_tf);
  const std::string changed = changes(applied_, config);
  if (!changed.empty()) {
    ROS_INFO("leg_node: dynamic_reconfigure: %s%s", changed.c_str(),
             config.stop_deceleration < config.acceleration
                 ? " (stop_deceleration below acceleration: stops decelerate at acceleration)"
                 : "");
  }
  applied_ = config;
}

}  // namespace yamabico_leg

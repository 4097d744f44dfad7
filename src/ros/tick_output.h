// TickOutput: what one tick of the control loop (or one request run between ticks) hands to the
// publish thread, and PublishRates, the gating that decides which ticks carry the status, the
// odometry and the path (README, "Time, threads and faults": status, odom and the path go out on
// the same ticks when their rates allow, so the publish thread wakes up seldom).
//
// Classes: TickOutput (a value: built on the control thread, moved through the HandoffQueue,
// consumed by LegPublishers on the publish thread), RateGate and PublishRates (control thread).
#pragma once

#include <optional>
#include <vector>

#include "handoff_queue.h"
#include "time_origin.h"
#include "yamabico_leg/core/leg_engine.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/core/reply.h"
#include "yamabico_leg/core/wheel_interface.h"

namespace yamabico_leg {

// The leg variables at an engine instant.
struct LegSample {
  core::LegVariables status;
  double time = 0.0;  // engine seconds
};

// The predicted path of the queue, computed at engine time `time` (empty: nothing queued).
struct PredictedPath {
  std::vector<core::PathSample> samples;
  double time = 0.0;
};

// Published in this order (a new time origin first, as it stamps the rest; then a driven clock's
// /clock, so that the stamps after it are not in the future).
struct TickOutput {
  std::optional<TimeOrigin> origin;          // ROS time jumped back: the origin from now on
  std::optional<double> clock;               // engine time: /clock (driven clock)
  std::vector<core::Reply> replies;          // leg/reply
  std::optional<LegSample> status;           // leg/status
  std::vector<core::PathSample> travelled;   // the travelled path (leg/path), with the odometry
  std::optional<LegSample> odometry;         // odom and the odom -> base transform
  std::optional<core::WheelReading> joints;  // joint_states, with the odometry
  std::optional<PredictedPath> prediction;   // a new predicted path, for leg/markers
  std::optional<double> path_time;           // engine time: publish leg/path and leg/markers

  bool empty() const {
    return !origin && !clock && replies.empty() && !status && travelled.empty() && !odometry &&
           !joints && !prediction && !path_time;
  }
};

using TickOutputQueue = HandoffQueue<TickOutput>;

// A topic published at `rate` Hz from a loop of period T: the tick at t publishes when
// t + T/2 >= the next instant, which then advances by 1/rate (jumping ahead after a gap). Rates
// above the control rate publish on every tick.
class RateGate {
 public:
  explicit RateGate(double rate) : interval_(1.0 / rate) {}

  bool due(double t, double period) {
    if (t + 0.5 * period < next_) return false;
    next_ += interval_;
    if (next_ <= t) next_ = t + interval_;
    return true;
  }

 private:
  double interval_;
  double next_ = 0.0;
};

struct PublishRates {
  PublishRates(double status_rate, double odom_rate, double path_rate)
      : status(status_rate), odometry(odom_rate), path(path_rate) {}
  RateGate status;
  RateGate odometry;  // also the travelled path's samples and joint_states
  RateGate path;      // leg/path and leg/markers
};

}  // namespace yamabico_leg

// A simulated differential-drive base behind the WheelDriver interface (SPEC 6), like
// ros_control's diffbot. Ideal by default: each wheel follows the commanded profile exactly and
// the encoders are exact. The options model a real base.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "yamabico_leg/core/path_integration.h"
#include "yamabico_leg/core/wheel_driver.h"

namespace yamabico_leg {
namespace core {

struct SimulatorOptions {
  double motor_time_constant = 0.0;   // s, first-order lag of each wheel's velocity; 0: none
  int encoder_ticks_per_rev = 0;      // angle resolution of the encoders; 0: exact
  double left_radius_error = 0.0;     // relative: true radius = wheel_radius * (1 + error)
  double right_radius_error = 0.0;
  double slip_noise = 0.0;            // std. dev. of the relative slip of each wheel per read
  uint32_t seed = 1;                  // for slip_noise

  std::string validate() const;  // empty when valid
};

class KinematicSimulator : public WheelDriver {
 public:
  // `tread` and `wheel_radius` are the nominal geometry the leg believes in.
  KinematicSimulator(double tread, double wheel_radius, const SimulatorOptions& options = {});

  bool read(double time, WheelReading* reading, std::string* error) override;
  bool write(const WheelCommand& command, std::string* error) override;

  // Ground truth, from the true wheel motion (never from the encoders).
  const PathState& truePose() const { return true_pose_; }
  double time() const { return time_; }
  // True joint angles and velocities (before encoder quantisation).
  double leftAngle() const { return left_angle_; }
  double rightAngle() const { return right_angle_; }
  double leftVelocity() const { return left_velocity_; }
  double rightVelocity() const { return right_velocity_; }

  // Places the simulated robot (time and pose) without moving the wheels.
  void setTime(double time) { time_ = time; }
  void setTruePose(const PathState& pose) { true_pose_ = pose; }
  // Makes the next read fail with `error` (fault injection for tests); empty: no fault.
  void injectReadFault(const std::string& error) { read_fault_ = error; }

 private:
  void advanceTo(double time);

  double tread_;
  double wheel_radius_;
  SimulatorOptions options_;
  std::mt19937 rng_;
  std::string read_fault_;

  double time_ = 0.0;
  double left_angle_ = 0.0;
  double right_angle_ = 0.0;
  double left_velocity_ = 0.0;   // rad/s
  double right_velocity_ = 0.0;
  PathState true_pose_;
  WheelCommand command_;
};

}  // namespace core
}  // namespace yamabico_leg

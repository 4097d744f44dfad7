// Unit tests of leg_config: YAML loading, NAME=VALUE overrides and their error messages.
#include <gtest/gtest.h>

#include <string>

#include "yamabico_leg/tools/leg_config.h"

namespace yamabico_leg {
namespace tools {
namespace {

using core::TransientMode;

// Loads `yaml` over the defaults; returns the error ("" on success).
std::string load(const std::string& yaml, LegConfig* config) {
  std::string error;
  if (loadConfigText(yaml, "config/x.yaml", config, &error)) return "";
  EXPECT_FALSE(error.empty());
  return error;
}

std::string override(const std::string& assignment, LegConfig* config) {
  std::string error;
  if (applyOverride(assignment, config, &error)) return "";
  EXPECT_FALSE(error.empty());
  return error;
}

TEST(LegConfig, DefaultYamlMatchesTheBuiltInDefaults) {
  LegConfig config;
  // Disturb every value first, so that the file must set each of them back.
  config.leg.tread = 1;
  config.leg.wheel_radius = 1;
  config.leg.max_wheel_speed = 9;
  config.leg.acceleration = 9;
  config.leg.transient = TransientMode::kIndependent;
  config.leg.control_rate = 7;
  config.leg.fifo_capacity = 3;
  config.simulator.motor_time_constant = 1;
  config.simulator.encoder_ticks_per_rev = 5;
  config.simulator.left_radius_error = 0.5;
  config.simulator.right_radius_error = 0.5;
  config.simulator.slip_noise = 0.5;
  config.simulator.seed = 99;
  std::string error;
  ASSERT_TRUE(
      loadConfigFile(std::string(PACKAGE_SOURCE_DIR) + "/config/default.yaml", &config, &error))
      << error;
  // The values written in config/default.yaml and the brief (SPEC 5 parameters).
  EXPECT_EQ(config.leg.tread, 0.36);
  EXPECT_EQ(config.leg.wheel_radius, 0.05);
  EXPECT_EQ(config.leg.max_wheel_speed, 1.0);
  EXPECT_EQ(config.leg.acceleration, 0.5);
  EXPECT_EQ(config.leg.transient, TransientMode::kSynchronized);
  EXPECT_EQ(config.leg.control_rate, 100.0);
  EXPECT_EQ(config.leg.fifo_capacity, 1024u);
  EXPECT_EQ(config.simulator.motor_time_constant, 0.0);
  EXPECT_EQ(config.simulator.encoder_ticks_per_rev, 0);
  EXPECT_EQ(config.simulator.left_radius_error, 0.0);
  EXPECT_EQ(config.simulator.right_radius_error, 0.0);
  EXPECT_EQ(config.simulator.slip_noise, 0.0);
  EXPECT_EQ(config.simulator.seed, 1u);

  // And they are the core's own defaults.
  const core::LegParameters defaults;
  EXPECT_EQ(config.leg.tread, defaults.tread);
  EXPECT_EQ(config.leg.wheel_radius, defaults.wheel_radius);
  EXPECT_EQ(config.leg.max_wheel_speed, defaults.max_wheel_speed);
  EXPECT_EQ(config.leg.acceleration, defaults.acceleration);
  EXPECT_EQ(config.leg.transient, defaults.transient);
  EXPECT_EQ(config.leg.control_rate, defaults.control_rate);
  EXPECT_EQ(config.leg.fifo_capacity, defaults.fifo_capacity);
  EXPECT_EQ(validateConfig(config), "");
}

TEST(LegConfig, ReadsValuesAndKeepsTheOthers) {
  LegConfig config;
  ASSERT_EQ(load("acceleration: 1.25\ntransient: independent\nfifo_capacity: 8\n"
                 "simulator:\n  slip_noise: 0.02\n  seed: 7\n  encoder_ticks_per_rev: 4096\n",
                 &config),
            "");
  EXPECT_EQ(config.leg.acceleration, 1.25);
  EXPECT_EQ(config.leg.transient, TransientMode::kIndependent);
  EXPECT_EQ(config.leg.fifo_capacity, 8u);
  EXPECT_EQ(config.simulator.slip_noise, 0.02);
  EXPECT_EQ(config.simulator.seed, 7u);
  EXPECT_EQ(config.simulator.encoder_ticks_per_rev, 4096);
  EXPECT_EQ(config.leg.tread, 0.36);  // untouched
  EXPECT_EQ(config.leg.control_rate, 100.0);
}

TEST(LegConfig, EmptyFileChangesNothing) {
  LegConfig config;
  EXPECT_EQ(load("", &config), "");
  EXPECT_EQ(load("# only a comment\n", &config), "");
  EXPECT_EQ(config.leg.tread, 0.36);
}

TEST(LegConfig, RosOnlyKeysAreKnownAndIgnored) {
  LegConfig config;
  EXPECT_EQ(load("odom_rate: 30\nstatus_rate: 10\nodom_frame: map\nbase_frame: base\n"
                 "publish_tf: false\nleft_wheel_joint: l\nright_wheel_joint: r\n"
                 "driver: my/Driver\n",
                 &config),
            "");
  EXPECT_EQ(
      load("pose_covariance_diagonal: [0.01, 0.01, 1e6, 1e6, 1e6, 0.05]\n"
           "drive_clock: true\nrealtime_factor: 10\npath_max_poses: 5000\n"
           "simulator:\n  fault_after: 3.5\njoint_topic_driver:\n  joint_states_timeout: 0.5\n",
           &config),
      "");
  EXPECT_EQ(
      load("twist_covariance_diagonal: 3\n", &config),
      "config/x.yaml: twist_covariance_diagonal: expected a list of numbers, got '3' (line 1)");
  EXPECT_EQ(load("publish_tf: 3\n", &config),
            "config/x.yaml: publish_tf: expected a boolean (true or false), got '3' (line 1)");
  EXPECT_EQ(load("odom_rate: often\n", &config),
            "config/x.yaml: odom_rate: expected a number, got 'often' (line 1)");
}

TEST(LegConfig, BadValueNamesTheKeyAndTheValue) {
  LegConfig config;
  EXPECT_EQ(load("tread: 0.36\nacceleration: fast\n", &config),
            "config/x.yaml: acceleration: expected a number, got 'fast' (line 2)");
  EXPECT_EQ(load("tread: -1\n", &config), "config/x.yaml: tread: must be > 0, got -1 (line 1)");
  EXPECT_EQ(load("control_rate: 0\n", &config),
            "config/x.yaml: control_rate: must be > 0, got 0 (line 1)");
  EXPECT_EQ(load("fifo_capacity: 10.5\n", &config),
            "config/x.yaml: fifo_capacity: expected an integer, got '10.5' (line 1)");
  EXPECT_EQ(load("fifo_capacity: 0\n", &config),
            "config/x.yaml: fifo_capacity: must be >= 1, got 0 (line 1)");
  EXPECT_EQ(load("transient: sometimes\n", &config),
            "config/x.yaml: transient: expected 'synchronized' or 'independent', got "
            "'sometimes' (line 1)");
  EXPECT_EQ(load("tread: \"0.36\"\n", &config),
            "config/x.yaml: tread: expected a number, got the quoted string '0.36' (line 1)");
  EXPECT_EQ(load("tread:\n", &config),
            "config/x.yaml: tread: expected a number, got nothing (line 1)");
  EXPECT_EQ(load("tread: [1, 2]\n", &config),
            "config/x.yaml: tread: expected a number, got a sequence (line 1)");
  EXPECT_EQ(load("tread: .inf\n", &config),
            "config/x.yaml: tread: expected a number, got '.inf' (line 1)");
  EXPECT_EQ(load("simulator:\n  motor_time_constant: -0.1\n", &config),
            "config/x.yaml: simulator.motor_time_constant: must be >= 0, got -0.1 (line 2)");
  EXPECT_EQ(load("simulator:\n  seed: -1\n", &config),
            "config/x.yaml: simulator.seed: must be in [0, 4294967295], got -1 (line 2)");
  EXPECT_EQ(load("simulator: 3\n", &config),
            "config/x.yaml: simulator: expected a map of the simulator's options, got '3' "
            "(line 1)");
}

TEST(LegConfig, UnknownKeysAreRejectedWithASuggestion) {
  LegConfig config;
  EXPECT_EQ(load("tread: 0.36\nacceleraton: 1\n", &config),
            "config/x.yaml: unknown key 'acceleraton' (line 2); did you mean 'acceleration'?");
  // A simulator option outside its map.
  EXPECT_EQ(load("slip_noise: 0.1\n", &config),
            "config/x.yaml: unknown key 'slip_noise' (line 1); did you mean "
            "'simulator.slip_noise'?");
  const std::string far = load("simulator:\n  colour: blue\n", &config);
  EXPECT_EQ(
      far.rfind("config/x.yaml: unknown key 'simulator.colour' (line 2); known keys: tread", 0), 0u)
      << far;
}

TEST(LegConfig, SyntaxErrorsAndFiles) {
  LegConfig config;
  const std::string syntax = load("tread: [1,\n", &config);
  EXPECT_NE(syntax.find("config/x.yaml:"), std::string::npos) << syntax;
  EXPECT_NE(syntax.find("YAML syntax error"), std::string::npos) << syntax;
  EXPECT_EQ(load("- 1\n- 2\n", &config),
            "config/x.yaml: expected a map of NAME: VALUE at the top level, got a sequence");
  std::string error;
  EXPECT_FALSE(loadConfigFile("/nonexistent/leg.yaml", &config, &error));
  EXPECT_EQ(error, "/nonexistent/leg.yaml: cannot open: No such file or directory");
}

TEST(LegConfig, Overrides) {
  LegConfig config;
  EXPECT_EQ(override("acceleration=1", &config), "");
  EXPECT_EQ(config.leg.acceleration, 1.0);
  EXPECT_EQ(override("transient=independent", &config), "");
  EXPECT_EQ(config.leg.transient, TransientMode::kIndependent);
  EXPECT_EQ(override("simulator.seed=9", &config), "");
  EXPECT_EQ(config.simulator.seed, 9u);
  EXPECT_EQ(override("simulator/slip_noise=0.25", &config), "");  // the ROS parameter path
  EXPECT_EQ(config.simulator.slip_noise, 0.25);
  EXPECT_EQ(override("odom_frame=map", &config), "");  // ROS-only: accepted, ignored

  EXPECT_EQ(override("acceleration=fast", &config),
            "--set acceleration: expected a number, got 'fast'");
  EXPECT_EQ(config.leg.acceleration, 1.0);  // unchanged
  EXPECT_EQ(override("acceleration=", &config),
            "--set acceleration: expected a number, got nothing");
  EXPECT_EQ(override("tread=-2", &config), "--set tread: must be > 0, got -2");
  EXPECT_EQ(override("acceleratio=1", &config),
            "--set: unknown key 'acceleratio'; did you mean 'acceleration'?");
  EXPECT_EQ(override("acceleration", &config), "--set acceleration: expected NAME=VALUE");
  EXPECT_EQ(override("=1", &config), "--set =1: expected NAME=VALUE");
}

TEST(LegConfig, KeyTableListsEveryKeyOnce) {
  const auto& keys = configKeys();
  ASSERT_FALSE(keys.empty());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    for (std::size_t j = i + 1; j < keys.size(); ++j) EXPECT_NE(keys[i].name, keys[j].name);
  }
  int ros_only = 0;
  for (const ConfigKey& key : keys) ros_only += key.ros_only ? 1 : 0;
  EXPECT_GE(ros_only, 8);
}

}  // namespace
}  // namespace tools
}  // namespace yamabico_leg

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

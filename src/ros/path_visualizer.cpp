#include "path_visualizer.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <nav_msgs/Path.h>

#include "message_conversions.h"

namespace yamabico_leg {
namespace {

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

// z only orders the layers in a top-down view: transient over steady over the arrows.
geometry_msgs::Point point(const core::PathSample& sample, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = sample.x;
  p.y = sample.y;
  p.z = z;
  return p;
}

}  // namespace

TravelledPath::TravelledPath(int max_poses)
    : max_poses_(static_cast<std::size_t>(std::max(max_poses, 2))) {}

void TravelledPath::add(const std::vector<core::PathSample>& samples) {
  for (const core::PathSample& sample : samples) {
    if (!samples_.empty()) {
      const core::PathSample& last = samples_.back();
      const bool keep = sample.command_start || sample.transient != last.transient ||
                        std::hypot(sample.x - last.x, sample.y - last.y) > 0.005 ||
                        std::abs(sample.theta - last.theta) > 0.02;
      if (!keep) continue;
    }
    samples_.push_back(sample);
  }
  while (samples_.size() > max_poses_) samples_.pop_front();
}

PathVisualizer::PathVisualizer(ros::NodeHandle& nh, const std::string& frame, int max_poses)
    : frame_(frame),
      travelled_(max_poses),
      path_publisher_(nh.advertise<nav_msgs::Path>("leg/path", 1, true)),
      marker_publisher_(nh.advertise<visualization_msgs::MarkerArray>(
          "leg/markers", 10,
          [this](const ros::SingleSubscriberPublisher&) { ++marker_subscribers_; },
          [this](const ros::SingleSubscriberPublisher&) { --marker_subscribers_; },
          ros::VoidConstPtr(), true)) {}

void PathVisualizer::setPrediction(std::vector<core::PathSample> prediction,
                                   const ros::Time& stamp) {
  predicted_ = std::move(prediction);
  // Latched: a later subscriber gets the next path_rate publication.
  if (marker_publisher_.getNumSubscribers() > 0) {
    marker_publisher_.publish(buildMarkers(travelled_.samples(), predicted_, frame_, stamp));
  }
}

void PathVisualizer::publish(const ros::Time& stamp) {
  if (path_publisher_.getNumSubscribers() > 0) {
    nav_msgs::Path path;
    path.header.stamp = stamp;
    path.header.frame_id = frame_;
    path.poses.reserve(travelled_.samples().size());
    for (const core::PathSample& sample : travelled_.samples()) {
      path.poses.push_back(toPoseStamped(sample, origin_.stamp(sample.time), frame_));
    }
    path_publisher_.publish(path);
  }
  if (marker_publisher_.getNumSubscribers() > 0) {
    marker_publisher_.publish(buildMarkers(travelled_.samples(), predicted_, frame_, stamp));
  }
}

visualization_msgs::MarkerArray PathVisualizer::buildMarkers(
    const std::deque<core::PathSample>& travelled, const std::vector<core::PathSample>& predicted,
    const std::string& frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);

  auto base = [&](const std::string& ns, int id, int type) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    return m;
  };
  auto arrow = [&](const std::string& ns, int id, const core::PathSample& s,
                   const std_msgs::ColorRGBA& c) {
    visualization_msgs::Marker m = base(ns, id, visualization_msgs::Marker::ARROW);
    m.pose = toPoseStamped(s, stamp, frame).pose;
    m.scale.x = 0.2;   // length
    m.scale.y = 0.07;  // width: wider than the path line, so it shows beside it
    m.scale.z = 0.07;
    m.color = c;
    return m;
  };

  visualization_msgs::Marker steady =
      base("travelled_steady", 0, visualization_msgs::Marker::LINE_LIST);
  visualization_msgs::Marker transient =
      base("travelled_transient", 0, visualization_msgs::Marker::LINE_LIST);
  steady.scale.x = transient.scale.x = 0.03;
  steady.color = color(0.15f, 0.45f, 1.0f);
  transient.color = color(1.0f, 0.45f, 0.0f);
  int arrows = 0;
  for (std::size_t i = 0; i < travelled.size(); ++i) {
    const core::PathSample& s = travelled[i];
    if (s.command_start) {
      array.markers.push_back(arrow("command_starts", arrows++, s, color(0.2f, 0.9f, 0.2f)));
    }
    if (i + 1 < travelled.size()) {
      visualization_msgs::Marker& line = s.transient ? transient : steady;
      const double z = s.transient ? 0.05 : 0.045;  // above the arrows (head radius 0.035)
      line.points.push_back(point(s, z));
      line.points.push_back(point(travelled[i + 1], z));
    }
  }
  if (!steady.points.empty()) array.markers.push_back(steady);
  if (!transient.points.empty()) array.markers.push_back(transient);

  if (predicted.size() >= 2) {
    visualization_msgs::Marker line = base("predicted", 0, visualization_msgs::Marker::LINE_STRIP);
    line.scale.x = 0.015;
    line.color = color(0.8f, 0.2f, 0.85f, 0.8f);
    for (const core::PathSample& s : predicted) line.points.push_back(point(s, 0.04));
    array.markers.push_back(line);
    int predicted_arrows = 0;
    for (const core::PathSample& s : predicted) {
      if (s.command_start) {
        array.markers.push_back(
            arrow("predicted_starts", predicted_arrows++, s, color(0.8f, 0.2f, 0.85f, 0.6f)));
      }
    }
  }
  return array;
}

}  // namespace yamabico_leg

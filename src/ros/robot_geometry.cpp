#include "robot_geometry.h"

#include <cmath>
#include <sstream>

#include <urdf/model.h>

namespace yamabico_leg {
namespace {

// Position of a joint's origin in the root link's frame.
urdf::Vector3 jointOriginInRoot(const urdf::Model& model, const urdf::Joint& joint) {
  urdf::Vector3 position = joint.parent_to_joint_origin_transform.position;
  std::string link_name = joint.parent_link_name;
  for (int guard = 0; guard < 1000; ++guard) {
    urdf::LinkConstSharedPtr link = model.getLink(link_name);
    if (!link || !link->parent_joint) break;
    const urdf::Pose& pose = link->parent_joint->parent_to_joint_origin_transform;
    position = pose.rotation * position + pose.position;
    link_name = link->parent_joint->parent_link_name;
  }
  return position;
}

std::string jointList(const urdf::Model& model) {
  std::ostringstream out;
  bool first = true;
  for (const auto& entry : model.joints_) {
    out << (first ? "" : ", ") << entry.first;
    first = false;
  }
  return first ? std::string("no joints") : out.str();
}

const char* geometryName(int type) {
  switch (type) {
    case urdf::Geometry::SPHERE:
      return "sphere";
    case urdf::Geometry::BOX:
      return "box";
    case urdf::Geometry::CYLINDER:
      return "cylinder";
    case urdf::Geometry::MESH:
      return "mesh";
    default:
      return "unknown shape";
  }
}

bool wheelRadius(const urdf::Model& model, const std::string& joint_name, double* radius,
                 std::string* error) {
  urdf::JointConstSharedPtr joint = model.getJoint(joint_name);
  urdf::LinkConstSharedPtr link = model.getLink(joint->child_link_name);
  if (!link) {
    *error = "robot_description: joint '" + joint_name + "' has no child link '" +
             joint->child_link_name + "'";
    return false;
  }
  std::vector<urdf::CollisionSharedPtr> collisions = link->collision_array;
  if (collisions.empty() && link->collision) collisions.push_back(link->collision);
  std::string found;
  for (const auto& collision : collisions) {
    if (!collision || !collision->geometry) continue;
    if (collision->geometry->type == urdf::Geometry::CYLINDER) {
      *radius = static_cast<const urdf::Cylinder&>(*collision->geometry).radius;
      if (!(*radius > 0.0) || !std::isfinite(*radius)) {
        *error = "robot_description: the collision cylinder of wheel link '" + link->name +
                 "' has radius " + std::to_string(*radius) + "; expected > 0";
        return false;
      }
      return true;
    }
    found += found.empty() ? "" : ", ";
    found += geometryName(collision->geometry->type);
  }
  *error = "robot_description: wheel link '" + link->name + "' (child of joint '" + joint_name +
           "') has no collision cylinder to take the wheel radius from (found: " +
           (found.empty() ? std::string("no collision shape") : found) +
           "); add one or set ~wheel_radius";
  return false;
}

}  // namespace

bool wheelGeometryFromUrdf(const std::string& urdf_xml, const std::string& left_joint,
                           const std::string& right_joint, WheelGeometry* geometry,
                           std::string* error) {
  if (urdf_xml.empty()) {
    *error = "robot_description is empty or not set; set ~tread and ~wheel_radius instead";
    return false;
  }
  urdf::Model model;
  if (!model.initString(urdf_xml)) {
    *error = "robot_description is not a valid URDF (urdfdom could not parse it)";
    return false;
  }
  for (const std::string* name : {&left_joint, &right_joint}) {
    urdf::JointConstSharedPtr joint = model.getJoint(*name);
    if (!joint) {
      *error = "robot_description has no joint '" + *name + "' (it has: " + jointList(model) +
               "); set ~left_wheel_joint / ~right_wheel_joint";
      return false;
    }
    if (joint->type != urdf::Joint::CONTINUOUS && joint->type != urdf::Joint::REVOLUTE) {
      *error =
          "robot_description: wheel joint '" + *name + "' is not a continuous (or revolute) joint";
      return false;
    }
  }
  if (left_joint == right_joint) {
    *error = "~left_wheel_joint and ~right_wheel_joint are the same joint '" + left_joint + "'";
    return false;
  }
  const urdf::Vector3 left = jointOriginInRoot(model, *model.getJoint(left_joint));
  const urdf::Vector3 right = jointOriginInRoot(model, *model.getJoint(right_joint));
  const double dx = left.x - right.x, dy = left.y - right.y, dz = left.z - right.z;
  WheelGeometry result;
  result.tread = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (!(result.tread > 0.0)) {
    *error = "robot_description: wheel joints '" + left_joint + "' and '" + right_joint +
             "' have the same origin; the tread would be 0";
    return false;
  }
  if (!wheelRadius(model, left_joint, &result.left_radius, error)) return false;
  if (!wheelRadius(model, right_joint, &result.right_radius, error)) return false;
  result.wheel_radius = 0.5 * (result.left_radius + result.right_radius);
  *geometry = result;
  return true;
}

}  // namespace yamabico_leg

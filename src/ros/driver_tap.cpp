#include "driver_tap.h"

namespace yamabico_leg {

bool DriverTap::read(double time, core::WheelReading* reading, std::string* error) {
  if (!driver_->read(time, reading, error)) {
    fault_ = "read: " + *error;
    return false;
  }
  has_reading_ = true;
  last_reading_ = *reading;
  return true;
}

bool DriverTap::write(const core::WheelCommand& command, std::string* error) {
  if (!driver_->write(command, error)) {
    fault_ = "write: " + *error;
    return false;
  }
  return true;
}

std::optional<std::string> DriverTap::takeFault() {
  std::optional<std::string> fault;
  fault.swap(fault_);
  return fault;
}

}  // namespace yamabico_leg

#include "heap_trim.h"

#include <malloc.h>

#include <chrono>
#include <cmath>

#include <ros/console.h>

namespace yamabico_leg {
namespace {

int64_t toNanoseconds(double seconds) { return std::llround(seconds * 1e9); }

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

HeapTrim& HeapTrim::process() {
  static HeapTrim trim;
  return trim;
}

void HeapTrim::noteOversized(double now) { last_ns_.store(toNanoseconds(now)); }

bool HeapTrim::takeDue(double now) {
  int64_t last = last_ns_.load();
  if (last == kNone || toNanoseconds(now) - last < toNanoseconds(kQuietSeconds)) return false;
  // Another oversized input meanwhile (or another thread took it): not now.
  return last_ns_.compare_exchange_strong(last, kNone);
}

void HeapTrim::noteOversizedNow() { noteOversized(steadyNow()); }

void HeapTrim::trimIfDue() {
  if (!takeDue(steadyNow())) return;
  const bool released = malloc_trim(0) == 1;
  ROS_DEBUG_NAMED("heap_trim", "after oversized inputs: malloc_trim(0) %s",
                  released ? "gave memory back to the system" : "found nothing to give back");
}

}  // namespace yamabico_leg

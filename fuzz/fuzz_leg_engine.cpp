// libFuzzer target: the leg engine on the ideal kinematic simulator, driven by arbitrary bytes
// read as a tick schedule and command texts. Build and run: fuzz/run.
//
// Input layout (each header byte is taken relative to '0', so a printable header such as "4A00"
// reads naturally in a corpus file):
//   byte 0  control rate: 20 + 20 * (b % 50) Hz (20 .. 1000; '4' = 100 Hz)
//   byte 1  gap: 1 + 2 * v * v ticks between the texts, v = b % 64 ('0' = 1, '5' = 51, 'I' = 1251),
//           at most 20000 ticks over all texts
//   byte 2  flags: bit 0 independent transients; bits 1-3 acceleration (0.5 0.2 1 2 0.35 0.8 1.5
//           3 m/s^2); bits 4-5 max_wheel_speed (1 0.5 0.3 2 m/s); bit 6 fifo_capacity 3
//   byte 3  fault: bits 0-1 none / read fault / write fault / abort(), bits 2-7 at which text
//           (before the gap's first tick)
//   rest    texts, separated by '|' (at most 16), executed one per gap
// After the last text: one more gap of ticks, `terminate` + `cancel` until idle, then ticks until
// the robot is at rest (at most 60 s). Every reply, status, write and true wheel speed is checked
// by the invariants of test/core/leg_engine_invariants.h; a violation prints it and abort()s.
// To fuzz past known findings: LEG_FUZZ_SKIP=inv1,inv2 does not check the named invariants;
// LEG_FUZZ_STOP=inv3,... abandons an input (no crash) as soon as one of those is violated (for
// findings that would make the rest of the input slow or meaningless, e.g. a livelock).

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "../test/core/leg_engine_invariants.h"
#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_engine.h"

using namespace yamabico_leg::core;
using namespace yamabico_leg::core::invariants;

namespace {

std::set<std::string> names(const char* variable) {
  std::set<std::string> out;
  if (const char* env = std::getenv(variable)) {
    std::stringstream ss(env);
    for (std::string name; std::getline(ss, name, ',');) {
      if (!name.empty()) out.insert(name);
    }
  }
  return out;
}

const std::set<std::string>& skipped() {
  static const std::set<std::string> all = [] {
    std::set<std::string> out = names("LEG_FUZZ_SKIP");
    for (const std::string& n : names("LEG_FUZZ_STOP")) out.insert(n);
    return out;
  }();
  return all;
}

const std::set<std::string>& stopping() {
  static const std::set<std::string> all = names("LEG_FUZZ_STOP");
  return all;
}

// A known finding (LEG_FUZZ_STOP) was hit: the rest of the input is not worth running.
bool stopped(const Checker& checker) {
  for (const auto& [name, count] : checker.skipped()) {
    if (count != 0 && stopping().count(name)) return true;
  }
  return false;
}

uint8_t rel(uint8_t b) { return static_cast<uint8_t>(b - '0'); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  LegParameters p;
  p.control_rate = 20.0 + 20.0 * (rel(data[0]) % 50);
  const long v = rel(data[1]) % 64;
  const long gap = 1 + 2 * v * v;
  const uint8_t flags = rel(data[2]);
  static const double accelerations[] = {0.5, 0.2, 1.0, 2.0, 0.35, 0.8, 1.5, 3.0};
  static const double speeds[] = {1.0, 0.5, 0.3, 2.0};
  p.transient = (flags & 1) ? TransientMode::kIndependent : TransientMode::kSynchronized;
  p.acceleration = accelerations[(flags >> 1) & 7];
  p.max_wheel_speed = speeds[(flags >> 4) & 3];
  if (flags & 64) p.fifo_capacity = 3;
  const uint8_t fault = rel(data[3]);
  const int fault_kind = fault & 3;
  const std::size_t fault_at = fault >> 2;

  std::vector<std::string> texts;
  std::string current;
  for (std::size_t i = 4; i < size; ++i) {
    if (data[i] == '|') {
      texts.push_back(current);
      current.clear();
      if (texts.size() == 15) {
        current.assign(reinterpret_cast<const char*>(data + i + 1), size - i - 1);
        break;
      }
    } else {
      current.push_back(static_cast<char>(data[i]));
    }
  }
  texts.push_back(current);
  const long gap_ticks = std::min<long>(gap, 20000 / static_cast<long>(texts.size() + 1));

  KinematicSimulator sim(p.tread, p.wheel_radius);
  Checker checker(p);
  checker.skip = skipped();
  checker.check_odometry = true;
  checker.on_violation = [](const std::string& invariant, const std::string& message) {
    std::fprintf(stderr, "leg engine invariant '%s' violated: %s\n", invariant.c_str(),
                 message.c_str());
    std::abort();
  };
  CheckingDriver driver(&sim, &checker);
  LegEngine engine(p, &driver);

  auto execute = [&](const std::string& text) {
    const LegVariables before = engine.status();
    const bool busy = engine.busy();
    const ExecuteResult result = engine.execute(text);
    checker.afterExecute(result, engine.takeReplies(), engine, before, busy, nullptr);
  };
  long k = 0;
  auto tick = [&]() {
    const double t = static_cast<double>(k) / p.control_rate;
    checker.at("tick", k);
    checker.beginTick(t);
    engine.tick(t);
    checker.afterTick(t, engine.takeReplies(), engine, sim);
    ++k;
  };
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (fault_kind != 0 && fault_at == i) {
      if (fault_kind == 1) sim.injectReadFault("encoder timeout");
      if (fault_kind == 2) driver.injectWriteFault("driver offline");
      if (fault_kind == 3) {
        checker.beforeAbort();
        engine.abort("emergency stop");
        checker.afterAbort(engine.takeReplies(), engine);
      }
    }
    checker.at("before tick", k);
    execute(texts[i]);
    for (long j = 0; j < gap_ticks; ++j) {
      tick();
      if (stopped(checker)) return 0;
    }
  }
  for (long j = 0; j < gap_ticks; ++j) {
    tick();
    if (stopped(checker)) return 0;
  }
  for (int round = 0; round < 20 && engine.busy(); ++round) {
    execute("terminate\ncancel");
    tick();
    if (stopped(checker)) return 0;
  }
  const long limit = k + static_cast<long>(60.0 * p.control_rate);
  while (k < limit && !(engine.atRest() && !engine.busy())) {
    tick();
    if (stopped(checker)) return 0;
  }
  checker.at("end, after tick", k - 1);
  checker.finish(engine, sim, !engine.busy() && engine.atRest());
  return 0;
}

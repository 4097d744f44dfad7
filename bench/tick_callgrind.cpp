// Runs N control ticks of a scenario, for `valgrind --tool=callgrind` (bench/callgrind_ticks.sh):
// instructions per tick = (Ir(N2) - Ir(N1)) / (N2 - N1), so start-up and set-up cancel.
//
//   tick_callgrind N [steady|transient|predict] [sim|loopback]
//
// steady:    `set (SSI, 0.1); gostraight in 0.5 until SSO = 1e9 until DDO = 10`, 200 ticks (past
//            the start transient) before the N counted ones.
// transient: alternating `turn with +-0.5 in 0.5 until DDO = +-0.05` (see core_benchmark.cpp),
//            enough of them queued up front for any N up to 1e6.
// predict:   N calls of predictPath(1e4, 0.1) on a queue of 100 motion commands (the
//            BM_Predict100 queue of core_benchmark.cpp): instructions per prediction.
// Each tick is tick(t) + takeReplies() + takePathSamples() at 100 Hz, as in core_benchmark.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "bench_common.h"

using namespace yamabico_leg;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s N [steady|transient] [sim|loopback]\n", argv[0]);
    return 2;
  }
  const long long n = std::atoll(argv[1]);
  const std::string scenario = argc > 2 ? argv[2] : "steady";
  const std::string driver_name = argc > 3 ? argv[3] : "sim";
  const double rate = 100.0;
  core::LegParameters p;
  p.control_rate = rate;
  std::unique_ptr<core::WheelInterface> driver;
  if (driver_name == "sim") {
    driver = std::make_unique<core::KinematicSimulator>(p.tread, p.wheel_radius);
  } else {
    driver = std::make_unique<bench::LoopbackDriver>();
  }
  core::LegEngine engine(p, driver.get());
  long long warmup = 200;
  if (scenario == "predict") {
    const char* kinds[] = {
        "gostraight in 0.5 until SSO = 1",
        "turn with 0.5 in 0.4 until DDO = pi / 2",
        "spin in -0.3 until DDO = -pi / 3",
        "turn with -0.8 in 0.6 until DDO = -1",
        "gostraight in 0.3 until SSO = 0.5 and stop",
    };
    std::string text;
    for (int i = 0; i < 100; ++i) text += std::string(kinds[i % 5]) + "\n";
    engine.execute(text);
    engine.tick(0.0);
    std::size_t samples = 0;
    for (long long i = 0; i < n; ++i) samples += engine.predictPath(1e4, 0.1).size();
    std::printf("%lld predictions, %zu samples\n", n, samples);
    return 0;
  }
  if (scenario == "steady") {
    engine.execute("set (SSI, 0.1); gostraight in 0.5 until SSO = 1e9 until DDO = 10");
  } else {
    // 77 ticks per command: 1000 commands (the FIFO holds 1024) cover 77000 ticks. N beyond
    // that: the tail is idle, which the caller must avoid (N2 <= 70000).
    std::string text;
    for (int i = 0; i < 500; ++i) {
      text += "turn with 0.5 in 0.5 until DDO = 0.05; turn with -0.5 in 0.5 until DDO = -0.05\n";
    }
    const core::ExecuteResult r = engine.execute(text);
    if (!r.success) {
      std::fprintf(stderr, "%s\n", r.message.c_str());
      return 1;
    }
    warmup = 100;
  }
  long long k = 0;
  for (; k < warmup + n; ++k) {
    engine.tick(static_cast<double>(k) / rate);
    engine.takeReplies();
    engine.takePathSamples();
  }
  const core::LegVariables& s = engine.status();
  if (s.command_id == 0) {
    std::fprintf(stderr, "the scenario ran out of commands: N too large\n");
    return 1;
  }
  std::printf("%lld ticks, t = %.2f s, SS = %.6f, command %u\n", n, engine.time(), s.ss,
              s.command_id);
  return 0;
}

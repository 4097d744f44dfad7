// BoardSession (the board link of SerialBoardDriver) on the threads leg_node runs it on, for
// ThreadSanitizer (scripts/tsan builds and runs this file with -fsanitize=thread; it also runs in
// the normal suite), against scripts/board_emulator on its pseudo-terminal:
// - the main thread builds the session (ControlLoop::load: the driver's init) and, after the
//   control thread is joined, shuts it down and reads its diagnostics (ControlLoop::stop);
// - the control thread runs a cycle() every 10 ms through unplugs (faults and reconnection),
//   dropped and corrupted replies, and copies diagnostics() every 5 periods into a HandoffQueue;
// - the publish thread (the queue's consumer) reads those copies, as leg_node's publish thread
//   reads the driver's status in each TickOutput.
// Nothing of a session is shared but through those handoffs (board_session.h: one thread); the
// checks are what the diagnostics promise: every copy once, in order, counters never going back
// and adding up to what the control thread saw.
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "board_emulator_process.h"
#include "handoff_queue.h"
#include "yamabico_leg/boards/board_session.h"
#include "yamabico_leg/boards/odrive_protocol.h"
#include "yamabico_leg/boards/roboclaw_protocol.h"

namespace yamabico_leg {
namespace {

using boards::BoardSession;
using boards::SessionDiagnostics;
using Emulator = test::BoardEmulatorProcess;
using Outcome = BoardSession::Outcome;

constexpr int kUnplugs = 2;  // each 0.5 s after a connect, 0.3 s long

std::unique_ptr<boards::BoardProtocol> makeProtocol(const std::string& name) {
  if (name == "roboclaw") {
    boards::RoboclawSettings s;
    s.counts_per_rev = 2000.0;
    return std::make_unique<boards::RoboclawProtocol>(s);
  }
  return std::make_unique<boards::OdriveProtocol>(boards::OdriveSettings());
}

struct Snapshot {
  int period = 0;
  SessionDiagnostics diagnostics;
};

// The publish thread's checks of the copies it receives (its thread only).
struct PublishSide {
  int next_period = 0;
  int received = 0;
  int bad = 0;
  SessionDiagnostics last;

  void receive(const Snapshot& s) {
    const SessionDiagnostics& d = s.diagnostics;
    if (s.period != next_period) ++bad;
    next_period = s.period + 5;
    ++received;
    if (d.checksum_errors < last.checksum_errors || d.missed_replies < last.missed_replies ||
        d.reconnects < last.reconnects || d.faults < last.faults || d.reconnects > d.faults) {
      ++bad;
    }
    if (d.port.empty() || d.board.empty() || d.message.empty()) ++bad;
    if (d.connected && (d.identity.empty() || !d.last_connect)) ++bad;
    if (d.round_trip_p50 < 0.0 || d.round_trip_p99 < d.round_trip_p50) ++bad;
    std::size_t characters = 0;  // read every value the control thread copied
    for (const auto& [name, value] : d.board_values) characters += name.size() + value.size();
    if (!d.board_values.empty() && characters == 0) ++bad;
    last = d;
  }
};

// The control thread's record of the cycles it ran, and what it tells the main thread.
struct ControlSide {
  int periods = 0;
  int pushed = 0;
  int readings = 0;
  int faults = 0;
  int bad = 0;
  std::atomic<int> connects{0};   // connections made (the first and each reconnection)
  std::atomic<bool> done{false};  // set by the main thread
};

void runControlThread(BoardSession& session, HandoffQueue<Snapshot>& queue, ControlSide* side) {
  auto next = std::chrono::steady_clock::now();
  boards::SerialPort::Clock::time_point last_stamp{};
  bool connected = false;
  for (int period = 0; !side->done.load(); ++period, ++side->periods) {
    // Back and forth every half second, so that the emulated wheels move.
    const double speed = (period / 50) % 2 == 0 ? 4.0 : -4.0;
    const BoardSession::Cycle cycle = session.cycle(speed, speed);
    if (session.connected() && !connected) ++side->connects;
    connected = session.connected();
    if (cycle.outcome == Outcome::kFault) ++side->faults;
    if (cycle.outcome == Outcome::kReading) {
      ++side->readings;
      const boards::SessionReading& r = cycle.reading;
      if (!std::isfinite(r.left_position) || !std::isfinite(r.right_position)) ++side->bad;
      if (r.stamp < last_stamp) ++side->bad;
      last_stamp = r.stamp;
    }
    if (period % 5 == 0) {
      queue.push(Snapshot{period, session.diagnostics()});
      queue.flush();
      ++side->pushed;
    }
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
}

class SessionThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(SessionThreads, ControlThreadCyclesWhileThePublishThreadReadsItsDiagnostics) {
  Emulator emulator({GetParam(), "--counts-per-rev", "2000", "--vanish-for", "0.3", "--drop",
                     "0.03", "--corrupt", "0.04"});
  const std::unique_ptr<boards::BoardProtocol> protocol = makeProtocol(GetParam());
  boards::SessionSettings settings;
  settings.port = emulator.link();
  settings.reconnect_period = 0.2;
  settings.status_period = 0.1;
  settings.max_wheel_speed = 20.0;
  BoardSession session(*protocol, settings);  // the main thread's, until the control thread runs

  PublishSide publish;
  HandoffQueue<Snapshot> queue;
  queue.start([&publish](Snapshot& s) { publish.receive(s); }, "tsan_publish");
  ControlSide control;
  std::thread control_thread([&] { runControlThread(session, queue, &control); });
  // Each unplug half a second into a connection; the run ends half a second after the last
  // reconnection.
  for (int connects = 1; connects <= kUnplugs + 1; ++connects) {
    EXPECT_TRUE(Emulator::waitFor([&] { return control.connects.load() >= connects; }, 5.0))
        << "connection " << connects;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    if (connects <= kUnplugs) emulator.signal(SIGUSR1);  // gone, as a USB board unplugged
  }
  control.done = true;
  control_thread.join();
  queue.stop();
  session.shutdown();  // the main thread's again (ControlLoop::stop)
  const SessionDiagnostics final_diagnostics = session.diagnostics();

  RecordProperty("periods", control.periods);
  RecordProperty("readings", control.readings);
  RecordProperty("faults", control.faults);
  RecordProperty("reconnects", static_cast<int>(final_diagnostics.reconnects));
  RecordProperty("missed_replies", static_cast<int>(final_diagnostics.missed_replies));
  RecordProperty("checksum_errors", static_cast<int>(final_diagnostics.checksum_errors));
  EXPECT_EQ(control.bad, 0);
  EXPECT_EQ(publish.bad, 0);
  EXPECT_EQ(publish.received, control.pushed);  // every copy once, in order
  EXPECT_GT(control.readings, control.periods / 3);
  EXPECT_EQ(final_diagnostics.faults, static_cast<std::uint64_t>(control.faults));
  EXPECT_GE(control.faults, kUnplugs);
  EXPECT_GE(final_diagnostics.reconnects, static_cast<std::uint64_t>(kUnplugs));
  EXPECT_LE(final_diagnostics.reconnects, final_diagnostics.faults);
  // The replies the emulator dropped (3 %) and corrupted (4 %) were counted: about 500 exchanges.
  EXPECT_GT(final_diagnostics.missed_replies, 0u);
  EXPECT_GT(final_diagnostics.checksum_errors, 0u);
  EXPECT_LE(publish.last.missed_replies, final_diagnostics.missed_replies);
  EXPECT_LE(publish.last.checksum_errors, final_diagnostics.checksum_errors);
}

INSTANTIATE_TEST_SUITE_P(Boards, SessionThreads, ::testing::Values("roboclaw", "odrive"));

}  // namespace
}  // namespace yamabico_leg

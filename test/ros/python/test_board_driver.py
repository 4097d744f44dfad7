#!/usr/bin/env python3
"""leg_node with yamabico_leg/RoboClawDriver or yamabico_leg/ODriveDriver on scripts/board_emulator
(doc/real_bases.md "Board emulators"): the test node runs the emulator as its
child, on the port leg_node's driver was given, and checks leg_node against the emulator's truth.

Private parameters: ~board (roboclaw | odrive), ~scenario (one of SCENARIOS), ~emulator_args
(more options of the emulator), ~sequences (space-separated names under config/sequences),
~unplugs (how many times to unplug, 20), ~counts_per_rev (the emulator's encoder).
The .test files under test/ros/launch/board_*.test set them.
"""
import math
import os
import signal
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from std_srvs.srv import Trigger
from yamabico_leg.msg import Reply

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
import board_harness as bh  # noqa: E402

PACKAGE = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..", ".."))
FINAL = (Reply.TERMINATED, Reply.CANCELLED, Reply.ABORTED)
NOT_READY = "wheel driver not ready: "


class BoardDriverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("board_test")
        cls.board = rospy.get_param("~board")
        cls.scenario = rospy.get_param("~scenario")
        cls.node = "/leg_node"
        cls.params = rospy.get_param(cls.node)
        cls.port = cls.params[cls.board]["port"]
        cls.cpr = int(rospy.get_param("~counts_per_rev", 2000))
        cls.gear = float(cls.params[cls.board].get("gear_ratio", 1.0))
        cls.radius, cls.tread = cls.params["wheel_radius"], cls.params["tread"]
        cls.emulator = None
        cls.leg = bh.Leg(cls.node)

    @classmethod
    def tearDownClass(cls):
        if cls.emulator:
            cls.emulator.stop()

    # --- helpers ---------------------------------------------------------------------------

    def start_emulator(self, *extra):
        args = ["--counts-per-rev", self.cpr, "--time-constant", "0.01"]
        if self.board == "odrive":
            args += ["--gear-ratio", self.gear]
        args += rospy.get_param("~emulator_args", "").split() + list(extra)
        type(self).emulator = bh.Emulator(self.board, self.port, *args)
        return self.emulator

    def quantum(self):
        """One encoder count as a wheel angle (rad)."""
        return 2.0 * math.pi / (self.cpr * (self.gear if self.board == "odrive" else 1.0))

    def wait_ready(self, timeout):
        """Polls leg/execute with a harmless command until the driver takes motion; returns the
        UNIX time it was accepted, or None."""
        def accepted():
            response = self.leg.execute("gostraight in 0 until speed = 0")
            return time.time() if response.success else None
        return bh.wait_until(accepted, timeout, step=0.05)

    def run_sequence(self, text, timeout=40.0):
        response = self.leg.execute(text)
        self.assertTrue(response.success, response.message)
        for command_id in response.ids:
            t, reply = self.leg.wait_reply(command_id, FINAL, timeout)
            self.assertIsNotNone(reply, "no final reply to command %d" % command_id)
            self.assertEqual(reply.kind, Reply.TERMINATED,
                             "command %d: kind %d %s" % (command_id, reply.kind, reply.detail))
        return response.ids

    def wait_rest(self):
        self.assertTrue(bh.wait_until(lambda: all(
            abs(v) < 1e-6 for v in (self.emulator.truth()["left_speed"],
                                    self.emulator.truth()["right_speed"])), 5.0),
            "the emulated wheels did not come to rest")
        time.sleep(0.3)

    def check_against_truth(self, label):
        """At rest: leg_node's wheel angles within one encoder count of the truth, its pose within
        what that quantisation allows of the pose the true wheel angles drive the base to."""
        _, left, right = self.leg.wheels()
        truth = self.emulator.truth()
        # One count, and for ODrive the text of its positions: turns printed with six decimals
        # (printf's %f, as the firmware's `f` reply), half a unit off at the reading the angle
        # counts from and at the last.
        q = self.quantum()
        text = 2.0 * math.pi * 1e-6 / self.gear if self.board == "odrive" else 0.0
        for name, node, true in (("left", left, truth["left"]), ("right", right, truth["right"])):
            self.assertLessEqual(abs(node - true), q + text + 1e-9,
                                 "%s: %s wheel %.6f rad, truth %.6f (one count %.6f)" %
                                 (label, name, node, true, q))
        x, y, yaw = self.leg.pose()
        tx, ty, tyaw = bh.integrate_truth(self.emulator.truths(), self.radius, self.tread)
        self.assertLess(math.hypot(x - tx, y - ty), 0.002,
                        "%s: odom (%.4f, %.4f), truth (%.4f, %.4f)" % (label, x, y, tx, ty))
        self.assertLess(abs(math.remainder(yaw - tyaw, 2 * math.pi)), math.radians(0.2),
                        "%s: odom yaw %.4f, truth %.4f" % (label, yaw, tyaw))
        return abs(left - truth["left"]), abs(right - truth["right"])

    def motion(self):
        """A long straight run; returns its id once it STARTED."""
        response = self.leg.execute("gostraight in 0.2 until SSO = 50")
        self.assertTrue(response.success, response.message)
        t, reply = self.leg.wait_reply(response.ids[0], (Reply.STARTED,), 2.0)
        self.assertIsNotNone(reply, "the motion did not start")
        return response.ids[0]

    def stop_motion(self):
        """Whatever runs or waits ended (leg/cancel, leg/terminate) and the base at rest."""
        for name in ("leg/cancel", "leg/terminate"):
            rospy.ServiceProxy(name, Trigger)()
        self.leg.execute("gostraight in 0 until speed = 0")
        self.wait_rest()

    def check_refused(self):
        response = self.leg.execute("gostraight in 0.2 until SSO = 1")
        self.assertFalse(response.success, "motion accepted while the driver is not ready")
        self.assertTrue(response.message.startswith(NOT_READY + self.port + ": "), response.message)
        return response.message

    # --- scenarios -------------------------------------------------------------------------

    def test_scenario(self):
        getattr(self, "scenario_" + self.scenario)()

    def scenario_sequences(self):
        """The paper's sequences, one after another, odometry against the truth after each."""
        self.start_emulator()
        self.assertIsNotNone(self.wait_ready(5.0), "the driver did not connect")
        for name in rospy.get_param("~sequences").split():
            with open(os.path.join(PACKAGE, "config", "sequences", name + ".leg")) as f:
                self.run_sequence(f.read())
            self.wait_rest()
            errors = self.check_against_truth(name)
            rospy.loginfo("%s: wheel angle error against the truth %.2e %.2e rad", name, *errors)

    def scenario_bad_line(self):
        """Lost and corrupt replies (~emulator_args): the motion still ends exactly, the errors are
        counted in diagnostics, the driver stays connected."""
        self.scenario_sequences()
        self.assertFalse(self.leg.replies_of(0, Reply.ABORTED))
        status = self.leg.driver_status(self.port)
        self.assertIsNotNone(status, "no diagnostics name %s" % self.port)
        values = {kv.key.lower(): kv.value for kv in status.values}
        counted = [v for k, v in values.items() if ("crc" in k or "missed" in k or "checksum" in k)]
        self.assertTrue(counted and any(float(v) > 0 for v in counted if _number(v)),
                        "no error counted in %s" % values)
        rospy.loginfo("bad line: diagnostics count %s",
                      ", ".join("%s %s" % (k, values[k]) for k in sorted(values)
                                if "crc" in k or "missed" in k or "checksum" in k))
        self.assertEqual(len(self.emulator.events("link")), 1)

    def scenario_motion_end(self):
        """Runs from rest that end on their condition and stop: where each ended against the
        planned distance, on leg_node's odometry (the TERMINATED reply's SSO) and on the truth (the
        base's travel at rest); logged for doc/real_bases.md, both within ~motion_end_tolerance."""
        tolerance = float(rospy.get_param("~motion_end_tolerance", 0.0012))
        self.start_emulator()
        self.assertIsNotNone(self.wait_ready(5.0), "the driver did not connect")
        ends, travels = [], []
        for speed, distance in ((0.2, 0.1), (0.3, 0.3), (0.4, 0.5)) * 3:
            before = self.emulator.truth()
            ids = self.run_sequence("gostraight in %g until SSO = %g and stop" % (speed, distance))
            _, reply = self.leg.wait_reply(ids[0], (Reply.TERMINATED,), 1.0)
            self.wait_rest()
            after = self.emulator.truth()
            travel = self.radius * ((after["left"] - before["left"]) +
                                    (after["right"] - before["right"])) / 2.0
            ends.append(reply.status.sso - distance)
            travels.append(travel - distance)
        rospy.loginfo("motion end: SSO at TERMINATED - planned: mean %+.2f mm, max |%.2f| mm; "
                      "travel at rest - planned: mean %+.2f mm, max |%.2f| mm",
                      1e3 * sum(ends) / len(ends), 1e3 * max(map(abs, ends)),
                      1e3 * sum(travels) / len(travels), 1e3 * max(map(abs, travels)))
        self.assertLess(max(map(abs, ends)), tolerance, "ends %s" % ends)
        self.assertLess(max(map(abs, travels)), tolerance, "travels %s" % travels)

    def scenario_unplug(self):
        """Unplugged under motion ~unplugs times: each ABORTED in < 1 s naming the port, motion
        refused while out, reconnected within reconnect_period + 0.5 s of the link coming back,
        odometry continuous, a new command runs."""
        period = float(self.params[self.board].get("reconnect_period", 1.0))
        self.start_emulator("--vanish-for", "0.4")
        self.assertIsNotNone(self.wait_ready(5.0), "the driver did not connect")
        worst = {"abort": 0.0, "reconnect": 0.0, "jump": 0.0}
        for i in range(int(rospy.get_param("~unplugs", 20))):
            command_id = self.motion()
            time.sleep(0.2)
            links = len(self.emulator.events("link"))
            self.emulator.unplug()
            t, reply = self.leg.wait_reply(command_id, FINAL, 2.0)
            vanished = bh.wait_until(lambda: self.emulator.events("vanish")[i:], 1.0)[0]["wall"]
            self.assertIsNotNone(reply, "unplug %d: no final reply" % i)
            self.assertEqual(reply.kind, Reply.ABORTED, "unplug %d: %s" % (i, reply.detail))
            self.assertIn(self.port, reply.detail)
            self.assertLess(t - vanished, 1.0, "unplug %d: ABORTED %.3f s after" % (i, t - vanished))
            _, left, right = self.leg.wheels()
            if not self.emulator.events("link")[links:]:
                self.check_refused()
            back = bh.wait_until(lambda: self.emulator.events("link")[links:], 3.0)
            self.assertTrue(back, "unplug %d: the emulator's link did not come back" % i)
            ready = self.wait_ready(period + 2.0)
            self.assertIsNotNone(ready, "unplug %d: not reconnected" % i)
            delay = ready - back[0]["wall"]
            self.assertLess(delay, period + 0.5, "unplug %d: reconnected after %.3f s" % (i, delay))
            time.sleep(0.1)
            _, left2, right2 = self.leg.wheels()
            jump = max(abs(left2 - left), abs(right2 - right))
            # The wheels ran on while out (0.2 m/s = 4 rad/s for 0.4 s): that is not odometry.
            self.assertLess(jump, 0.1, "unplug %d: the wheel angles jumped %.3f rad" % (i, jump))
            worst = {"abort": max(worst["abort"], t - vanished),
                     "reconnect": max(worst["reconnect"], delay), "jump": max(worst["jump"], jump)}
        rospy.loginfo("unplugs: worst ABORTED after %.3f s, reconnected after %.3f s, jump %.4f",
                      worst["abort"], worst["reconnect"], worst["jump"])
        self.leg.execute("gostraight in 0 until speed = 0")

    def scenario_reset(self):
        """The board resets under motion (counts back to 0): ABORTED naming the port, then the
        driver re-bases: no jump of the odometry, a new command runs."""
        self.start_emulator()
        self.assertIsNotNone(self.wait_ready(5.0), "the driver did not connect")
        command_id = self.motion()
        time.sleep(1.0)
        _, left, right = self.leg.wheels()
        self.emulator.reset()
        t, reply = self.leg.wait_reply(command_id, FINAL, 2.0)
        self.assertIsNotNone(reply, "no final reply after the reset")
        self.assertEqual(reply.kind, Reply.ABORTED, reply.detail)
        self.assertIn(self.port, reply.detail)
        self.assertIsNotNone(self.wait_ready(3.0), "not back after the reset")
        time.sleep(0.2)
        _, left2, right2 = self.leg.wheels()
        self.assertLess(max(abs(left2 - left), abs(right2 - right)), 0.2,
                        "odometry jumped across the reset: %.3f %.3f -> %.3f %.3f" %
                        (left, right, left2, right2))
        self.run_sequence("gostraight in 0.2 until SSO = 0.1\ngostraight in 0 until speed = 0")

    def scenario_start(self):
        """A missing port, then a mute board at start: leg_node stays up, diagnostics ERROR naming
        the port, motion refused; then a board that answers: connected."""
        since = time.time()
        message = self.check_refused()
        rospy.loginfo("missing port: %s", message)
        self.assertTrue(bh.wait_until(lambda: self.leg.driver_level(self.port, since) == bh.ERROR,
                                      5.0), "no diagnostics ERROR naming %s" % self.port)
        self.start_emulator("--mute")
        time.sleep(1.5)
        since = time.time()
        message = self.check_refused()
        rospy.loginfo("mute board: %s", message)
        self.assertTrue(bh.wait_until(lambda: self.leg.driver_level(self.port, since) == bh.ERROR,
                                      5.0), "no diagnostics ERROR naming %s (mute)" % self.port)
        self.emulator.stop()
        self.start_emulator()
        self.assertIsNotNone(self.wait_ready(5.0), "not connected to a board that answers")
        self.assertTrue(bh.wait_until(lambda: self.leg.driver_level(self.port, time.time() - 0.5)
                                      == bh.OK, 5.0), "diagnostics not OK once connected")

    def scenario_missing_counts(self):
        """~roboclaw/counts_per_rev missing: leg_node exits 1 naming it."""
        name = "/leg_node_no_counts"
        params = dict(self.params)
        params[self.board] = {k: v for k, v in params[self.board].items() if k != "counts_per_rev"}
        rospy.set_param(name, params)
        p = subprocess.run(["rosrun", "yamabico_leg", "leg_node", "__name:=" + name[1:]],
                           capture_output=True, text=True, timeout=30)
        out = p.stdout + p.stderr
        self.assertEqual(p.returncode, 1, out[-2000:])
        self.assertIn("counts_per_rev", out)

    def scenario_signals(self):
        """SIGSTOP under motion: the board's own timeout (or watchdog) stops the wheels of the
        frozen node, on the truth; SIGCONT. Then SIGINT under motion: zero speeds written and the
        wheels stopped by them (before any board timeout)."""
        timeout = float(self.params[self.board].get(
            "board_timeout" if self.board == "roboclaw" else "watchdog_timeout", 0.5))
        self.start_emulator()
        self.assertIsNotNone(self.wait_ready(5.0), "the driver did not connect")
        self.motion()
        time.sleep(0.5)
        pid = self.leg.pid()
        stopped = time.time()
        os.kill(pid, signal.SIGSTOP)
        event = "board_timeout" if self.board == "roboclaw" else "watchdog"
        fired = bh.wait_until(lambda: self.emulator.events(event), timeout + 1.0)
        self.assertTrue(fired, "the board's own timeout did not stop the wheels")
        self.assertLess(fired[0]["wall"] - stopped, timeout + 0.1)
        self.assertTrue(bh.wait_until(lambda: abs(self.emulator.truth()["left_speed"]) < 1e-3, 1.0))
        os.kill(pid, signal.SIGCONT)
        time.sleep(1.5)
        self.stop_motion()
        self.assertIsNotNone(self.wait_ready(5.0), "not back after SIGCONT")
        self.motion()
        time.sleep(0.5)
        events = len(self.emulator.events(event))
        interrupted = time.time()
        os.kill(pid, signal.SIGINT)
        self.assertTrue(bh.wait_until(
            lambda: any(w[1] == 0.0 and w[2] == 0.0
                        for w in self.emulator.written_since(interrupted)), 2.0),
            "no zero speeds written after SIGINT")
        self.assertTrue(bh.wait_until(lambda: abs(self.emulator.truth()["left_speed"]) < 1e-3
                                      and abs(self.emulator.truth()["right_speed"]) < 1e-3,
                                      timeout + 1.0), "the wheels still turn after SIGINT")
        line = self.emulator.truth()
        since = interrupted - (line["wall"] - line["t"])  # SIGINT on the emulator's clock
        zero = [w[0] - since for w in self.emulator.written_since(interrupted)
                if w[1:] == [0.0, 0.0]]
        fired = self.emulator.events(event)[events:]
        # write() sends at once: the node's ending writes zero set-points within a control period
        # or two, long before any board timeout.
        self.assertLess(zero[0], 0.05, "zero speeds only %.3f s after SIGINT" % zero[0])
        # Whether the node's zero speeds came before the board's own timeout would have stopped
        # the wheels (a board whose timeout is off relies on them): logged, for doc/real_bases.md.
        rospy.loginfo("SIGINT: zero speeds written %.3f s after it; the board's timeout %s",
                      zero[0], "%.3f s after it" % (fired[0]["wall"] - interrupted) if fired
                      else "did not fire")


def _number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


if __name__ == "__main__":
    rostest.rosrun("yamabico_leg", "board_driver", BoardDriverTest)

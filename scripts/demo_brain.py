#!/usr/bin/env python3
"""The demo brain: drives leg_node through its public interface (doc/contract.md 5) only.

Sends the paper's section 2.3 command sequences (config/sequences/NAME.leg) one after another
through the leg/execute service, prints every reply from leg/reply, waits for the final reply of
each queued command before the next sequence, and exits 0 when all are done (1 when a sequence is
rejected or a command is ABORTED). With ~output_dir set it also writes what it saw:
  ros_demo_path.png    the travelled path from leg/markers (transient parts in orange, an arrow
                       where each command began: the paper's Fig. 5)
  ros_demo_speeds.png  VR and VL over time from leg/status (the paper's Fig. 6)

Parameters: ~sequence_dir, ~sequences (space-separated names), ~output_dir, ~pause (s between
sequences), ~timeout (s per sequence, wall time), ~linger (wall s to stay up at the end; with
~output_dir, the file OUTPUT_DIR/.ros_demo_lingering exists meanwhile, so that a screenshot can be
taken while rviz still shows the whole demo).
"""
import math
import os
import sys
import threading
import time

import rospy
from visualization_msgs.msg import MarkerArray
from yamabico_leg.msg import LegStatus, Reply
from yamabico_leg.srv import Execute

KINDS = ["ACCEPTED", "STARTED", "TERMINATED", "CANCELLED", "ABORTED", "VALUE", "SIGNAL", "ERROR"]
FINAL = (Reply.TERMINATED, Reply.CANCELLED, Reply.ABORTED)


class Brain:
    def __init__(self):
        self.lock = threading.Condition()
        self.finished = {}  # command id -> final reply kind
        self.statuses = []  # (t, vr, vl)
        self.markers = None
        self.t0 = 0.0
        rospy.Subscriber("leg/reply", Reply, self.on_reply, queue_size=100000)
        rospy.Subscriber("leg/status", LegStatus, self.on_status, queue_size=1000)
        rospy.Subscriber("leg/markers", MarkerArray, self.on_markers, queue_size=2)

    def on_reply(self, r):
        with self.lock:
            line = "%10.3f %-10s #%-3d %s%s" % (
                r.header.stamp.to_sec() - self.t0, KINDS[r.kind] if r.kind < 8 else r.kind,
                r.command_id, ("%s = %.6g " % (r.variable, r.value)) if r.variable else "",
                ("(%s)" % r.detail) if r.detail else "")
            s = r.status
            if r.kind in (Reply.STARTED, Reply.TERMINATED, Reply.ABORTED, Reply.SIGNAL):
                line += "  XX=%.4f YY=%.4f DD=%.4f SS=%.4f VR=%.4f VL=%.4f" % (
                    s.xx, s.yy, s.dd, s.ss, s.vr, s.vl)
            print(line, flush=True)
            if r.kind in FINAL:
                self.finished[r.command_id] = r.kind
            self.lock.notify_all()

    def on_status(self, s):
        with self.lock:
            self.statuses.append((s.header.stamp.to_sec(), s.vr, s.vl))

    def on_markers(self, m):
        with self.lock:
            self.markers = m

    def wait_final(self, ids, timeout):
        deadline = time.time() + timeout
        with self.lock:
            while not all(i in self.finished for i in ids):
                if rospy.is_shutdown() or time.time() > deadline:
                    return False
                self.lock.wait(0.1)
        return True

    def run(self):
        sequence_dir = rospy.get_param("~sequence_dir")
        names = rospy.get_param("~sequences", "").split()
        pause = float(rospy.get_param("~pause", 1.0))
        timeout = float(rospy.get_param("~timeout", 600.0))
        output_dir = rospy.get_param("~output_dir", "")
        rospy.wait_for_service("leg/execute", timeout=30.0)
        execute = rospy.ServiceProxy("leg/execute", Execute)
        while rospy.Time.now().is_zero() and not rospy.is_shutdown():
            time.sleep(0.01)  # simulated time: wait for the first /clock
        self.t0 = rospy.Time.now().to_sec()
        time.sleep(0.5)  # be connected to leg/reply before the first reply
        ok = True
        for name in names:
            path = os.path.join(sequence_dir, name + ".leg")
            with open(path) as f:
                text = f.read()
            print("\n== %s" % name, flush=True)
            for line in text.splitlines():
                if line.strip() and not line.strip().startswith("#"):
                    print("   > " + line.strip(), flush=True)
            response = execute(text)
            if not response.success:
                print("demo_brain: %s rejected: %s" % (name, response.message), flush=True)
                ok = False
                continue
            if not self.wait_final(list(response.ids), timeout):
                print("demo_brain: %s: timed out waiting for the final replies" % name)
                ok = False
                break
            with self.lock:
                if any(self.finished[i] == Reply.ABORTED for i in response.ids):
                    ok = False
            if pause > 0:
                rospy.sleep(pause)
        time.sleep(1.0)  # the last markers
        linger = float(rospy.get_param("~linger", 0.0))
        if linger > 0:
            marker = os.path.join(output_dir, ".ros_demo_lingering") if output_dir else None
            if marker:
                open(marker, "w").close()  # scripts/ros_demo shoots rviz now
            time.sleep(linger)
            if marker and os.path.exists(marker):
                os.remove(marker)
        if output_dir:
            self.figures(output_dir)
        print("\ndemo_brain: %s" % ("all sequences done" if ok else "FAILED"), flush=True)
        return ok

    def figures(self, output_dir):
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("demo_brain: no matplotlib, no figures")
            return
        os.makedirs(output_dir, exist_ok=True)
        with self.lock:
            markers = self.markers
            statuses = list(self.statuses)
        fig, ax = plt.subplots(figsize=(8, 7))
        if markers is not None:
            for m in markers.markers:
                if m.ns in ("travelled_steady", "travelled_transient"):
                    colour = "tab:blue" if m.ns == "travelled_steady" else "tab:orange"
                    label = "steady" if m.ns == "travelled_steady" else "transient"
                    for i in range(0, len(m.points) - 1, 2):
                        ax.plot([m.points[i].x, m.points[i + 1].x],
                                [m.points[i].y, m.points[i + 1].y], color=colour, lw=2,
                                label=label if i == 0 else None)
                elif m.ns == "command_starts":
                    q = m.pose.orientation
                    yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
                    ax.annotate("", xy=(m.pose.position.x + 0.1 * math.cos(yaw),
                                        m.pose.position.y + 0.1 * math.sin(yaw)),
                                xytext=(m.pose.position.x, m.pose.position.y),
                                arrowprops=dict(arrowstyle="->", color="tab:green"))
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
        ax.set_xlabel("x [m] (odom)")
        ax.set_ylabel("y [m]")
        ax.set_title("Path driven through ROS (leg/markers): transient parts in orange")
        ax.legend(loc="best")
        path_png = os.path.join(output_dir, "ros_demo_path.png")
        fig.savefig(path_png, dpi=110)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(10, 4))
        if statuses:
            t0 = statuses[0][0]
            ax.plot([s[0] - t0 for s in statuses], [s[1] for s in statuses], label="VR")
            ax.plot([s[0] - t0 for s in statuses], [s[2] for s in statuses], label="VL")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("wheel speed [m/s]")
        ax.grid(True, alpha=0.3)
        ax.legend()
        ax.set_title("Wheel speeds from leg/status")
        speeds_png = os.path.join(output_dir, "ros_demo_speeds.png")
        fig.savefig(speeds_png, dpi=110)
        plt.close(fig)
        print("demo_brain: wrote %s and %s" % (path_png, speeds_png), flush=True)


def main():
    rospy.init_node("demo_brain")
    ok = Brain().run()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()

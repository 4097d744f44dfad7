#!/usr/bin/env python3
"""leg_planner when leg_node dies under a goal (README "leg_planner (node)"): the move_base goal
ends ABORTED, saying that leg/sequence's server was lost, within a few seconds; leg_planner keeps
serving and plans the next goal once a leg_node is back.

Starts its own master on a free port, leg_node (KinematicSimulator, config/default.yaml) and
leg_planner (config/planner.yaml); sends the move_base goal (3, 0, 0) in odom (about 10 s of
motion at 0.3 m/s), waits for its first STARTED reply, kills leg_node (SIGKILL: no final reply, no
goal result). Expected: the goal ABORTED with "lost leg/sequence" in its text, at most 2 s (the
planner's bound) + 3 s of slack after the kill; then a new leg_node, and the goal (0.2, 0, 0)
SUCCEEDED. Writes a JUnit XML file and exits 1 on a failure.

  test_planner_leg_lost.py RESULTS.xml LEG_NODE LEG_PLANNER CONFIG_YAML PLANNER_YAML
"""
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_harness import Harness, wait_until  # noqa: E402


def main():
    results, leg_node, leg_planner, config, planner_config = sys.argv[1:6]
    h = Harness("planner_leg_lost")

    def body():
        h.start_master()
        h.set_params(config, {})
        subprocess.run(["rosparam", "load", planner_config, "/leg_planner"], env=h.env,
                       check=True, timeout=30)
        import actionlib
        import rospy
        from actionlib_msgs.msg import GoalStatus
        from move_base_msgs.msg import MoveBaseAction, MoveBaseGoal
        from yamabico_leg.msg import Reply
        rospy.init_node("planner_leg_lost_probe", anonymous=True, disable_signals=True)
        replies = []
        rospy.Subscriber("leg/reply", Reply, replies.append, queue_size=1000)
        node = h.start("leg_node", [leg_node, "__name:=leg_node"])
        h.start("leg_planner", [leg_planner, "__name:=leg_planner"])
        client = actionlib.SimpleActionClient("move_base", MoveBaseAction)
        if not client.wait_for_server(rospy.Duration(30)):
            raise RuntimeError("no move_base server within 30 s\n" + h.log_of("leg_planner"))

        def goal(x):
            g = MoveBaseGoal()
            g.target_pose.header.frame_id = "odom"
            g.target_pose.header.stamp = rospy.Time(0)
            g.target_pose.pose.position.x = x
            g.target_pose.pose.orientation.w = 1.0
            return g

        client.send_goal(goal(3.0))
        started = wait_until(lambda: any(r.kind == Reply.STARTED for r in list(replies)), 30)
        h.check("goal_started", started, "replies: %s\n%s" % (
            [(r.kind, r.command_id) for r in list(replies)], h.log_of("leg_planner")))
        time.sleep(0.5)
        node.send_signal(signal.SIGKILL)
        node.wait()
        killed = time.time()
        ended = wait_until(lambda: client.get_state() not in (GoalStatus.PENDING,
                                                              GoalStatus.ACTIVE), 15, step=0.05)
        took = time.time() - killed
        text = client.get_goal_status_text()
        h.check("goal_aborted", ended and client.get_state() == GoalStatus.ABORTED,
                "state %s after %.2f s, text %r\n%s" % (client.get_state(), took, text,
                                                         h.log_of("leg_planner")))
        h.check("aborted_within_5s", ended and took <= 5.0, "ended %.2f s after the kill" % took)
        h.check("says_why", "lost leg/sequence" in text, "text %r" % text)
        # A new leg_node at the same name: the planner serves the next goal.
        h.start("leg_node2", [leg_node, "__name:=leg_node"])
        client.send_goal(goal(0.2))
        finished = client.wait_for_result(rospy.Duration(60))
        h.check("next_goal_succeeded", finished and client.get_state() == GoalStatus.SUCCEEDED,
                "state %s, text %r\n%s" % (client.get_state(), client.get_goal_status_text(),
                                           h.log_of("leg_planner")))
        rospy.signal_shutdown("done")

    return h.run(results, body)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Sizes (doc/contract.md 8): a `tag` of at most 256 bytes, names echoed cut to 64 characters,
bounded queues, memory back to its base after a burst.

Starts its own master on a free port, leg_node with the KinematicSimulator, a slow subscriber to
leg/reply (another process whose callback sleeps 50 ms a reply), and is the brain:
  1. a 0.6 m motion on leg/command, then, while it runs, a burst of 1000 MotionCommands with a
     1 MB tag (every 100th followed by a small valid command), then a stop;
  2. every 1 MB tag is rejected with an ERROR reply (command_id 0, a detail naming the tag, its
     size 1048576 and the limit 256, no tag echoed longer than 256 bytes); the control loop
     skipped no tick meanwhile (~loop_statistics) and the motion ended at SSO = 0.6 to 1e-6;
     every accepted command got exactly one final reply;
  3. leg_node's VmRSS comes back to within RSS_MARGIN of its base before the burst, within
     RSS_WAIT s of the last reply, while the slow subscriber is still behind;
  4. a 1 MB variable name (leg/get, leg/update, leg/set, leg/reset, a leg/command condition) and
     a 60000-byte one in `get (...)` on leg/command_text are echoed cut to 64 characters with
     their full length.
Every wait is bounded: a check that does not happen in time fails with the reason. Writes a JUnit
XML file (one testcase a check) and exits 1 on a failure.

  test_sizes.py RESULTS.xml LEG_NODE CONFIG_YAML
"""
import os
import re
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_harness import Harness, rss_kb, wait_until  # noqa: E402

BURST = 1000
BIG = 1 << 20  # bytes of a big tag / name
# A second after the last oversized input leg_node gives the heap's free pages back (HeapTrim):
# glibc's mmap threshold rises after the first 1 MB block is freed, later ones come from the heap,
# and without the trim their pages stay resident: 15.7 MB above the base 15 s after the burst
# (2026-12-24, the trim taken out). With it, what stays is the pages that small blocks made during
# the burst pin (the replies kept and queued meanwhile): 1.9 to 4.7 MB above the base in 7 runs,
# the most on a loaded machine. The bound lies between the two.
RSS_MARGIN_KB = 8 * 1024
RSS_WAIT = 15.0  # s
MAX_SHOWN = 64
MAX_DETAIL = 1024 + 33  # kMaxReplyDetailBytes and the longest cut marker (core/reply.h)

# The slow subscriber: 50 ms a reply (20 replies a second), so the node's queue to it grows.
SLOW_SUBSCRIBER = r'''
import time, rospy
from yamabico_leg.msg import Reply
rospy.init_node("slow_reply_subscriber", anonymous=True)
sub = rospy.Subscriber("leg/reply", Reply, lambda r: time.sleep(0.05), queue_size=1,
                       tcp_nodelay=True)
while not rospy.is_shutdown() and sub.get_num_connections() == 0:
    time.sleep(0.05)
print("connected", flush=True)
rospy.spin()
'''


class Replies:
    """leg/reply, kept small: (kind, command_id, tag length, tag if short, detail, SSO)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.items = []

    def __call__(self, r):
        with self.lock:
            self.items.append((r.kind, r.command_id, len(r.tag), r.tag[:300], r.detail[:4000],
                               len(r.detail), r.status.sso))

    def snapshot(self):
        with self.lock:
            return list(self.items)


def motion(MotionCommand, TerminatingCondition, speed, sso, tag, variable="SSO"):
    m = MotionCommand()
    m.operation = MotionCommand.GOSTRAIGHT
    m.speed = speed
    c = TerminatingCondition()
    if sso is None:
        c.kind = TerminatingCondition.SPEED
        c.value = 0.0
    else:
        c.kind = TerminatingCondition.VARIABLE
        c.variable = variable
        c.value = sso
    m.until = [c]
    m.tag = tag
    return m


class SizesCheck:
    """The brain of the check: one method per step of the module's description."""

    def __init__(self, h, leg_node, config):
        self.h = h
        h.start_master()
        h.set_params(config, {})
        self.node = h.start("leg_node", [leg_node, "__name:=leg_node"])
        import rospy
        from std_msgs.msg import String
        from std_srvs.srv import Trigger
        from yamabico_leg.msg import MotionCommand, Reply, TerminatingCondition
        self.rospy, self.String, self.Reply = rospy, String, Reply
        self.MotionCommand, self.TerminatingCondition = MotionCommand, TerminatingCondition
        rospy.init_node("sizes_probe", anonymous=True, disable_signals=True)
        self.replies = Replies()
        rospy.Subscriber("leg/reply", Reply, self.replies, queue_size=None, tcp_nodelay=True)
        self.command_pub = rospy.Publisher("leg/command", MotionCommand, queue_size=5000)
        self.text_pub = rospy.Publisher("leg/command_text", String, queue_size=100)
        try:
            rospy.wait_for_service("/leg/get", timeout=30)
        except rospy.ROSException:
            raise RuntimeError("leg_node did not advertise leg/get\n" + h.log_of("leg_node"))
        self.statistics = rospy.ServiceProxy("/leg_node/loop_statistics", Trigger)
        self.slow = h.start("slow_subscriber", [sys.executable, "-c", SLOW_SUBSCRIBER])
        if not wait_until(lambda: "connected" in h.log_of("slow_subscriber"), 30):
            raise RuntimeError("the slow subscriber did not connect\n" +
                               h.log_of("slow_subscriber"))
        if not wait_until(lambda: self.command_pub.get_num_connections() > 0 and
                          self.text_pub.get_num_connections() > 0, 10):
            raise RuntimeError("leg_node did not subscribe leg/command and leg/command_text")
        time.sleep(2.0)  # the node settles
        self.base = rss_kb(self.node.pid)
        self.statistics()  # the window starts now

    def motion(self, speed, sso, tag, variable="SSO"):
        return motion(self.MotionCommand, self.TerminatingCondition, speed, sso, tag, variable)

    def errors(self, snapshot):
        return [r for r in snapshot if r[0] == self.Reply.ERROR]

    def burst(self):
        """1. A motion, then the burst while it runs; VmRSS sampled meanwhile."""
        h, Reply, replies = self.h, self.Reply, self.replies
        self.command_pub.publish(self.motion(0.2, 0.6, "move"))
        if not wait_until(lambda: any(r[0] == Reply.STARTED and r[3] == "move"
                                      for r in replies.snapshot()), 10):
            raise RuntimeError("the motion did not start")
        self.peak = [self.base]
        self.sampling = [True]

        def sample():
            while self.sampling[0]:
                kb = rss_kb(self.node.pid)
                if kb:
                    self.peak[0] = max(self.peak[0], kb)
                time.sleep(0.05)
        self.sampler = threading.Thread(target=sample, daemon=True)
        self.sampler.start()
        big_tag = "x" * BIG
        small = 0
        for i in range(BURST):
            self.command_pub.publish(self.motion(0.2, 0.6, big_tag))
            if i % 100 == 99:
                small += 1
                self.command_pub.publish(self.motion(0.2, 0.01, "ok%d" % small))
        self.command_pub.publish(self.motion(0.0, None, "stop"))
        burst_sent = time.time()
        self.expected_accepted = 1 + small + 1

        def done():
            s = replies.snapshot()
            finals = [r for r in s if r[0] in (Reply.TERMINATED, Reply.CANCELLED,
                                               Reply.ABORTED)]
            return len(self.errors(s)) >= BURST and len(finals) >= self.expected_accepted
        finished = wait_until(done, 90, step=0.05)
        self.last_reply = time.time()
        s = replies.snapshot()
        h.check("burst_replied", finished, "%d ERROR replies of %d, %d replies in all, %.1f s "
                "after the burst" % (len(self.errors(s)), BURST, len(s),
                                     self.last_reply - burst_sent))
        return s

    def check_replies(self, s):
        """2. The replies and the loop."""
        h, Reply = self.h, self.Reply
        errs = self.errors(s)
        good = [r for r in errs if r[1] == 0 and r[2] <= 256 and "tag" in r[4] and
                str(BIG) in r[4] and "256" in r[4]]
        h.check("big_tag_error_reply", len(errs) == BURST and len(good) == BURST,
                "%d ERROR replies, %d with command_id 0, a tag <= 256 bytes and a detail naming "
                "the tag, 1048576 and 256; first: tag %s bytes, detail %r" %
                (len(errs), len(good), errs[0][2] if errs else "-",
                 errs[0][4][:300] if errs else "-"))
        longest_tag = max(r[2] for r in s)
        longest_detail = max(r[5] for r in s)
        h.check("reply_sizes_bounded", longest_tag <= 256 and longest_detail <= MAX_DETAIL,
                "longest tag %d bytes (<= 256), longest detail %d bytes (<= %d)" %
                (longest_tag, longest_detail, MAX_DETAIL))
        stats = self.statistics().message
        m = re.search(r"(\d+) ticks, (\d+) skipped", stats)
        skipped = int(m.group(2)) if m else -1
        h.check("no_ticks_skipped", skipped == 0, "during the burst: " + stats)
        moved = [r for r in s if r[0] == Reply.TERMINATED and r[3] == "move"]
        h.check("motion_exact", len(moved) == 1 and abs(moved[0][6] - 0.6) < 1e-6,
                "the 0.6 m motion TERMINATED at SSO %s (to 1e-6)" %
                ([r[6] for r in moved],))
        accepted = [r[1] for r in s if r[0] == Reply.ACCEPTED]
        finals = {}
        for r in s:
            if r[0] in (Reply.TERMINATED, Reply.CANCELLED, Reply.ABORTED):
                finals.setdefault(r[1], []).append(r[0])
        wrong = {i: finals.get(i, []) for i in accepted if len(finals.get(i, [])) != 1}
        h.check("one_final_reply_each", len(accepted) == self.expected_accepted and not wrong and
                set(finals) == set(accepted),
                "%d accepted (expected %d); ids without exactly one final reply: %s" %
                (len(accepted), self.expected_accepted, wrong))

    def check_memory(self):
        """3. Memory: back near its base while the slow subscriber is still behind."""
        h, node, base = self.h, self.node, self.base
        back = wait_until(lambda: (rss_kb(node.pid) or 0) <= base + RSS_MARGIN_KB, RSS_WAIT,
                          step=0.1)
        self.sampling[0] = False
        self.sampler.join(2)
        after = rss_kb(node.pid)
        h.check("rss_back_to_base", back,
                "VmRSS base %.1f MB, peak during the burst %.1f MB, %.1f MB %.1f s after the "
                "last reply (bound base + %d MB)" %
                (base / 1024.0, self.peak[0] / 1024.0, (after or 0) / 1024.0,
                 time.time() - self.last_reply, RSS_MARGIN_KB // 1024))
        slow_behind = self.slow.poll() is None
        h.check("slow_subscriber_alive", slow_behind, h.log_of("slow_subscriber"))

    def check_names(self):
        """4. Names cut to 64 characters with their full length."""
        from yamabico_leg.srv import Get, ResetInterval, SetInterval, Update
        h, Reply, replies = self.h, self.Reply, self.replies
        name = "X" * BIG
        marker = "... (%d bytes)" % BIG

        def cut(message, full=BIG):
            tail = "... (%d bytes)" % full
            return (tail in message and ("X" * MAX_SHOWN + tail) in message and
                    len(message) <= 400)
        for service, kind, request in (
                ("/leg/get", Get, lambda p: p(variable=name)),
                ("/leg/update", Update, lambda p: p(variable=name, value=0.0)),
                ("/leg/set", SetInterval, lambda p: p(interval=name, value=0.1)),
                ("/leg/reset", ResetInterval, lambda p: p(interval=name))):
            proxy = self.rospy.ServiceProxy(service, kind)
            response = request(proxy)
            h.check("name_cut_" + service.split("/")[-1],
                    not response.success and cut(response.message),
                    "success %s, message of %d bytes: %r (expected %d X then %r)" %
                    (response.success, len(response.message), response.message[:300],
                     MAX_SHOWN, marker))
        before = len(replies.snapshot())
        self.command_pub.publish(self.motion(0.1, 1.0, "bad-var", variable=name))
        self.text_pub.publish(self.String(data="get (" + "X" * 60000 + ")"))

        def new_errors():
            return [r for r in replies.snapshot()[before:] if r[0] == Reply.ERROR]
        wait_until(lambda: len(new_errors()) >= 2, 10)
        got = new_errors()
        var = [r for r in got if r[3] == "bad-var"]
        h.check("name_cut_command_condition", len(var) == 1 and cut(var[0][4]),
                "ERROR of the leg/command with a 1 MB variable: %r" %
                ([(r[5], r[4][:300]) for r in var],))
        text = [r for r in got if r[3] != "bad-var"]
        h.check("name_cut_command_text", len(text) == 1 and cut(text[0][4], 60000),
                "ERROR of get (60000 X): %r" % ([(r[5], r[4][:300]) for r in text],))
        log_line = max((len(l) for l in h.log_of("leg_node", 10 ** 8).splitlines()), default=0)
        h.check("log_lines_bounded", log_line <= 2000,
                "the longest line of leg_node's output is %d bytes (<= 2000)" % log_line)


def main():
    results, leg_node, config = sys.argv[1:4]
    h = Harness("sizes")
    try:
        check = SizesCheck(h, leg_node, config)
        check.check_replies(check.burst())
        check.check_memory()
        check.check_names()
        check.rospy.signal_shutdown("done")
    except Exception as e:  # a setup failure is one failed testcase
        h.check("setup", False, "%s\n%s" % (e, h.log_of("leg_node")))
    finally:
        h.stop_all()
    return h.write_results(results)


if __name__ == "__main__":
    sys.exit(main())

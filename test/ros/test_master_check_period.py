#!/usr/bin/env python3
"""~master_check_period (README "Time, threads and faults", Master restart): with the default
(1 s) leg_node runs its `master_watch` thread, with 0 it runs none; a value outside [0, 3600] s
is refused at start with the schema's message. Looks at the thread names in /proc/PID/task.

Starts its own master on a free port. Writes a JUnit XML file and exits 1 on a failure.

  test_master_check_period.py RESULTS.xml LEG_NODE CONFIG_YAML
"""
import glob
import os
import signal
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from node_harness import Harness, wait_until  # noqa: E402


def thread_names(pid):
    names = []
    for comm in glob.glob("/proc/%d/task/*/comm" % pid):
        try:
            with open(comm) as f:
                names.append(f.read().strip())
        except OSError:
            pass
    return names


def main():
    results, leg_node, config = sys.argv[1:4]
    h = Harness("master_check_period")

    def body():
        h.start_master()
        for tag, period, watch in (("default", None, True), ("zero", 0.0, False)):
            h.set_params(config, {} if period is None else {"master_check_period": period})
            node = h.start("leg_node_" + tag, [leg_node, "__name:=leg_node"])
            # leg_control runs once the node is up; the watch starts right after it.
            up = wait_until(lambda: "leg_control" in thread_names(node.pid), 30, step=0.05)
            h.check(tag + "_up", up, h.log_of("leg_node_" + tag))
            if watch:
                seen = wait_until(lambda: "master_watch" in thread_names(node.pid), 5, step=0.05)
            else:
                seen = not wait_until(lambda: "master_watch" in thread_names(node.pid), 2,
                                      step=0.05)
            h.check(tag + ("_has_master_watch" if watch else "_no_master_watch"), seen,
                    "threads %s" % sorted(set(thread_names(node.pid))))
            node.send_signal(signal.SIGINT)
            node.wait(timeout=15)
        h.set_params(config, {"master_check_period": -1.0})
        node = h.start("leg_node_bad", [leg_node, "__name:=leg_node"])
        ended = wait_until(lambda: node.poll() is not None, 30, step=0.05)
        log = h.log_of("leg_node_bad")
        h.check("negative_refused", ended and node.returncode != 0 and
                "~master_check_period" in log, "exit %s, log:\n%s" % (node.returncode, log))

    return h.run(results, body)


if __name__ == "__main__":
    sys.exit(main())

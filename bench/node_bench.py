#!/usr/bin/env python3
"""The leg_node benchmarks (issue 4, items 5, 6 and 7; bench/README.md): starts a private ROS
master, leg_nodes and the probe (bench/node_probe.cpp) in the configurations below, measures
the nodes' CPU from /proc and reads each node's own loop statistics from the summary line it logs
when it stops. Prints markdown tables on stdout; raw outputs go to OUT_DIR. Exits 1 when a goal
of issue 4 is missed, 2 when a run failed.

    bench/node_bench.py LEG_NODE NODE_PROBE OUT_DIR [--quick] [--only=8,9]
                        [--bare=BARE_NODE] [--nodelet] [--robots=N]

Items 8 and 9 (issue 12; bench/README.md): with --bare, leg_node against the bare roscpp node
bench/bare_node.cpp (CPU and command latency, measured side by side in the same windows); with
--nodelet, N (100) robots as yamabico_leg/LegNodelets in one nodelet manager against N leg_node
processes, in the same run.

Run from an environment where the workspace's setup.bash is sourced (pluginlib finds the driver
plugins through ROS_PACKAGE_PATH); bench/run does that.
"""
import contextlib
import io
import json
import math
import os
import re
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
import xmlrpc.client

import yaml

CLK_TCK = os.sysconf("SC_CLK_TCK")
NODELET_MANAGER = "/usr/lib/nodelet/nodelet"  # Debian's libnodeletlib-tools
CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "default.yaml")
SUMMARY = re.compile(
    r"(?P<ticks>\d+) ticks, (?P<skipped>\d+) skipped; tick start after schedule: "
    r"median (?P<late_median>[\d.]+) ms, p99 (?P<late_p99>[\d.]+) ms, p99\.9 (?P<late_p999>[\d.]+)"
    r" ms, max (?P<late_max>[\d.]+) ms, (?P<late_ticks>\d+) of \d+ ticks started more than a "
    r"period late; tick duration: median (?P<dur_median>[\d.]+) ms, p99 (?P<dur_p99>[\d.]+) ms, "
    r"max (?P<dur_max>[\d.]+) ms")


def log(message):
    print("[node_bench] " + message, file=sys.stderr, flush=True)


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def stat_times(path):
    """(name, utime s, stime s) from a /proc/.../stat file."""
    with open(path) as f:
        head, tail = f.read().rsplit(")", 1)
    fields = tail.split()
    return head.split("(", 1)[1], int(fields[11]) / CLK_TCK, int(fields[12]) / CLK_TCK


def run_seconds(task_dir):
    """The scheduler's run time of one thread (its schedstat, in ns), s."""
    with open(os.path.join(task_dir, "schedstat")) as f:
        return int(f.read().split()[0]) / 1e9


def cpu_seconds(pid, part="both"):
    """CPU time of the whole process (all its threads), s. "both": the sum of its threads'
    schedstat run times (ns): utime + stime count in clock ticks (10 ms), which over an 8 s window
    of a node at 1% is +-12% (bench/README.md). "user" / "system": utime / stime (ticks)."""
    if part == "both":
        total = 0.0
        task_dir = "/proc/%d/task" % pid
        for tid in os.listdir(task_dir):
            try:
                total += run_seconds(os.path.join(task_dir, tid))
            except OSError:  # a thread that just ended
                pass
        return total
    _, user, system = stat_times("/proc/%d/stat" % pid)
    return {"user": user, "system": system}[part]


def cpu_by_thread(pid):
    """{thread name: CPU seconds (schedstat)} of a process's threads (named threads: leg_control,
    leg_publish; roscpp's own threads and the main thread keep the process name)."""
    out = {}
    task_dir = "/proc/%d/task" % pid
    for tid in os.listdir(task_dir):
        try:
            name = stat_times(os.path.join(task_dir, tid, "stat"))[0]
            out[name] = out.get(name, 0.0) + run_seconds(os.path.join(task_dir, tid))
        except OSError:  # a thread that just ended
            pass
    return out


def parse_summary(line, where):
    match = SUMMARY.search(line)
    if match is None:
        raise RuntimeError("no loop statistics in %s" % where)
    return {k: float(v) for k, v in match.groupdict().items()}


def percentile(values, q):
    """The sample of rank ceil(q * n) (nearest rank)."""
    ordered = sorted(values)
    return ordered[min(len(ordered), max(1, math.ceil(q * len(ordered)))) - 1]


def ms(seconds):
    return "%.2f" % (1e3 * seconds)


class Bench:
    def __init__(self, leg_node, probe, out):
        self.leg_node, self.probe, self.out = leg_node, probe, out
        os.makedirs(out, exist_ok=True)
        self.env = dict(os.environ)
        self.env.setdefault("ROS_HOSTNAME", "localhost")
        self.env["ROS_MASTER_URI"] = "http://localhost:%d" % free_port()
        self.env["ROS_LOG_DIR"] = os.path.join(out, "ros_log")
        self.master = None
        self.nodes = []  # (namespace, Popen, log path)
        self.failed = False
        self.missed = False
        self.goals = []  # (what, target, measured, met or None, baseline) for the goal table

    # --- processes ---------------------------------------------------------------------------
    def start_master(self):
        log_file = open(os.path.join(self.out, "roscore.log"), "w")
        port = self.env["ROS_MASTER_URI"].rsplit(":", 1)[1]
        self.master = subprocess.Popen(["roscore", "-p", port], env=self.env, stdout=log_file,
                                       stderr=subprocess.STDOUT, start_new_session=True)
        proxy = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"])
        for _ in range(300):
            try:
                proxy.getSystemState("/node_bench")
                if self.lookup("/rosout"):
                    return
            except OSError:
                pass
            time.sleep(0.1)
        raise RuntimeError("roscore did not come up (see roscore.log)")

    def lookup(self, node):
        code, _, _ = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"]).lookupNode(
            "/node_bench", node)
        return code == 1

    def set_param(self, name, value):
        xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"]).setParam("/node_bench", name, value)

    def start_node(self, ns, params, tag, prefix=()):
        path = os.path.join(self.out, "leg_node.%s.log" % tag)
        # config/default.yaml first (as leg.launch does), then this run's own values.
        subprocess.run(["rosparam", "load", CONFIG, "%s/leg_node" % ns.rstrip("/")], env=self.env,
                       check=True)
        for name, value in params.items():  # on the master: exact types, no command-line parsing
            self.set_param("%s/leg_node/%s" % (ns.rstrip("/"), name), value)
        process = subprocess.Popen(list(prefix) + [self.leg_node, "__ns:=" + ns], env=self.env,
                                   stdout=open(path, "w"), stderr=subprocess.STDOUT)
        self.nodes.append((ns, process, path))
        for _ in range(300):
            if self.lookup("%s/leg_node" % ns.rstrip("/")) and self.has_service(ns):
                return process
            if process.poll() is not None:
                break
            time.sleep(0.1)
        raise RuntimeError("leg_node in %s did not start (see %s)" % (ns, path))

    def has_service(self, ns):
        _, _, state = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"]).getSystemState(
            "/node_bench")
        return any(name == "%s/leg/execute" % ns.rstrip("/") for name, _ in state[2])

    def stop_nodes(self):
        """SIGINT every node, wait, and return their parsed summary lines (dicts)."""
        for _, process, _ in self.nodes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        summaries = []
        for ns, process, path in self.nodes:
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            with open(path) as f:
                lines = [line for line in f if SUMMARY.search(line)]
            summary = parse_summary(lines[-1] if lines else "", path)
            summary["ns"] = ns
            summaries.append(summary)
        proxy = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"])
        for ns, _, _ in self.nodes:  # the next run in this namespace starts from its own values
            proxy.deleteParam("/node_bench", "%s/leg_node" % ns.rstrip("/"))
        self.nodes = []
        return summaries

    def stop_master(self):
        if self.master and self.master.poll() is None:
            os.killpg(self.master.pid, signal.SIGINT)
            try:
                self.master.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.master.pid, signal.SIGKILL)
        self.master = None

    def probe_run(self, args, tag, on_line=None, timeout=3600):
        """Runs node_probe; returns its last JSON object. on_line(obj) sees every JSON line."""
        err = open(os.path.join(self.out, "probe.%s.err" % tag), "w")
        process = subprocess.Popen([self.probe] + args, env=self.env, stdout=subprocess.PIPE,
                                   stderr=err, text=True)
        result = None
        watchdog = threading.Timer(timeout, process.kill)  # also a probe that prints nothing
        watchdog.start()
        try:
            with open(os.path.join(self.out, "probe.%s.json" % tag), "w") as raw:
                for line in process.stdout:
                    raw.write(line)
                    if not line.startswith("{"):  # roscpp's own INFO lines go to stdout too
                        continue
                    obj = json.loads(line)
                    if on_line:
                        on_line(obj, process.pid)
                    result = obj
        finally:
            watchdog.cancel()
        if process.wait() != 0 or result is None:
            raise RuntimeError("node_probe %s failed (see probe.%s.err)" % (" ".join(args), tag))
        return result

    # --- item 5 ----------------------------------------------------------------------------
    def node_params(self, rate, driver="yamabico_leg/KinematicSimulator", **extra):
        params = {"control_rate": float(rate), "status_rate": 50.0, "odom_rate": 50.0,
                  "publish_tf": True, "driver": driver}
        params.update(extra)
        return params

    def latency(self, trials):
        rows = []
        for driver, rate in (("yamabico_leg/JointTopicDriver", 100), ("yamabico_leg/JointTopicDriver",
                              1000), ("yamabico_leg/KinematicSimulator", 100)):
            short = driver.split("/")[1]
            tag = "latency.%s.%d" % (short, rate)
            log("latency: %s at %d Hz, %d commands" % (short, rate, trials))
            self.start_node("/", self.node_params(rate, driver), tag)
            try:
                result = self.probe_run(["latency", "/", str(trials), str(1.0 / rate)], tag)
            finally:
                self.stop_nodes()
            goal = 1.0 / rate + 1e-3
            for what, key in (("STARTED reply", "started"), ("first changed set-point",
                                                              "setpoint")):
                values = result[key]
                if not values:
                    continue
                met = percentile(values, 0.99) <= goal
                self.missed |= not met
                rows.append("| %s | %d | %s | %d | %s | %s | %s | %s | <= %s | %s |" % (
                    short, rate, what, len(values), ms(min(values)), ms(statistics.median(values)),
                    ms(percentile(values, 0.99)), ms(max(values)), ms(goal),
                    "yes" if met else "**no**"))
        print("Latency from publishing `leg/command_text` (one `gostraight ... and stop` with the "
              "robot idle, sent at a random phase of the control period) to its STARTED reply on "
              "`leg/reply` and to the first changed wheel set-point on the JointTopicDriver's "
              "command topic, as received by the probe (ms); status, odom and tf at 50 Hz. Judged on "
              "the 99th percentile: on this kernel (no real-time scheduling) a tick now and then "
              "starts a few ms late, which the max shows (the node's own statistics in its log "
              "say how late).")
        print()
        print("| driver | control Hz | to | commands | min | median | p99 | max | goal | met (p99) |")
        print("| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
        for row in rows:
            print(row)
        print()

    def cpu(self, seconds, windows):
        """CPU over `windows` back-to-back windows of `seconds` each; the median is judged (the
        cost of a wake-up on a shared virtual machine changes from minute to minute)."""
        rows = []
        baselines = [self.probe_run(["baseline", "100", "5"], "baseline.%d" % i)
                     for i in range(3)]
        base = sorted(b["cpu_seconds"] / b["wall_seconds"] for b in baselines)
        for rate, moving in ((100, False), (100, True), (1000, True)):
            tag = "cpu.%d.%s" % (rate, "moving" if moving else "idle")
            log("cpu: %d Hz, %s, %d x %.0f s" % (rate, "moving" if moving else "idle", windows,
                                                  seconds))
            node = self.start_node("/", self.node_params(rate), tag)
            marks, results = [], []

            def mark():
                marks.append((time.monotonic(), cpu_seconds(node.pid), cpu_by_thread(node.pid),
                              cpu_seconds(node.pid, "user")))

            def on_line(obj, probe_pid):
                if obj["mode"] in ("drive_window_open", "drive_window_closed"):
                    mark()
                elif obj["mode"] == "drive":
                    results.append(obj)

            try:
                if moving:
                    self.probe_run(["drive", str(seconds), str(windows), "/"], tag, on_line)
                else:
                    time.sleep(2.0)
                    for _ in range(windows):
                        mark()
                        time.sleep(seconds)
                        mark()
            finally:
                lifetime = self.stop_nodes()[0]
            shares, control, publish, others, user = [], [], [], [], []
            for (t0, c0, th0, u0), (t1, c1, th1, u1) in zip(marks[0::2], marks[1::2]):
                wall = t1 - t0
                shares.append((c1 - c0) / wall)
                user.append((u1 - u0) / wall)
                threads = {name: (th1.get(name, 0.0) - before) / wall
                           for name, before in th0.items()}
                control.append(threads.pop("leg_control", 0.0))
                publish.append(threads.pop("leg_publish", 0.0))
                others.append(sum(threads.values()))
            share = statistics.median(shares)
            goal = 0.02 if rate == 100 else None
            met = "-" if goal is None else ("yes" if share <= goal else "**no**")
            self.missed |= met == "**no**"
            rates = "-"
            if results:
                rates = "%.1f / %.1f / %.1f" % (
                    statistics.median(r["status_rate"][0] for r in results),
                    statistics.median(r["odom_rate"][0] for r in results),
                    statistics.median(r["tf_rate"] for r in results))
                loops = [parse_summary(r["loop_statistics"][0], "the probe's output")
                         for r in results]
                late = sum(int(loop["late_ticks"]) for loop in loops)
                duration = "%.3f / %.3f" % (statistics.median(l["dur_median"] for l in loops),
                                            max(l["dur_p99"] for l in loops))
            else:  # idle: the node's whole life
                late = int(lifetime["late_ticks"])
                duration = "%.3f / %.3f" % (lifetime["dur_median"], lifetime["dur_p99"])
            rows.append("| %d | %s | %d x %.0f | **%.2f%%** | %.2f-%.2f%% | %.2f%% | %.2f%% | %.2f%% "
                        "| %.2f%% | %s | %s | %s | %s | %d |" % (
                            rate, "moving" if moving else "idle", len(shares), seconds,
                            100 * share, 100 * min(shares), 100 * max(shares),
                            100 * statistics.median(user),
                            100 * statistics.median(control), 100 * statistics.median(publish),
                            100 * statistics.median(others), "<= 2%" if goal else "-", met,
                            rates, duration, late))
        print("CPU of `leg_node` (the run time of its threads, /proc/PID/task/*/schedstat) with the ideal simulator, status, odom "
              "and tf at 50 Hz and a subscriber on each; \"moving\": a queue of turns, straights "
              "and spins (a transient every 1-3 s, the predicted path redone at each command "
              "start). Several windows back to back: the median is judged, the range shown; \"user "
              "space\" is utime alone (this package's code and roscpp's), the rest is the "
              "kernel's (wake-ups, sockets). By thread (medians): `leg_control` (the control loop), `leg_publish` (serializes and "
              "hands the messages to roscpp), the others (roscpp's poll thread that writes to the "
              "sockets, its XML-RPC, rosout and spinner threads, main).")
        print()
        print("| control Hz | robot | windows x s | CPU, % of one core (median) | range | of it "
              "user space | leg_control | leg_publish | roscpp + main | goal | met | received "
              "status / odom / tf Hz | tick duration median / p99 ms | ticks > 1 period late |")
        print("| ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: "
              "| ---: | ---: |")
        for row in rows:
            print(row)
        print()
        print("What a wake-up costs here: a bare thread that only sleeps to 100 Hz deadlines (no "
              "ROS, `node_probe baseline`, 3 runs of 5 s) uses %.2f%% of a core (%.2f-%.2f%%) on "
              "this machine, a virtual machine where waking an idle CPU is expensive (%.0f us of "
              "CPU per wake-up). leg_node at 100 Hz wakes its control thread 100 times a second "
              "and, with three topics at 50 Hz, its publisher thread 50 times and roscpp's poll "
              "thread about 150 times (one per message sent)." % (
                  100 * statistics.median(base), 100 * base[0], 100 * base[-1],
                  1e4 * statistics.median(base)))
        print()

    # --- item 6 ----------------------------------------------------------------------------
    def realtime(self, factors, wall_target):
        rows = []
        self.set_param("/use_sim_time", True)
        try:
            for factor in factors:
                sim = min(2000.0, max(60.0, factor * wall_target))
                tag = "realtime.%g" % factor
                log("realtime_factor %g: %.0f simulated s" % (factor, sim))
                self.start_node("/", self.node_params(100, drive_clock=True,
                                                      realtime_factor=float(factor)), tag)
                try:
                    result = self.probe_run(["realtime", "/", str(sim)], tag)
                finally:
                    summary = self.stop_nodes()[0]
                achieved = result["sim_seconds"] / result["wall_seconds"]
                rows.append("| %g | %d | %.1f | %.2f | %.1f | %.3f | %d | %d |" % (
                    factor, result["commands"], result["sim_seconds"], result["wall_seconds"],
                    achieved, summary["dur_median"], summary["skipped"],
                    result["other_replies"]))
        finally:
            self.set_param("/use_sim_time", False)
        print("Simulated seconds per wall second of `leg_node` driving /clock (`use_sim_time`, "
              "`drive_clock`, `~realtime_factor`) at 100 Hz control with the ideal simulator, "
              "status and odom at 50 Hz: a queue of straights and half turns, from the stamp of its "
              "first STARTED reply to that of its last TERMINATED one, over the wall time between "
              "their arrivals. When a tick takes longer than the factor allows, the node slows its "
              "clock rather than skipping ticks.")
        print()
        print("| realtime_factor | commands | simulated s | wall s | simulated s per wall s | "
              "tick median ms | skipped ticks | replies other than ACCEPTED/STARTED/TERMINATED |")
        print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        for row in rows:
            print(row)
        print()

    # --- item 7 ----------------------------------------------------------------------------
    def scale(self, robots, seconds):
        namespaces = ["/robot%02d" % i for i in range(robots)]
        log("scale: starting %d leg_nodes at 100 Hz" % robots)
        processes = []
        for ns in namespaces:
            name = ns.strip("/")
            processes.append(self.start_node(ns, self.node_params(
                100, odom_frame=name + "/odom", base_frame=name + "/base_link"), "scale." + name))
        window = {}
        # roscore's children (roslaunch starts each in a session of its own).
        master_pids = [int(p) for p in subprocess.run(
            ["pgrep", "-f", "-P", str(self.master.pid), "rosmaster|rosout"],
            capture_output=True, text=True).stdout.split()]

        def on_line(obj, probe_pid):
            key = {"drive_window_open": "0", "drive_window_closed": "1"}.get(obj["mode"])
            if key:
                window["t" + key] = time.monotonic()
                window["n" + key] = [cpu_seconds(p.pid) for p in processes]
                window["m" + key] = sum(cpu_seconds(p) for p in master_pids)
                window["p" + key] = cpu_seconds(probe_pid)

        log("scale: all moving for %.0f s" % seconds)
        try:
            result = self.probe_run(["drive", str(seconds), "1"] + namespaces, "scale", on_line)
        finally:
            self.stop_nodes()
        summaries = [parse_summary(line, "the probe's output")
                     for line in result["loop_statistics"]]
        for ns, summary in zip(namespaces, summaries):
            summary["ns"] = ns
        wall = window["t1"] - window["t0"]
        shares = [(b - a) / wall for a, b in zip(window["n0"], window["n1"])]
        print("%d `leg_node`s in %d namespaces under one master at 100 Hz on this %d-core machine, "
              "all moving at once (ideal simulator, status, odom and tf at 50 Hz, one probe "
              "subscribed to all of it) for %.0f s. Per node, over that window: CPU; and from the "
              "node's own loop statistics (its `~loop_statistics` service): how late each tick "
              "started after its scheduled instant, the ticks started more than a period "
              "(10 ms) late and the ticks skipped (a tick more than 5 periods late)." % (
                  robots, robots, os.cpu_count(), wall))
        print()
        print("| robot | CPU, % of one core | ticks | tick start late: median / p99 / p99.9 / max ms"
              " | ticks > 1 period late | skipped | received status / odom Hz | kept its period |")
        print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
        kept_all = True
        for i, (share, summary) in enumerate(zip(shares, summaries)):
            kept = summary["skipped"] == 0 and summary["late_p999"] < 10.0
            kept_all &= kept
            print("| %s | %.2f%% | %d | %.3f / %.3f / %.3f / %.3f | %d | %d | %.1f / %.1f | %s |" % (
                summary["ns"], 100 * share, summary["ticks"], summary["late_median"],
                summary["late_p99"], summary["late_p999"], summary["late_max"],
                summary["late_ticks"], summary["skipped"], result["status_rate"][i],
                result["odom_rate"][i], "yes" if kept else "**no**"))
        self.missed |= not kept_all
        print()
        total = sum(shares)
        print("- All %d nodes: %.1f%% of one core in all (%.2f%% each on average) of the %d cores' "
              "%d%%; the master (rosmaster + rosout, %d processes) %.2f%%, the probe %.1f%%." % (
                  robots, 100 * total, 100 * total / robots, os.cpu_count(), 100 * os.cpu_count(),
                  len(master_pids), 100 * (window["m1"] - window["m0"]) / wall,
                  100 * (window["p1"] - window["p0"]) / wall))
        print("- Every node kept its control period (no tick skipped, 99.9%% of the ticks started "
              "less than a period late): %s." % ("yes" if kept_all else "**no**"))
        print("- tf messages received by the probe: %.0f per second (%d robots x 50 Hz = %d)." % (
            result["tf_rate"], robots, 50 * robots))
        print()

    # --- items 8 and 9 (issue 12) -----------------------------------------------------------
    def machine(self):
        """One line: the machine and its load now (the runs of items 8 and 9 are judged on ratios
        measured in the same run, as this shared machine's speed changes from minute to minute)."""
        model = "?"
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
        with open("/proc/loadavg") as f:
            load = " ".join(f.read().split()[:3])
        return "`nproc` %d, %s, load average %s" % (os.cpu_count(), model, load)

    def set_node_params(self, ns, params):
        """config/default.yaml and `params` as NS/leg_node's private parameters, in one call."""
        with open(CONFIG) as f:
            values = yaml.safe_load(f)
        values.update(params)
        self.set_param("%s/leg_node" % ns.rstrip("/"), values)

    def spawn(self, argv, ns, tag):
        path = os.path.join(self.out, "%s.log" % tag)
        process = subprocess.Popen(argv + ["__ns:=" + ns], env=self.env, stdout=open(path, "w"),
                                   stderr=subprocess.STDOUT)
        self.nodes.append((ns, process, path))
        return process

    def wait_up(self, namespaces, timeout=600):
        """Until every NS/leg/execute service is registered."""
        wanted = set("%s/leg/execute" % ns.rstrip("/") for ns in namespaces)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            _, _, state = xmlrpc.client.ServerProxy(self.env["ROS_MASTER_URI"]).getSystemState(
                "/node_bench")
            if wanted <= set(name for name, _ in state[2]):
                return
            for _, process, path in self.nodes:
                if process.poll() is not None:
                    raise RuntimeError("%s ended early (see %s)" % (process.args[0], path))
            time.sleep(0.5)
        raise RuntimeError("not all of %d nodes came up in %d s" % (len(wanted), timeout))

    def compare_bare(self, bare, seconds, windows, trials):
        """leg_node in /leg and the bare node in /bare at once, the same parameters: CPU over the
        same windows, then the latency of both at once (two probes)."""
        params = {"control_rate": 100.0, "status_rate": 20.0, "odom_rate": 50.0,
                  "publish_tf": True, "driver": "yamabico_leg/KinematicSimulator",
                  "odom_frame": "odom", "base_frame": "base_link"}
        results = {}
        machine = self.machine()

        def start_both(tag):
            for ns, executable, frame in (("/leg", self.leg_node, "leg"),
                                          ("/bare", bare, "bare")):
                p = dict(params, odom_frame=frame + "/odom", base_frame=frame + "/base_link")
                self.set_node_params(ns, p)
                results[ns] = {"process": self.spawn([executable], ns,
                                                     tag + ns.replace("/", "."))}
            self.wait_up(["/leg", "/bare"])

        start_both("compare")
        log("compare: leg_node and bare_node side by side, %d x %.0f s moving" % (windows, seconds))
        marks = []

        def on_line(obj, probe_pid):
            if obj["mode"] in ("drive_window_open", "drive_window_closed"):
                marks.append((time.monotonic(), {ns: cpu_seconds(r["process"].pid)
                                                 for ns, r in results.items()}))

        drive = self.probe_run(["drive", str(seconds), str(windows), "/leg", "/bare"], "compare",
                               on_line)
        shares = {"/leg": [], "/bare": []}
        for (t0, c0), (t1, c1) in zip(marks[0::2], marks[1::2]):
            for ns in shares:
                shares[ns].append((c1[ns] - c0[ns]) / (t1 - t0))
        ratios = [a / b for a, b in zip(shares["/leg"], shares["/bare"]) if b > 0]
        self.stop_all_quietly()  # the next part needs idle robots: both start again
        start_both("compare.latency")
        log("compare: latency, %d commands to each at once" % trials)
        latency = {}
        threads = []
        errors = []

        def run_latency(ns):
            try:
                latency[ns] = self.probe_run(["latency", ns, str(trials), "0.01"],
                                             "compare.latency" + ns.replace("/", "."))["started"]
            except RuntimeError as e:
                errors.append(str(e))

        for ns in ("/leg", "/bare"):
            threads.append(threading.Thread(target=run_latency, args=(ns,)))
            threads[-1].start()
        for t in threads:
            t.join()
        self.stop_all_quietly()
        if errors:
            raise RuntimeError("; ".join(errors))
        # Per window of latency too: the trials in order, split in `windows` parts.
        def chunks(values):
            n = max(1, len(values) // windows)
            return [values[i:i + n] for i in range(0, n * windows, n) if values[i:i + n]]

        leg_p99 = percentile(latency["/leg"], 0.99)
        bare_p99 = percentile(latency["/bare"], 0.99)
        cpu_ratio = statistics.median(ratios)
        cpu_met = cpu_ratio <= 1.2
        lat_goal = bare_p99 + 0.01
        lat_met = leg_p99 <= lat_goal
        self.missed |= not (cpu_met and lat_met)
        self.goals.append(("8. leg_node CPU / bare roscpp node CPU (100 Hz, moving)", "<= 1.2",
                           "%.2f" % cpu_ratio, cpu_met, "bench/bare_node.cpp, same windows"))
        self.goals.append(("8. `leg/command_text` -> STARTED p99", "<= bare echo p99 + 10 ms = %s ms"
                           % ms(lat_goal), "%s ms" % ms(leg_p99), lat_met,
                           "bare node's echo p99 %s ms, same run" % ms(bare_p99)))
        print("Machine: %s at the start; load average at the end %s." % (
            machine, self.machine().rsplit("load average ", 1)[1]))
        print()
        print("`leg_node` (ideal simulator) in /leg and the bare roscpp node `bench/bare_node.cpp` "
              "in /bare (a 100 Hz timer thread, odom + tf at 50 Hz, leg/status at 20 Hz, the same "
              "messages, `leg/command_text` echoed at once as ACCEPTED, STARTED, TERMINATED "
              "replies), both running at once: the probe drives both (a queue of motion commands "
              "each) over %d windows of %.0f s and the CPU time of each process (its threads' schedstat run times) is "
              "taken over the same windows; then one probe per node sends %d commands at random "
              "phases, both at once. Only the ratios mean something on this shared machine." % (
                  windows, seconds, trials))
        print()
        print("| what | leg_node | bare node | ratio leg / bare | goal | met |")
        print("| --- | ---: | ---: | ---: | ---: | --- |")
        print("| CPU, %% of one core: median of %d windows (range) | %.2f%% (%.2f-%.2f%%) | "
              "%.2f%% (%.2f-%.2f%%) | %.2f (%.2f-%.2f) | <= 1.2 | %s |" % (
                  len(ratios), 100 * statistics.median(shares["/leg"]),
                  100 * min(shares["/leg"]), 100 * max(shares["/leg"]),
                  100 * statistics.median(shares["/bare"]), 100 * min(shares["/bare"]),
                  100 * max(shares["/bare"]), cpu_ratio, min(ratios), max(ratios),
                  "yes" if cpu_met else "**no**"))
        leg_chunks = [percentile(c, 0.99) for c in chunks(latency["/leg"])]
        bare_chunks = [percentile(c, 0.99) for c in chunks(latency["/bare"])]
        print("| command_text -> STARTED (bare: echo), ms: p99 of %d (p99 of %d parts: median, "
              "range) | %s (%s, %s-%s) | %s (%s, %s-%s) | - | <= bare p99 + 10 ms = %s | %s |" % (
                  len(latency["/leg"]), len(leg_chunks), ms(leg_p99),
                  ms(statistics.median(leg_chunks)), ms(min(leg_chunks)), ms(max(leg_chunks)),
                  ms(bare_p99), ms(statistics.median(bare_chunks)), ms(min(bare_chunks)),
                  ms(max(bare_chunks)), ms(lat_goal), "yes" if lat_met else "**no**"))
        print("| command_text -> STARTED, ms: median / max | %s / %s | %s / %s | - | - | - |" % (
            ms(statistics.median(latency["/leg"])), ms(max(latency["/leg"])),
            ms(statistics.median(latency["/bare"])), ms(max(latency["/bare"]))))
        loops = [parse_summary(line, "the probe's output") for line in
                 drive["loop_statistics"]]
        print("| last window: ticks, skipped, tick start late p99.9 ms | %d, %d, %.3f | %d, %d, "
              "%.3f | - | - | - |" % (loops[0]["ticks"], loops[0]["skipped"],
                                      loops[0]["late_p999"], loops[1]["ticks"],
                                      loops[1]["skipped"], loops[1]["late_p999"]))
        print()

    def fleet(self, robots, seconds, windows):
        """`robots` robots as LegNodelets in one manager, then as leg_node processes, the same
        parameters, each all moving for `windows` windows of `seconds`."""
        namespaces = ["/robot%02d" % i for i in range(robots)]
        for ns in namespaces:
            name = ns.strip("/")
            self.set_node_params(ns, {"control_rate": 100.0, "status_rate": 20.0,
                                      "odom_rate": 50.0, "publish_tf": True,
                                      "driver": "yamabico_leg/KinematicSimulator",
                                      "odom_frame": name + "/odom",
                                      "base_frame": name + "/base_link"})
        rows, failures, idle = {}, {}, {}
        machine = self.machine()
        for kind in ("nodelet", "process"):
            log("fleet: %d robots, %s" % (robots, "nodelets in one manager" if kind == "nodelet" else "processes"))
            started = time.monotonic()
            if kind == "nodelet":
                manager = self.spawn([NODELET_MANAGER, "manager", "__name:=leg_manager"], "/",
                                     "fleet.manager")
                self.probe_run(["load", "/leg_manager", "yamabico_leg/LegNodelet"] + namespaces,
                               "fleet.load")
                pids = [manager.pid]
            else:
                pids = [self.spawn([self.leg_node], ns, "fleet.%s" % ns.strip("/")).pid
                        for ns in namespaces]
            self.wait_up(namespaces)
            up = time.monotonic() - started
            marks = []
            master_pids = [int(p) for p in subprocess.run(
                ["pgrep", "-f", "-P", str(self.master.pid), "rosmaster|rosout"],
                capture_output=True, text=True).stdout.split()]

            # At rest with no client first (one window, after the registrations settled): the
            # CPU per robot that is there whether or not anyone drives them.
            time.sleep(5.0)
            t0, c0, m0 = (time.monotonic(), sum(cpu_seconds(p) for p in pids),
                          sum(cpu_seconds(p) for p in master_pids))
            time.sleep(seconds)
            t1, c1, m1 = (time.monotonic(), sum(cpu_seconds(p) for p in pids),
                          sum(cpu_seconds(p) for p in master_pids))
            idle[kind] = ((c1 - c0) / (t1 - t0) / robots, (m1 - m0) / (t1 - t0))
            log("fleet: %s at rest: %.2f%% of a core per robot, master %.1f%%" % (
                kind, 100 * idle[kind][0], 100 * idle[kind][1]))

            def on_line(obj, probe_pid):
                if obj["mode"] in ("drive_window_open", "drive_window_closed"):
                    marks.append((time.monotonic(), sum(cpu_seconds(p) for p in pids),
                                  sum(cpu_seconds(p) for p in master_pids),
                                  cpu_seconds(probe_pid)))

            log("fleet: all %d moving, %d x %.0f s" % (robots, windows, seconds))
            drives = []
            before = (time.monotonic(), sum(cpu_seconds(p) for p in pids))
            try:
                self.probe_run(["drive", str(seconds), str(windows)] + namespaces,
                               "fleet." + kind, lambda obj, pid: (
                                   on_line(obj, pid),
                                   drives.append(obj) if obj["mode"] == "drive" else None),
                               timeout=300 if kind == "process" else 900)
            except RuntimeError as e:
                with open(os.path.join(self.out, "probe.fleet.%s.err" % kind)) as f:
                    why = f.read().strip().splitlines()
                failures[kind] = "`node_probe drive` did not finish in %d s (%s)" % (
                    300 if kind == "process" else 900,
                    why[-1] if why else "stopped: it had not yet connected to every robot's "
                    "topics, so no window was measured")
                log("fleet: %s" % failures[kind])
                after = (time.monotonic(), sum(cpu_seconds(p) for p in pids))
                failures[kind] += (
                    "; meanwhile (the robots idle, waiting for the probe) they used %.1f%% of "
                    "one core in all (%.2f%% each) over %.0f s" % (
                        100 * (after[1] - before[1]) / (after[0] - before[0]),
                        100 * (after[1] - before[1]) / (after[0] - before[0]) / robots,
                        after[0] - before[0]))
            finally:
                if kind == "nodelet":
                    try:
                        self.probe_run(["unload", "/leg_manager"] + namespaces, "fleet.unload")
                    except RuntimeError as e:
                        log("fleet: %s" % e)
                logs = [path for _, _, path in self.nodes] if kind == "process" else []
                self.stop_all_quietly()
            if kind in failures and logs:  # their own lifetime statistics, from their logs
                lives = []
                for path in logs:
                    with open(path) as f:
                        lines = [line for line in f if SUMMARY.search(line)]
                    if lines:
                        lives.append(parse_summary(lines[-1], path))
                if lives:
                    failures[kind] += (
                        "; their own loop statistics over their lives (%d of %d logged them): "
                        "%d of %d ticks skipped, tick start late p99.9 median %.1f ms, worst "
                        "%.1f ms" % (len(lives), robots, sum(int(l["skipped"]) for l in lives),
                                     sum(int(l["ticks"]) for l in lives),
                                     statistics.median(l["late_p999"] for l in lives),
                                     max(l["late_p999"] for l in lives)))
            if kind in failures or not drives:
                failures.setdefault(kind, "no window measured")
                rows[kind] = None
                continue
            per_robot, master, probe = [], [], []
            for (t0, c0, m0, p0), (t1, c1, m1, p1) in zip(marks[0::2], marks[1::2]):
                per_robot.append((c1 - c0) / (t1 - t0) / robots)
                master.append((m1 - m0) / (t1 - t0))
                probe.append((p1 - p0) / (t1 - t0))
            loops = [parse_summary(line, "the probe's output")
                     for d in drives for line in d["loop_statistics"]]
            status_rates = [r for d in drives for r in d["status_rate"]]
            odom_rates = [r for d in drives for r in d["odom_rate"]]
            rows[kind] = {
                "up": up, "cpu": per_robot, "master": master, "probe": probe,
                "skipped": sum(int(l["skipped"]) for l in loops),
                "late_ticks": sum(int(l["late_ticks"]) for l in loops),
                "ticks": sum(int(l["ticks"]) for l in loops),
                "p999": [l["late_p999"] for l in loops],
                "p999_windows": [max(parse_summary(line, "the probe's output")["late_p999"]
                                     for line in d["loop_statistics"]) for d in drives],
                "p99": [l["late_p99"] for l in loops],
                "max": max(l["late_max"] for l in loops),
                "status": (min(status_rates), statistics.median(status_rates)),
                "odom": (min(odom_rates), statistics.median(odom_rates)),
                "tf": statistics.median(d["tf_rate"] for d in drives),
            }
        n, p = rows["nodelet"], rows["process"]
        failed = failures.get("process", "")
        if n is None:
            raise RuntimeError("the nodelet run failed: %s" % failures.get("nodelet"))
        skipped_met = n["skipped"] == 0
        late_met = max(n["p999"]) < 10.0
        ratio = statistics.median(n["cpu"]) / statistics.median(p["cpu"]) if p else None
        idle_ratio = (idle["nodelet"][0] / idle["process"][0]
                      if "process" in idle and idle["process"][0] > 0 else None)
        self.missed |= not (skipped_met and late_met)
        baseline = "%d leg_node processes, same run%s" % (
            robots, "" if p else " (they could not be driven: item 9)")
        self.goals.append(("9. %d LegNodelets, one manager: skipped ticks" % robots, "0",
                           "%d (processes: %s)" % (n["skipped"], p["skipped"] if p else "n/a"),
                           skipped_met, baseline))
        self.goals.append(("9. %d LegNodelets: tick start late p99.9, worst robot-window" % robots,
                           "< 10 ms (one period)", "%.3f ms, median %.3f (processes: %s)" % (
                               max(n["p999"]), statistics.median(n["p999"]),
                               "%.3f ms" % max(p["p999"]) if p else "n/a"), late_met, baseline))
        self.goals.append(("9. %d LegNodelets: CPU per robot / leg_node process's" % robots, "-",
                           "at rest %s; moving %s" % (
                               "%.2f" % idle_ratio if idle_ratio else "n/a",
                               "%.2f" % ratio if ratio else "n/a"), None,
                           "%d leg_node processes, same run%s" % (
                               robots, "" if p else " (at rest only: moving, they could not be "
                               "driven)")))
        print("Machine: %s at the start; load average at the end %s." % (
            machine, self.machine().rsplit("load average ", 1)[1]))
        print()
        print("%d robots in %d namespaces under one master, 100 Hz control, ideal simulator, "
              "status 20 Hz, odom and tf 50 Hz, all moving (one probe, `node_probe drive`, keeps a "
              "queue of motion commands in every robot and subscribes to leg/reply, leg/status, "
              "odom of each and /tf) for %d windows of %.0f s, after one window at rest with no client: first as `yamabico_leg/LegNodelet`s "
              "in one nodelet manager (`node_probe load`: the manager's load_nodelet service), "
              "then as %d `leg_node` processes, in the same run. Loop figures from each robot's "
              "`~loop_statistics` per window (all windows, all robots); CPU: the run time (schedstat) of the "
              "manager, or of all the processes, over each window, divided by %d." % (
                  robots, robots, windows, seconds, robots, robots))
        if failed:
            print()
            print("The %d processes: %s." % (robots, failed))
        print()
        print("| what | LegNodelets, one manager | leg_node processes | nodelet / process |")
        print("| --- | ---: | ---: | ---: |")

        def rng(values, scale=1.0, fmt="%.2f"):
            return (fmt + " (" + fmt + "-" + fmt + ")") % (
                scale * statistics.median(values), scale * min(values), scale * max(values))

        def row(what, f, ratio_text="-"):
            print("| %s | %s | %s | %s |" % (what, f(n), f(p) if p else "n/a", ratio_text))

        print("| CPU per robot at rest, no client (one window of %.0f s), %% of one core | %.2f | "
              "%s | %s |" % (seconds, 100 * idle["nodelet"][0],
                             "%.2f" % (100 * idle["process"][0]) if "process" in idle else "n/a",
                             "%.2f" % idle_ratio if idle_ratio else "n/a"))
        print("| master (rosmaster + rosout) at rest, %% of one core | %.1f | %s | - |" % (
            100 * idle["nodelet"][1],
            "%.1f" % (100 * idle["process"][1]) if "process" in idle else "n/a"))
        row("CPU per robot moving, %% of one core: median of %d windows (range)" % len(n["cpu"]),
            lambda r: rng(r["cpu"], 100), "%.2f" % ratio if ratio else "n/a")
        row("all robots, %% of one core (of %d%%)" % (100 * os.cpu_count()),
            lambda r: "%.1f%%" % (100 * robots * statistics.median(r["cpu"])))
        row("skipped ticks (goal 0)", lambda r: "%d of %d" % (r["skipped"], r["ticks"]))
        row("ticks started more than a period late", lambda r: "%d" % r["late_ticks"])
        row("tick start late p99.9, ms: median robot-window (worst) (goal < 10)",
            lambda r: "%.3f (%.3f)" % (statistics.median(r["p999"]), max(r["p999"])))
        row("tick start late p99.9, ms: worst robot, per window",
            lambda r: " / ".join("%.3f" % w for w in r["p999_windows"]))
        row("tick start late p99, ms: median (worst); max of all",
            lambda r: "%.3f (%.3f); %.1f" % (statistics.median(r["p99"]), max(r["p99"]),
                                             r["max"]))
        row("received leg/status Hz (goal 20): worst / median robot",
            lambda r: "%.1f / %.1f" % r["status"])
        row("received odom Hz (goal 50): worst / median robot",
            lambda r: "%.1f / %.1f" % r["odom"])
        row("received /tf transforms per s (goal %d)" % (50 * robots),
            lambda r: "%.0f" % r["tf"])
        row("master (rosmaster + rosout), % of one core", lambda r: rng(r["master"], 100))
        row("the probe, % of one core", lambda r: rng(r["probe"], 100))
        row("all %d up (load or start)" % robots, lambda r: "%.0f s" % r["up"])
        print()

    def stop_all_quietly(self):
        """SIGINT everything started with spawn() (no summary lines parsed) and wait."""
        for _, process, _ in self.nodes:
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        for _, process, _ in self.nodes:
            try:
                process.wait(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        self.nodes = []

    def goal_table(self):
        print("| goal (issue 12) | target | measured | met | baseline, same run |")
        print("| --- | --- | --- | --- | --- |")
        for what, target, measured, met, baseline in self.goals:
            print("| %s | %s | %s | %s | %s |" % (
                what, target, measured, "-" if met is None else ("yes" if met else "**no**"),
                baseline))
        print()


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    quick = "--quick" in sys.argv
    options = dict(a[2:].split("=", 1) for a in sys.argv[1:] if a.startswith("--") and "=" in a)
    only = options["only"].split(",") if "only" in options else None
    robots = int(options.get("robots", "100"))
    if len(args) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    bench = Bench(*args)
    status = 0
    # Each item's tables go to stdout and to OUT_DIR/node_ITEM.md (bench/run files them in order).
    sections = [
        ("5", "5. Node latency and CPU",
         lambda: (bench.latency(20 if quick else 100),
                  bench.cpu(*((4.0, 2) if quick else (8.0, 5))))),
        ("6", "6. Simulated time: leg_node with realtime_factor",
         lambda: bench.realtime([10, 1e6] if quick else [10, 100, 1000, 1e6], 5.0)),
        ("7", "7. Scale: 20 robots",
         lambda: bench.scale(20, 5.0 if quick else 30.0)),
    ]
    if "bare" in options:
        sections.append(("8", "8. leg_node against a bare roscpp node",
                         lambda: bench.compare_bare(options["bare"], *((4.0, 3, 30) if quick
                                                                       else (8.0, 10, 200)))))
    if "--nodelet" in sys.argv:
        sections.append(("9", "9. %d robots: LegNodelets in one manager against processes" %
                         robots, lambda: bench.fleet(robots, *((4.0, 2) if quick else
                                                               (10.0, 3)))))
    if only is not None:
        sections = [s for s in sections if s[0] in only]
    try:
        bench.start_master()
        for item, title, run in sections:
            text = io.StringIO()
            try:
                with contextlib.redirect_stdout(text):
                    run()
            finally:
                with open(os.path.join(bench.out, "node_%s.md" % item), "w") as f:
                    f.write(text.getvalue())
                print("## " + title + "\n")
                print(text.getvalue(), flush=True)
    except (RuntimeError, OSError, ValueError, KeyError) as e:
        log("failed: %s" % e)
        print("\n(node benchmark failed: %s)" % e)
        with open(os.path.join(bench.out, "node_failure.md"), "w") as f:
            f.write("(node benchmark failed: %s)\n" % e)
        status = 2
    finally:
        try:
            bench.stop_nodes()
        except RuntimeError:
            pass
        bench.stop_master()
        if bench.goals:  # items 8 and 9: the README's benchmark table
            text = io.StringIO()
            with contextlib.redirect_stdout(text):
                bench.goal_table()
            with open(os.path.join(bench.out, "node_goals.md"), "w") as f:
                f.write(text.getvalue())
            print("## Goals of items 8 and 9\n")
            print(text.getvalue(), flush=True)
    return status or (1 if bench.missed else 0)


if __name__ == "__main__":
    sys.exit(main())

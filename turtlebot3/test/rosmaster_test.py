#!/usr/bin/env python3
"""The ROS integration test (ctest label `ros`): a real rosmaster on a free loopback port, the
simulator and one cuvtrack_node per robot of the scenario, on simulated time.

Checks: the simulator finishes every epoch (lockstep, no timeout); every node logged every
epoch with zero decode/encode errors and no rejected tick; cuvtrack_ros_check finds the team's
PHD bitwise equal to a centralized filter on the scans the robots used, no ball overlap or
contact, and the mean OSPA within the tolerance of the virtual-network run; SIGINT shuts every
process down cleanly (exit 0) and no process of the run is left behind.
"""
import argparse
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import time
import xmlrpc.client


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_master(uri, timeout):
    end = time.monotonic() + timeout
    master = xmlrpc.client.ServerProxy(uri)
    while time.monotonic() < end:
        try:
            code, _, _ = master.getSystemState("/rosmaster_test")
            if code == 1:
                return master
        except OSError:
            pass
        time.sleep(0.05)
    raise RuntimeError("rosmaster did not come up on " + uri)


def group_alive(pgid):
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False


def stop(proc, name, failures, sig=signal.SIGINT, timeout=15.0):
    """Stops a process by signal; a clean stop is exit status 0 within the timeout."""
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        code = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        failures.append(f"{name} ignored SIGINT for {timeout} s")
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        return
    if code != 0:
        failures.append(f"{name} exited with status {code}")


def counters(path):
    with open(path) as f:
        lines = [l for l in f if l.startswith("counters ")]
    if not lines:
        return None
    words = lines[-1].split()
    return {words[k]: int(words[k + 1]) for k in range(1, len(words) - 1, 2)}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True, help="directory of cuvtrack_node, cuvtrack_sim_node, cuvtrack_ros_check")
    p.add_argument("--scenario", required=True)
    p.add_argument("--duration", type=float, default=60.0)
    p.add_argument("--robots", type=int, default=4)
    p.add_argument("--ospa-tolerance", type=float, default=0.5)
    p.add_argument("--keep", action="store_true", help="keep the logs")
    args = p.parse_args()

    start = time.monotonic()
    work = tempfile.mkdtemp(prefix="cuvtrack_ros_")
    port = free_port()
    uri = f"http://127.0.0.1:{port}/"
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_IP="127.0.0.1", ROS_HOME=work, ROS_LOG_DIR=work)
    env.pop("ROS_HOSTNAME", None)
    failures = []
    procs = []

    def launch(name, cmd):
        out = open(os.path.join(work, name + ".out"), "w")
        proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        procs.append((name, proc))
        return proc

    master = launch("rosmaster", ["rosmaster", "--core", "-p", str(port)])
    nodes = []
    sim = None
    try:
        api = wait_for_master(uri, 20.0)
        api.setParam("/rosmaster_test", "/use_sim_time", True)
        for k in range(args.robots):
            nodes.append(launch(f"robot_{k}", [
                os.path.join(args.bin, "cuvtrack_node"), f"__ns:=/tb3_{k}", "__name:=cuvtrack",
                f"_scenario:={args.scenario}", f"_robot_id:={k}", f"_log:={os.path.join(work, f'robot_{k}.log')}"]))
        sim = launch("sim", [
            os.path.join(args.bin, "cuvtrack_sim_node"), "__name:=cuvtrack_sim", f"_scenario:={args.scenario}",
            f"_duration:={args.duration}", f"_log:={os.path.join(work, 'world.log')}", "_epoch_timeout:=20.0"])
        try:
            code = sim.wait(timeout=150.0)
            if code != 0:
                failures.append(f"cuvtrack_sim_node exited with status {code}")
        except subprocess.TimeoutExpired:
            failures.append("cuvtrack_sim_node did not finish within 150 s")
        sim_wall = time.monotonic() - start
    finally:
        if sim is not None:
            stop(sim, "cuvtrack_sim_node", failures)
        for k, node in enumerate(nodes):
            stop(node, f"cuvtrack_node {k}", failures)
        stop(master, "rosmaster", failures)
        for name, proc in procs:
            if group_alive(proc.pid):
                failures.append(f"{name}: processes left behind")
                os.killpg(proc.pid, signal.SIGKILL)

    steps = int(round(args.duration))  # the scenario's Δt is 1 s
    for k in range(args.robots):
        c = counters(os.path.join(work, f"robot_{k}.log"))
        if c is None:
            failures.append(f"robot {k} logged no counters (no clean shutdown)")
            continue
        print(f"robot {k}: {c}")
        for key in ("decode_errors", "encode_errors", "agent_errors", "bad_ticks", "bad_poses"):
            if c.get(key, -1) != 0:
                failures.append(f"robot {k}: {key} = {c.get(key)}")
        if c.get("epochs", 0) != steps + 1:
            failures.append(f"robot {k} finished {c.get('epochs')} epochs, not {steps + 1}")
    check = subprocess.run(
        [os.path.join(args.bin, "cuvtrack_ros_check"), args.scenario, str(steps), str(args.ospa_tolerance),
         os.path.join(work, "world.log")] + [os.path.join(work, f"robot_{k}.log") for k in range(args.robots)],
        capture_output=True, text=True)
    print(check.stdout.strip())
    if check.returncode != 0:
        failures.append("cuvtrack_ros_check failed: " + (check.stdout + check.stderr).strip())
    print(f"wall: simulation {sim_wall:.1f} s, total {time.monotonic() - start:.1f} s; logs in {work}")
    if failures:
        for f in failures:
            print("FAIL:", f)
        for name, _ in procs:
            path = os.path.join(work, name + ".out")
            with open(path) as f:
                tail = f.read()[-1500:]
            print(f"--- {name} output (tail) ---\n{tail}")
        return 1
    if not args.keep:
        subprocess.run(["rm", "-rf", work])
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())

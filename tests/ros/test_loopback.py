"""No ROS 2 packet leaves the loopback: the node's system calls, traced.

The node runs as ``python -m hybridnav.ros.node`` under ``strace -f`` with the
environment tests/ros/conftest.py sets (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, a
test-only ROS_DOMAIN_ID), while this process talks to it (so discovery and data flow
both happen).  Every destination of its ``sendto``/``sendmsg``/``connect`` calls must be
127.0.0.0/8 (or ::1), and it must join no multicast group.  Skipped without strace or
when the machine does not allow tracing.
"""

from __future__ import annotations

import ipaddress
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

try:
    import rclpy
    from std_msgs.msg import String
except ImportError as e:
    pytest.skip(
        f"the 'ros' extra is not installed (pip install 'hybridnav[ros]'): {e}",
        allow_module_level=True,
    )

_CALL = re.compile(r"\b(sendto|sendmsg|sendmmsg|connect)\(")
_V4 = re.compile(r'inet_addr\("([0-9.]+)"\)')
_V6 = re.compile(r'inet_pton\(AF_INET6, "([0-9a-fA-F:.]+)"')


def destinations(trace: str) -> tuple[list[str], int]:
    """The IP destinations of the traced send/connect calls, and the number of
    multicast group joins (IP_ADD_MEMBERSHIP / IPV6_ADD_MEMBERSHIP)."""
    dests: list[str] = []
    joins = 0
    for line in trace.splitlines():
        if "ADD_MEMBERSHIP" in line:
            joins += 1
        if not _CALL.search(line) or "AF_NETLINK" in line or "AF_UNIX" in line:
            continue
        dests += _V4.findall(line) + _V6.findall(line)
    return dests, joins


def test_the_trace_parser_sees_a_network_destination():
    """The checker itself: a multicast send and a join are seen (not a vacuous parse)."""
    line = ('123 sendmsg(15, {msg_name={sa_family=AF_INET, sin_port=htons(7400), '
            'sin_addr=inet_addr("239.255.0.1")}, msg_namelen=16}, 0) = 56\n'
            '123 setsockopt(12, SOL_IP, IP_ADD_MEMBERSHIP, {imr_multiaddr=inet_addr('
            '"239.255.0.1")}, 12) = 0\n')
    dests, joins = destinations(line)
    assert dests == ["239.255.0.1"] and joins == 1
    assert not ipaddress.ip_address(dests[0]).is_loopback


def _children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(p) for p in text.split()]


def test_the_node_sends_to_the_loopback_only(tmp_path: Path):
    strace = shutil.which("strace")
    if strace is None:
        pytest.skip("strace is not installed: cannot trace the node's packets")
    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    out = tmp_path / "trace.txt"
    proc = subprocess.Popen(
        [strace, "-f", "-qq", "-e", "trace=sendto,sendmsg,sendmmsg,connect,setsockopt",
         "-o", str(out), sys.executable, "-m", "hybridnav.ros.node"],
        env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    rclpy.init()
    listener = rclpy.create_node("loopback_listener")
    states: list[dict] = []
    listener.create_subscription(String, "hybridnav/state",
                                 lambda m: states.append(json.loads(m.data)), 10)
    try:
        deadline = time.monotonic() + 40.0
        while len(states) < 5 and time.monotonic() < deadline and proc.poll() is None:
            rclpy.spin_once(listener, timeout_sec=0.1)
        if proc.poll() is not None:
            text = proc.communicate()[0]
            if "ptrace" in text or "Operation not permitted" in text:
                pytest.skip(f"this machine does not allow tracing: {text.strip()[:200]}")
            pytest.fail(f"the traced node exited: {text[-2000:]}")
        assert len(states) >= 5, "the traced node was never heard on the loopback"
        node_pids = _children(proc.pid)
        assert node_pids, "no traced child process"
        for pid in node_pids:
            os.kill(pid, signal.SIGTERM)
        proc.communicate(timeout=30.0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
        listener.destroy_node()
        rclpy.try_shutdown()
    dests, joins = destinations(out.read_text())
    assert len(dests) >= 10, "too few packets traced to judge"  # discovery + data were sent
    outside = sorted({d for d in dests if not ipaddress.ip_address(d).is_loopback})
    assert outside == [], f"the node sent to {outside}"
    assert joins == 0

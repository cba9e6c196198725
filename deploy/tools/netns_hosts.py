"""Hosts of one machine, as network namespaces: pivot up --standby-host runs the plant, lane a
and lane b each on its own "host" (a network namespace), joined by a bridge in the plant's
namespace, so that one host can be cut off (pivot fault STAGE partition: its bridge port
down) while the others go on. Only the namespaces' own links are used (a bridge and veth pairs made here, addresses
10.79.<net>.0/24); no real interface is touched. DDS runs unicast on them
(deploy/dds/unicast.xml, every host listed as a peer). Needs root (ip netns).

The layout is written to <log dir>/hosts.json, for pivot fault and for a user who wants to
look in (`ip netns exec NAME ...`):
  {"hosts": {"robot": {"netns": ..., "address": ..., "link": ...}, "a": ..., "b": ...}}
"""
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HOSTS = ("robot", "a", "b")  # the plant's, lane a's, lane b's


class HostsError(Exception):
    pass


def ip(*args, check=True):
    r = subprocess.run(["ip", *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise HostsError(f"ip {' '.join(args)}: {r.stderr.strip() or r.returncode}")
    return r


class Hosts:
    """The three namespaces of one stack; destroy() removes them and whatever runs in them."""

    def __init__(self, tag):
        if os.geteuid() != 0:
            raise HostsError("--standby-host needs root (it makes network namespaces)")
        self.tag = tag
        net = (tag % 200) + 20
        self.hosts = {h: {"netns": f"pivot-{tag}-{h}", "address": f"10.79.{net}.{i + 1}"} for i, h in enumerate(HOSTS)}
        self.made = []
        try:
            self._make()
        except Exception:
            self.destroy()
            raise

    def _make(self):
        robot = self.hosts["robot"]["netns"]
        for h in HOSTS:
            ns = self.hosts[h]["netns"]
            ip("netns", "add", ns)
            self.made.append(ns)
            ip("-n", ns, "link", "set", "lo", "up")
        ip("-n", robot, "link", "add", "br0", "type", "bridge")
        ip("-n", robot, "addr", "add", self.hosts["robot"]["address"] + "/24", "dev", "br0")
        ip("-n", robot, "link", "set", "br0", "up")
        self.hosts["robot"]["link"] = "br0"
        for h in ("a", "b"):
            ns, port, end = self.hosts[h]["netns"], f"pv{self.tag % 100000}{h}p", f"pv{self.tag % 100000}{h}"
            ip("link", "add", port, "type", "veth", "peer", "name", end)
            ip("link", "set", port, "netns", robot)
            ip("link", "set", end, "netns", ns)
            ip("-n", robot, "link", "set", port, "master", "br0")
            ip("-n", robot, "link", "set", port, "up")
            ip("-n", ns, "addr", "add", self.hosts[h]["address"] + "/24", "dev", end)
            ip("-n", ns, "link", "set", end, "up")
            self.hosts[h]["link"] = end
            self.hosts[h]["port"] = port  # its port on the robot host's bridge: the cable a partition cuts
        for h in ("a", "b"):
            r = ip("-n", self.hosts[h]["netns"], "route", "get", self.hosts["robot"]["address"], check=False)
            if r.returncode != 0:
                raise HostsError(f"host {h}: no route to the robot host")

    def prefix(self, host):
        return ["ip", "netns", "exec", self.hosts[host]["netns"]]

    def env(self, host):
        """DDS on this host's link only, the other two hosts as unicast peers."""
        others = [self.hosts[h]["address"] for h in HOSTS if h != host]
        return {"CYCLONEDDS_URI": "file://" + os.path.join(ROOT, "deploy", "dds", "unicast.xml"),
                "PIVOT_DDS_ADDRESS": self.hosts[host]["address"], "PIVOT_DDS_PEER": others[0], "PIVOT_DDS_PEER2": others[1]}

    def write(self, path):
        with open(path, "w") as f:
            json.dump({"hosts": self.hosts}, f, indent=2)

    def destroy(self):
        for ns in self.made:
            pids = ip("netns", "pids", ns, check=False).stdout.split()
            for p in pids:
                try:
                    os.kill(int(p), 9)
                except (ValueError, ProcessLookupError):
                    pass
        for ns in self.made:
            ip("netns", "del", ns, check=False)
        self.made = []


def read_hosts(log_dir):
    path = os.path.join(log_dir, "hosts.json")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return json.load(f)["hosts"]


def partition_command(hosts, host, state):
    """The ip command that cuts `host` off (state "down") or joins it again ("up"): its port on
    the robot host's bridge (the cable, not the host's own interface: its processes still
    start, as on a host whose switch port failed); the robot host: its bridge."""
    h = hosts[host]
    if "port" in h:
        return ["ip", "-n", hosts["robot"]["netns"], "link", "set", h["port"], state]
    return ["ip", "-n", h["netns"], "link", "set", h["link"], state]

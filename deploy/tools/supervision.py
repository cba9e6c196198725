"""When the supervisor (pivot up) calls a service ready, hung or dead, and when it restarts it
or gives up. Pure: no processes, no DDS; time is passed in (seconds of any monotonic clock).
Unit-tested case by case in tests/supervisor/supervision_test.py.

Behaviour:
  * ready: the first ServiceStatus heartbeat from the service's current process (its pid) in a
    state other than starting, stopping or fault.
  * hung: a ready service whose heartbeats stopped for liveness_timeout_s (SIGSTOP, a deadlock,
    a loop that no longer turns); the supervisor kills it, and the exit is handled as below.
  * not ready within ready_timeout_s after its start: counts as a failed start.
  * restart: by policy (always | on-failure | never); a hang or a failed start is a failure.
    The delay is backoff_s * 2^(restarts in the window), at most backoff_max_s.
  * budget: at most max_restarts restarts of one service within any window_s seconds; the
    next failure gives up (the supervisor stops the stack). Restarts older than the window no
    longer count, so a service that fails rarely is restarted forever.
  * a composed process (pivot_chain: estimator, planner and MPC in one process) publishes
    one heartbeat per component, under the component's name: it is ready when every
    component has sent a ready heartbeat, and hung when any one of them falls silent.
"""
from collections import deque
from dataclasses import dataclass, field

NOT_READY_STATES = ("starting", "stopping", "fault")


@dataclass
class Policy:
    restart: str = "on-failure"       # always | on-failure | never
    max_restarts: int = 5             # within window_s
    window_s: float = 60.0
    backoff_s: float = 0.5
    backoff_max_s: float = 8.0
    ready_timeout_s: float = 15.0
    liveness_timeout_s: float = 2.0   # heartbeats are every 0.5 s by default


@dataclass
class Decision:
    restart: bool = False
    delay_s: float = 0.0
    give_up: bool = False
    reason: str = ""


@dataclass
class ServiceHealth:
    pid: int = 0
    started: float = 0.0
    ready: bool = False
    last_heartbeat: float = None
    components: tuple = ()  # heartbeat names of a composed process; () : its own name
    beats: dict = field(default_factory=dict)        # component -> last heartbeat (ready ones only)
    restarts: deque = field(default_factory=deque)  # times of the restarts decided
    total_restarts: int = 0
    hangs: int = 0


class Supervision:
    def __init__(self, policy, names, components=None):
        """components: {process name: [heartbeat names]} for composed processes."""
        self.policy = policy
        self.services = {n: ServiceHealth(components=tuple((components or {}).get(n, ()))) for n in names}
        self.owner = {c: n for n, s in self.services.items() for c in s.components}

    def started(self, name, pid, now):
        s = self.services[name]
        s.pid, s.started, s.ready, s.last_heartbeat = pid, now, False, None
        s.beats = {}

    def heartbeat(self, name, pid, state, now):
        """A ServiceStatus sample; True if it made the service ready."""
        component = name if name in self.owner else None
        name = self.owner.get(name, name)
        s = self.services.get(name)
        if s is None or pid != s.pid:
            return False  # another process of that name (a previous incarnation, a foreign one)
        if component is None:
            s.last_heartbeat = now
            if not s.ready and state not in NOT_READY_STATES:
                s.ready = True
                return True
            return False
        if component in s.beats or state not in NOT_READY_STATES:
            s.beats[component] = now
        if len(s.beats) < len(s.components):
            return False
        s.last_heartbeat = min(s.beats.values())  # the most silent component
        if not s.ready:
            s.ready = True
            return True
        return False

    def is_ready(self, name):
        return self.services[name].ready

    def startup_failed(self, name, now):
        s = self.services[name]
        return not s.ready and now - s.started > self.policy.ready_timeout_s

    def hung(self, now):
        """Ready services whose heartbeats stopped for liveness_timeout_s."""
        out = []
        for name, s in self.services.items():
            if s.ready and s.last_heartbeat is not None and now - s.last_heartbeat > self.policy.liveness_timeout_s:
                out.append(name)
        return out

    def silent_for(self, name, now):
        s = self.services[name]
        return now - (s.last_heartbeat if s.last_heartbeat is not None else s.started)

    def exited(self, name, returncode, now, failure=None):
        """The process ended (returncode) or was killed by the supervisor (failure: 'hung' or
        'not ready'); what to do next."""
        p, s = self.policy, self.services[name]
        s.ready = False
        if failure == "hung":
            s.hangs += 1
        failed = failure is not None or returncode != 0
        why = failure or (f"exited with status {returncode}")
        if p.restart == "never" or (p.restart == "on-failure" and not failed):
            return Decision(restart=False, reason=why)
        while s.restarts and now - s.restarts[0] > p.window_s:
            s.restarts.popleft()
        if len(s.restarts) >= p.max_restarts:
            return Decision(give_up=True, reason=f"{why}; {len(s.restarts)} restarts within {p.window_s:g} s already")
        delay = min(p.backoff_s * (2 ** len(s.restarts)), p.backoff_max_s)
        s.restarts.append(now)
        s.total_restarts += 1
        return Decision(restart=True, delay_s=delay, reason=why)

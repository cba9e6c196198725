#!/usr/bin/env python3
"""The supervisor's decisions (deploy/tools/supervision.py), case by case, with a fake clock."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "tools"))
from supervision import Policy, Supervision  # noqa: E402


class SupervisionTest(unittest.TestCase):
    def setUp(self):
        self.s = Supervision(Policy(max_restarts=2, window_s=10, backoff_s=0.5, backoff_max_s=1.5,
                                    ready_timeout_s=5, liveness_timeout_s=2), ["mpc", "plant"])
        self.s.started("mpc", 100, 0.0)

    def test_ready_on_the_first_heartbeat_of_the_current_process(self):
        self.assertFalse(self.s.heartbeat("mpc", 99, "running", 0.1))   # a previous incarnation
        self.assertFalse(self.s.is_ready("mpc"))
        self.assertFalse(self.s.heartbeat("mpc", 100, "starting", 0.2))
        self.assertTrue(self.s.heartbeat("mpc", 100, "ready", 0.3))
        self.assertTrue(self.s.is_ready("mpc"))
        self.assertFalse(self.s.heartbeat("mpc", 100, "running", 0.8))  # ready once
        self.assertFalse(self.s.heartbeat("other", 5, "running", 0.8))  # not ours

    def test_not_ready_within_the_timeout_is_a_failed_start(self):
        self.assertFalse(self.s.startup_failed("mpc", 4.9))
        self.assertTrue(self.s.startup_failed("mpc", 5.1))
        self.s.heartbeat("mpc", 100, "ready", 5.2)
        self.assertFalse(self.s.startup_failed("mpc", 6))

    def test_hung_when_heartbeats_stop(self):
        self.s.heartbeat("mpc", 100, "running", 1.0)
        self.assertEqual(self.s.hung(2.9), [])
        self.assertEqual(self.s.hung(3.1), ["mpc"])
        self.s.heartbeat("mpc", 100, "running", 3.2)
        self.assertEqual(self.s.hung(3.3), [])
        self.assertAlmostEqual(self.s.silent_for("mpc", 4.0), 0.8)

    def test_never_hung_before_ready(self):
        self.assertEqual(self.s.hung(100), [])  # the start timeout handles that

    def test_restart_policy(self):
        d = self.s.exited("mpc", 0, 1.0)
        self.assertFalse(d.restart)  # on-failure, clean exit
        d = self.s.exited("mpc", 1, 1.0)
        self.assertTrue(d.restart)
        d = self.s.exited("mpc", None, 1.0, failure="hung")
        self.assertTrue(d.restart)
        self.assertIn("hung", d.reason)
        self.assertEqual(self.s.services["mpc"].hangs, 1)
        never = Supervision(Policy(restart="never"), ["x"])
        never.started("x", 1, 0)
        self.assertFalse(never.exited("x", 1, 1).restart)
        always = Supervision(Policy(restart="always"), ["x"])
        always.started("x", 1, 0)
        self.assertTrue(always.exited("x", 0, 1).restart)

    def test_backoff_doubles_and_is_capped(self):
        s = Supervision(Policy(max_restarts=10, window_s=100, backoff_s=0.5, backoff_max_s=1.5), ["x"])
        s.started("x", 1, 0)
        self.assertEqual([s.exited("x", 1, t).delay_s for t in (1, 2, 3, 4)], [0.5, 1.0, 1.5, 1.5])

    def test_budget_is_a_sliding_window(self):
        self.assertTrue(self.s.exited("mpc", 1, 1.0).restart)
        self.assertTrue(self.s.exited("mpc", 1, 2.0).restart)
        d = self.s.exited("mpc", 1, 3.0)  # a third within 10 s: give up
        self.assertTrue(d.give_up)
        self.assertIn("2 restarts within 10 s", d.reason)
        # Later, the old restarts have left the window: restarted again, backoff from the start.
        s = Supervision(Policy(max_restarts=2, window_s=10, backoff_s=0.5), ["x"])
        s.started("x", 1, 0)
        for t in (1.0, 2.0, 12.5, 25.0, 40.0):
            d = s.exited("x", 1, t)
            self.assertTrue(d.restart, t)
        self.assertEqual(s.services["x"].total_restarts, 5)
        self.assertEqual(d.delay_s, 0.5)  # 40 s: nothing else in the window


class ComposedProcessTest(unittest.TestCase):
    """pivot_chain: one process, one heartbeat per component."""
    def setUp(self):
        self.s = Supervision(Policy(liveness_timeout_s=2), ["chain", "plant"],
                             components={"chain": ["estimator", "planner", "mpc"]})
        self.s.started("chain", 200, 0.0)

    def test_ready_when_every_component_is_ready(self):
        self.assertFalse(self.s.heartbeat("estimator", 200, "ready", 0.1))
        self.assertFalse(self.s.heartbeat("planner", 200, "ready", 0.2))
        self.assertFalse(self.s.heartbeat("mpc", 200, "starting", 0.3))
        self.assertFalse(self.s.is_ready("chain"))
        self.assertFalse(self.s.heartbeat("mpc", 199, "ready", 0.3))  # a previous incarnation
        self.assertTrue(self.s.heartbeat("mpc", 200, "ready", 0.4))
        self.assertTrue(self.s.is_ready("chain"))

    def test_hung_when_any_component_falls_silent(self):
        for t in (0.5, 1.0, 1.5):
            for c in ("estimator", "planner", "mpc"):
                self.s.heartbeat(c, 200, "running", t)
        for t in (2.0, 2.5, 3.0, 3.5, 4.0):  # the planner stopped beating at 1.5
            self.s.heartbeat("estimator", 200, "running", t)
            self.s.heartbeat("mpc", 200, "running", t)
        self.assertEqual(self.s.hung(3.4), [])
        self.assertEqual(self.s.hung(3.6), ["chain"])

    def test_a_restart_waits_for_every_component_again(self):
        for c in ("estimator", "planner", "mpc"):
            self.s.heartbeat(c, 200, "running", 0.5)
        self.assertTrue(self.s.is_ready("chain"))
        self.s.exited("chain", 1, 1.0)
        self.s.started("chain", 201, 1.5)
        self.assertFalse(self.s.heartbeat("estimator", 201, "running", 1.6))
        self.assertFalse(self.s.is_ready("chain"))


class LaunchTest(unittest.TestCase):
    """pivot up's launch file: model-error options reach the plant's command line only."""

    def test_plant_args_go_to_the_plant_alone(self):
        import tempfile
        import pivot_up
        d = tempfile.mkdtemp()
        os.makedirs(os.path.join(d, "bin"))
        for exe in ("pivot_plant", "pivot_mpc"):
            open(os.path.join(d, "bin", exe), "w").close()
        launch = os.path.join(d, "stack.yaml")
        with open(launch, "w") as f:
            f.write("services:\n"
                    "  - {name: mpc, command: [pivot_mpc, --config, mpc.yaml]}\n"
                    "  - {name: plant, role: plant, command: [pivot_plant, --clock, '${clock}']}\n")
        old = os.environ.get("PIVOT_BUILD_DIR")
        os.environ["PIVOT_BUILD_DIR"] = d
        try:
            services = pivot_up.load_launch(launch, "lockstep", "ode", False, ["--robot-scale", "torso_mass=1.1"])["services"]
        finally:
            if old is None:
                del os.environ["PIVOT_BUILD_DIR"]
            else:
                os.environ["PIVOT_BUILD_DIR"] = old
        cmds = {s["name"]: s["cmd"] for s in services}
        self.assertEqual(cmds["plant"][1:], ["--clock", "lockstep", "--robot-scale", "torso_mass=1.1"])
        self.assertEqual(cmds["mpc"][1:], ["--config", "mpc.yaml"])

    def test_seed_goes_to_the_mujoco_plant_only(self):
        import pivot_up
        stack = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "launch", "stack.yaml")
        services = pivot_up.load_launch(stack, "lockstep", "mujoco", seed=3)["services"]
        plant = [s["cmd"] for s in services if s["role"] == "plant"]
        self.assertEqual(len(plant), 1)
        self.assertEqual(plant[0][-2:], ["--seed", "3"])
        with self.assertRaises(pivot_up.LaunchError) as e:
            pivot_up.load_launch(stack, "lockstep", "ode", seed=3)
        self.assertIn("--seed", str(e.exception))

    def test_the_mujoco_plant_takes_no_standby_lane(self):
        import pivot_up
        stack = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "launch", "stack.yaml")
        with self.assertRaises(pivot_up.LaunchError) as e:
            pivot_up.load_launch(stack, "lockstep", "mujoco", standby=True)
        self.assertIn("SensorState_b", str(e.exception))
        names = [s["name"] for s in pivot_up.load_launch(stack, "lockstep", "ode", standby=True)["services"]]
        self.assertIn("estimator-b", names)

    def test_compose_replaces_the_components_by_the_composed_process(self):
        import pivot_up
        stack = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "launch", "stack.yaml")
        separate = [s["name"] for s in pivot_up.load_launch(stack, "lockstep", "ode", True)["services"]]
        composed = pivot_up.load_launch(stack, "lockstep", "ode", True, compose=True)["services"]
        self.assertEqual(separate, ["estimator", "planner", "mpc", "estimator-b", "planner-b", "mpc-b", "plant"])
        self.assertEqual([s["name"] for s in composed], ["chain", "chain-b", "plant"])
        self.assertEqual(composed[0]["components"], ["estimator", "planner", "mpc"])
        self.assertEqual(composed[1]["components"], ["estimator-b", "planner-b", "mpc-b"])
        self.assertTrue(composed[0]["cmd"][0].endswith("/pivot_chain"))
        # The standby lane: its name and cores, for $PIVOT_LANE and $PIVOT_CPUS; only with --standby.
        self.assertEqual((composed[1]["lane"], composed[1]["cpus"]), ("b", "1"))
        self.assertEqual((composed[0]["lane"], composed[0]["cpus"]), ("", ""))
        without = [s["name"] for s in pivot_up.load_launch(stack, "lockstep", "ode", False, compose=True)["services"]]
        self.assertEqual(without, ["chain", "plant"])


if __name__ == "__main__":
    unittest.main()

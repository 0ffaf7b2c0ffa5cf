"""What the one-robot and the fleet simulator nodes read alike from their private params (documented
in sim_node): the simulation's config, the speed-up, the battery model, and the pace of their ticks
against the wall clock."""
import time
from typing import Callable

import rospy

from create_driver.virtual_create import BatteryModel, scaled_battery
from mailbot_common.node_main import until_stopped

from mailbot_sim.pacing import Pacer
from mailbot_sim.sim import SimConfig


def sim_config() -> SimConfig:
    return SimConfig(line_period=1.0 / float(rospy.get_param("~line_hz", 20.0)),
                     camera_period=1.0 / float(rospy.get_param("~camera_hz", 10.0)),
                     line_flicker=float(rospy.get_param("~line_flicker", 0.0)),
                     qr_miss=float(rospy.get_param("~qr_miss", 0.0)),
                     dock_radius=float(rospy.get_param("~dock_radius", 0.3)),
                     dock_time=float(rospy.get_param("~dock_time", 1.0)),
                     seed=int(rospy.get_param("~seed", 0)),
                     floor_texture=bool(rospy.get_param("~floor_texture", True)))


def rate_factor() -> float:
    """~rate_factor: sim seconds per wall second."""
    value = float(rospy.get_param("~rate_factor", 1.0))
    if value <= 0:
        raise ValueError(f"~rate_factor must be positive, not {value}")
    return value


def battery_model() -> BatteryModel:
    return scaled_battery(float(rospy.get_param("~drain_factor", 1.0)), float(rospy.get_param("~charge_factor", 1.0)),
                          float(rospy.get_param("~capacity_mah", BatteryModel().capacity_mah)))


class PacedTicks:
    """Ticks of `tick_sim` sim seconds, one every `tick_wall` wall seconds (~clock_step, capped by
    ~max_tick_hz), until the node stops.

    With ~paused true, sim time stands still from the start until `~unpause` (std_srvs/Empty, as
    Gazebo's paused:=true and /gazebo/unpause_physics) is called; `~pause` stops it again. A run that
    must not lose sim time to its nodes' start-up (a battery draining while they import) starts
    paused and unpauses once the graph is up. Meanwhile `idle` is called every IDLE_PERIOD wall
    seconds, to say the time that stands (nodes under /use_sim_time wait for a first /clock)."""

    IDLE_PERIOD = 0.1

    def __init__(self, rate_factor: float) -> None:
        from std_srvs.srv import Empty, EmptyResponse
        clock_step = float(rospy.get_param("~clock_step", 0.01))
        max_tick_hz = float(rospy.get_param("~max_tick_hz", 500.0))
        self.tick_wall = max(clock_step / rate_factor, 1.0 / max_tick_hz)
        self.tick_sim = self.tick_wall * rate_factor
        self.paused = bool(rospy.get_param("~paused", False))
        self._services = [rospy.Service("~unpause", Empty, lambda _: self._set_paused(False) or EmptyResponse()),
                          rospy.Service("~pause", Empty, lambda _: self._set_paused(True) or EmptyResponse())]

    def _set_paused(self, paused: bool) -> None:
        if paused != self.paused:
            rospy.loginfo(f"mailbot_sim: {'paused' if paused else 'running'}")
        self.paused = paused

    def run(self, tick: Callable[[], None], idle: Callable[[], None]) -> None:
        pacer = Pacer(self.tick_wall)
        pacer.restart(time.monotonic())

        def paced() -> None:
            if self.paused:
                idle()
                time.sleep(self.IDLE_PERIOD)
                pacer.restart(time.monotonic())
                return
            tick()
            delay = pacer.after_tick(time.monotonic())
            if delay > 0:
                time.sleep(delay)
        until_stopped(paced)

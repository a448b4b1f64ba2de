"""What the JSBSim plant measures: its state's properties, one by one or all of a step at once.

:class:`JSBSimStateReads` is the state half of ``fdm_bridge.plants.jsbsim_plant.JSBSimPlant``:
each quantity as a property (read by name through the aircraft's node cache) and
:meth:`~JSBSimStateReads.measure`, the closed loop's read of a step, which calls the
``get_double_value`` of nodes bound once per loaded FDM (:class:`BoundNodes`): the same values,
without a name lookup and three Python calls per property.
"""

from __future__ import annotations

import math

from controller.assumed.vectors import State
from controller.online.air_data import air_path_angle_rad
from fdm_bridge.plants import properties as jp

#: The properties of :meth:`JSBSimStateReads.measure`, in its order.
MEASURED = (jp.TRUE_AIRSPEED, jp.FLIGHT_PATH_ANGLE, jp.PITCH_RATE, jp.PITCH_ANGLE, jp.ALTITUDE, jp.ANGLE_OF_ATTACK)


class BoundNodes:
    """The node methods a control step calls, bound for one loaded FDM.

    Parameters
    ----------
    aircraft : JSBSimAircraft
        The aircraft, its FDM loaded.
    throttle, elevator : str
        The throttle and elevator command properties (``plant.toml``).
    """

    def __init__(self, aircraft, throttle: str, elevator: str):
        self.fdm = aircraft.fdm
        self.measured = tuple(aircraft.node(p.name).get_double_value for p in MEASURED)
        self.elevator_rad = aircraft.node(jp.ELEVATOR_POS.name).get_double_value
        self.set_throttle = aircraft.node(throttle).set_double_value
        self.set_elevator = aircraft.node(elevator).set_double_value


class JSBSimStateReads:
    """The state of a JSBSim plant (a mixin of ``JSBSimPlant``, which provides ``_get``,
    ``_aircraft`` and ``_config``)."""

    _bound_nodes: BoundNodes | None = None

    def _nodes(self) -> BoundNodes:
        """The bound nodes of the FDM loaded now (bound again after each load, i.e. each trim)."""
        bound = self._bound_nodes
        if bound is None or bound.fdm is not self._aircraft.fdm:
            bound = BoundNodes(self._aircraft, self._config.throttle.property, self._config.elevator.command_property)
            self._bound_nodes = bound
        return bound

    def measure(self) -> tuple[float, float, float, float, float, float]:
        """``(V_fps, gamma_rad, q_radps, theta_rad, h_ft, alpha_rad)`` now, in one call (the
        values of the properties of the same names)."""
        V, gamma, q, theta, h, alpha = self._nodes().measured
        return V(), gamma(), q(), theta(), h(), alpha()

    @property
    def V_fps(self) -> float:
        """True airspeed (ft/s)."""
        return self._get(jp.TRUE_AIRSPEED)

    @property
    def gamma_rad(self) -> float:
        """Flight-path angle (rad)."""
        return self._get(jp.FLIGHT_PATH_ANGLE)

    @property
    def q_radps(self) -> float:
        """Pitch rate (rad/s)."""
        return self._get(jp.PITCH_RATE)

    @property
    def theta_rad(self) -> float:
        """Pitch attitude (rad)."""
        return self._get(jp.PITCH_ANGLE)

    @property
    def alpha_rad(self) -> float:
        """Angle of attack (rad)."""
        return self._get(jp.ANGLE_OF_ATTACK)

    @property
    def inertial_speed_fps(self) -> float:
        """Speed over the ground (ft/s): the airspeed less the gusts (the inertial sensors')."""
        return math.hypot(self._get(jp.GROUND_SPEED), self._get(jp.DOWN_VELOCITY))

    @property
    def air_path_angle_rad(self) -> float:
        """Flight path relative to the air (rad), from the air data and the attitude."""
        return air_path_angle_rad(self.alpha_rad, self._get(jp.SIDESLIP), self._get(jp.ROLL_ANGLE), self.theta_rad)

    @property
    def h_ft(self) -> float:
        """Altitude above sea level (ft)."""
        return self._get(jp.ALTITUDE)

    @property
    def time_s(self) -> float:
        """Simulation time since the trim (s)."""
        return self._get(jp.SIM_TIME)

    @property
    def elevator_rad(self) -> float:
        """Actual elevator deflection after the actuator (rad, TED +)."""
        return self._nodes().elevator_rad()

    def state(self) -> State:
        """The controller's state ``[V, gamma, q, theta]``."""
        return State(self.V_fps, self.gamma_rad, self.q_radps, self.theta_rad)

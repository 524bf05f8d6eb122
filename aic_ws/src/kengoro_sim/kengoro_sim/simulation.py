"""The simulated actual robot: MuJoCo skeleton (the description's 'actual' MJCF, with the wire routes of
the actual robot) driven by the muscle modules of ``muscle_module``. No rclpy.

Per physics substep: ``mj_step1`` (positions, tendon lengths and velocities), the modules' wire tension
from the tendon path, ``ctrl = -tension`` (the actuator's unit-gain force acts on the tendon; a positive
tendon force would push, a wire pulls), ``mj_step2`` (integrate the skeleton), then the modules integrate
with the same tension. Deterministic: the same inputs and seed give bitwise identical outputs.
"""

import mujoco
import numpy as np

from kengoro_description import GeometricModel, build_mjcf

from .muscle_module import MuscleModules

"""N per kgf."""


class MuscleRobotSim:
    """The actual robot of ``description`` with its muscle modules.

    ``model_error_scale`` scales how far the actual robot's wire routes differ from the geometric model
    (0 = identical); ``timestep`` is the physics step (s); every wire is pre-tensioned to T_bias
    (``description.module.bias_tension``, N) at the calibration posture, the tension the modules also hold in
    safe hold; ``sensor_seed`` seeds the
    load-cell noise.
    """

    def __init__(self, description, model_error_scale: float = 1.0, timestep: float = 0.0005,
                 sensor_seed: int = 0):
        if timestep <= 0.0:
            raise ValueError('timestep must be > 0')
        self.description = description
        self.timestep = float(timestep)
        self.bias_tension = float(description.module.bias_tension)
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(description, 'actual', model_error_scale,
                                                               timestep))
        self.data = mujoco.MjData(self.model)
        self.muscle_names = list(description.muscle_names)
        self.joint_names = list(description.joint_names)
        self._tendon_ids = np.array([self.model.tendon(n).id for n in self.muscle_names])
        self._actuator_ids = np.array([self.model.actuator(n).id for n in self.muscle_names])
        self._qpos_adr = np.array([self.model.joint(n).qposadr[0] for n in self.joint_names])
        self._dof_adr = np.array([self.model.joint(n).dofadr[0] for n in self.joint_names])
        # Tendons and actuators are emitted in muscle order; then plain slices avoid fancy indexing.
        self._identity_order = (np.array_equal(self._tendon_ids, np.arange(len(self.muscle_names)))
                                and np.array_equal(self._actuator_ids, np.arange(len(self.muscle_names)))
                                and self.model.nu == len(self.muscle_names))

        self.data.qpos[self._qpos_adr] = description.calibration_vector()
        mujoco.mj_forward(self.model, self.data)
        path_length = self.data.ten_length[self._tendon_ids].copy()
        geometric = GeometricModel(description).muscle_lengths(description.calibration_vector())
        self.modules = MuscleModules(description.module, rest_lengths=path_length,
                                     calibration_lengths=geometric, seed=sensor_seed)
        self.modules.calibrate(path_length, self.data.ten_velocity[self._tendon_ids], self.bias_tension)
        self._ctrl = np.zeros(self.model.nu)
        self.substeps_done = 0

    def substeps_for(self, duration: float) -> int:
        """Number of physics substeps (at least 1) that make up ``duration`` (s)."""
        return max(1, int(round(duration / self.timestep)))

    def step(self, currents=None, duration: float = 0.002) -> None:
        """Advance by ``duration`` (s, rounded to whole physics steps). ``currents`` (A, muscle order)
        commands every module's motor; None keeps or enters safe hold at ``bias_tension``."""
        modules = self.modules
        if currents is None:
            if not modules.holding.all():
                modules.hold(self.bias_tension)
        else:
            modules.command_currents(currents)
        model, data, dt = self.model, self.data, self.timestep
        substeps = self.substeps_for(duration)
        # The firmware noise of the whole tick in one draw (the numbers of one draw per substep).
        noise = modules.draw_firmware_noise(substeps)
        for k in range(substeps):
            mujoco.mj_step1(model, data)
            if self._identity_order:
                modules.substep(data.ten_length, data.ten_velocity, dt, noise[k], data.ctrl)   # ctrl = -tension
            else:
                tension = modules.substep(data.ten_length[self._tendon_ids], data.ten_velocity[self._tendon_ids],
                                          dt, noise[k])
                self._ctrl[self._actuator_ids] = -tension
                data.ctrl[:] = self._ctrl
            mujoco.mj_step2(model, data)
        self.substeps_done += substeps
        modules.sample_sensors()

    # --- readings (muscle order = description.muscle_names) ---------------------------------------------
    @property
    def time(self) -> float:
        """Sim time (s): substeps done times the timestep (exact, unlike a running float sum)."""
        return self.substeps_done * self.timestep

    @property
    def time_ns(self) -> int:
        """Sim time (ns), for message stamps."""
        return int(round(self.substeps_done * self.timestep * 1e9))

    @property
    def muscle_length(self) -> np.ndarray:
        """Encoder muscle length (m)."""
        return self.modules.encoder_length

    @property
    def muscle_velocity(self) -> np.ndarray:
        """Encoder muscle velocity (m/s)."""
        return self.modules.velocity_reading

    @property
    def muscle_tension(self) -> np.ndarray:
        """Load-cell tension (N), saturated at the load cell's limit."""
        return self.modules.load_cell

    @property
    def muscle_temperature(self) -> np.ndarray:
        """Module temperature (degC)."""
        return self.modules.temperature_reading

    @property
    def muscle_current(self) -> np.ndarray:
        """Motor current applied in the last substep (A)."""
        return self.modules.current_reading

    @property
    def muscle_status(self) -> np.ndarray:
        """Driver protection flags per module (muscle_module.STATUS_*) since the previous step."""
        return self.modules.status

    @property
    def true_tension(self) -> np.ndarray:
        """Wire tension (N) of the last substep, without sensor noise or saturation (evaluation only)."""
        return self.modules.tension

    @property
    def path_length(self) -> np.ndarray:
        """Wire path length (m) of the actual robot (MuJoCo tendon length; evaluation only)."""
        return self.data.ten_length[self._tendon_ids]

    # --- ground truth (joint order = description.joint_names) --------------------------------------------
    @property
    def joint_positions(self) -> np.ndarray:
        """True joint angles (rad)."""
        return self.data.qpos[self._qpos_adr]

    @property
    def joint_velocities(self) -> np.ndarray:
        """True joint velocities (rad/s)."""
        return self.data.qvel[self._dof_adr]

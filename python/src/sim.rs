//! `formation.Simulation`: gym-like stepping, one control period or many at a time, with
//! the GIL released while Rust runs.

use std::path::PathBuf;

use formation_core::{Actuation, Vec3};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::checkout::Checkout;
use crate::convert::{count, index};
use crate::env_support::{CommandBox, Separation, offsets, readings};
use crate::errors::{CommandError, SimulationError};
use crate::native_run::NativeRun;
use crate::run::summary_dict;
use crate::scenario::Scenario;

/// A simulation stepped from Python, gym-like.
///
/// `Simulation(scenario, *, seed=None, duration=None, log=None)`; `step()` advances one
/// control period with the on-board controllers, `step(n)` n periods, `step(commands=array)`
/// one period with the (N, 3) commands given instead, through the same plant.
///
/// End of the run: `step(n)` stops at the scenario's end (`steps_total` periods), so it may
/// do fewer than `n` periods (`steps_done` says how many were done); stepping once
/// `finished` is true raises `SimulationError`. Call `summary()` then, or build a new
/// `Simulation` (a longer `duration=`) to go on.
///
/// Threads: every call runs in Rust with the GIL released. One `Simulation` used from
/// several threads serialises them: a call waits until another thread's call on it has
/// returned (the interpreter stays responsive meanwhile, and Ctrl-C ends the wait).
///
/// Ctrl-C: a long `step(n)` checks for signals every 50 ms and raises `KeyboardInterrupt`,
/// stopping between two periods; the simulation is intact and can be stepped on or
/// summarised.
///
/// Log: `log=` writes the MCAP recording, complete once `summary()` is called or the
/// `Simulation` is deleted; `read_log` of it before then raises `LogError` saying so.
#[pyclass(module = "formation")]
pub struct Simulation {
    inner: Checkout<NativeRun>,
    agents: usize,
    /// how a row of `commands` is read: the plant's own input variables
    command_kind: CommandKind,
}

/// The meaning of one `(3,)` row of Python commands, by plant.
#[derive(Clone, Copy, Debug)]
enum CommandKind {
    /// inertial force [N] (double integrator)
    Force,
    /// wind-axis force `[T, L sin(phi), L cos(phi)]` [N] (P0's fixed-wing)
    WindAxisForce,
    /// `[V^c, chi^c, gamma^c]` [m/s, rad, rad] (P1's kinematic fixed-wing)
    SpeedHeadingPath,
    /// a plant with no Python commands
    Unsupported(&'static str),
    /// `[thrust, torque_x, torque_y, torque_z]` [N, N m] (the quadrotor of P2 and P4): rows of four
    ThrustTorque,
}

impl CommandKind {
    fn of_plant(name: &'static str) -> Self {
        match name {
            "double_integrator" => CommandKind::Force,
            "fixed_wing_point_mass" => CommandKind::WindAxisForce,
            "kinematic_fixed_wing" => CommandKind::SpeedHeadingPath,
            "quadrotor" => CommandKind::ThrustTorque,
            other => CommandKind::Unsupported(other),
        }
    }
}

/// Every use of a `Simulation` after its `summary()`.
fn summarised() -> PyErr {
    SimulationError::new_err("the simulation is finished: `summary()` was called; make a new `Simulation` to run again")
}

impl Simulation {
    /// `f` on the native simulation, with the GIL released, after any other thread's call.
    fn with<R: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&mut formation_sim::Simulation) -> PyResult<R> + Send,
    ) -> PyResult<R> {
        self.inner.with(py, |run| f(run.sim_mut()))
    }

    /// Numbers per command row: four on the quadrotor, else three.
    fn width(&self) -> usize {
        if matches!(self.command_kind, CommandKind::ThrustTorque) { 4 } else { 3 }
    }

    fn commands_from(&self, commands: &Bound<'_, PyAny>) -> PyResult<Vec<Actuation<f64>>> {
        let width = self.width();
        let array: PyReadonlyArray2<'_, f64> = match commands.extract() {
            Ok(a) => a,
            Err(_) => {
                let bad = || CommandError::new_err(format!("`commands` must be an (N, {width}) array of numbers"));
                let numpy = commands.py().import("numpy")?;
                let a = numpy.call_method1("ascontiguousarray", (commands, "float64")).map_err(|_| bad())?;
                a.extract().map_err(|_| bad())?
            }
        };
        if let CommandKind::Unsupported(plant) = self.command_kind {
            return Err(CommandError::new_err(format!("Python commands are not supported on the `{plant}` plant yet")));
        }
        let shape = array.shape();
        if shape != [self.agents, width] {
            return Err(CommandError::new_err(format!(
                "`commands` must have shape ({}, {width}), not {:?}",
                self.agents, shape
            )));
        }
        let view = array.as_array();
        Ok((0..self.agents)
            .map(|i| {
                let v = Vec3::new(view[[i, 0]], view[[i, 1]], view[[i, 2]]);
                match self.command_kind {
                    CommandKind::WindAxisForce => Actuation::WindAxisForce(v),
                    CommandKind::SpeedHeadingPath => Actuation::SpeedHeadingPath(v),
                    CommandKind::ThrustTorque => Actuation::ThrustTorque {
                        thrust: view[[i, 0]],
                        torque: Vec3::new(view[[i, 1]], view[[i, 2]], view[[i, 3]]),
                    },
                    CommandKind::Force | CommandKind::Unsupported(_) => Actuation::Force(v),
                }
            })
            .collect())
    }
}

#[pymethods]
impl Simulation {
    #[new]
    #[pyo3(signature = (scenario, *, seed = None, duration = None, log = None))]
    fn new(
        py: Python<'_>,
        scenario: &Scenario,
        seed: Option<&Bound<'_, PyAny>>,
        duration: Option<f64>,
        log: Option<PathBuf>,
    ) -> PyResult<Self> {
        let s = scenario.with_arguments(py, seed, duration)?;
        let agents = s.inner.agents.len();
        let command_kind = CommandKind::of_plant(s.inner.plant.name());
        let run = py.detach(move || NativeRun::new(s.inner, &s.source, log))?;
        Ok(Self { inner: Checkout::new(run, summarised), agents, command_kind })
    }

    /// Advances `n` control periods with the on-board controllers, or one period with
    /// `commands` ((N, 3) in the plant's input variables: wind-axis forces `[T, L sin(phi), L cos(phi)]` [N]
    /// on P0's fixed-wing, `[V^c, chi^c, gamma^c]` on P1's kinematic fixed-wing, inertial forces [N] on the
    /// double integrator; (N, 4) `[thrust, torque_x, torque_y, torque_z]` [N, N m] on the quadrotor) in
    /// their place. They pass through the same limits as the on-board controllers' commands: the
    /// controller's own (P0: `F_max` on the manoeuvring force, by its saturation scope), then the
    /// plant's (P1's Table 1 rates and bounds, the quadrotor's rotor thrust and torques).
    ///
    /// Stops at the scenario's end: at most `steps_total - steps_done` periods are done, and
    /// stepping a finished simulation raises `SimulationError`. Ctrl-C raises
    /// `KeyboardInterrupt` between two periods. Returns the simulated time [s].
    ///
    /// `residuals` (same shape and units as `commands`): the on-board controllers tick as in
    /// `step()` and the residuals are added to their commands, the sums through the same
    /// limits; one period.
    #[pyo3(signature = (n = None, *, commands = None, residuals = None), text_signature = "($self, n=1, *, commands=None, residuals=None)")]
    fn step(
        &self,
        py: Python<'_>,
        n: Option<&Bound<'_, PyAny>>,
        commands: Option<&Bound<'_, PyAny>>,
        residuals: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<f64> {
        let n = n.map(|n| count(n, "n")).transpose()?.unwrap_or(1);
        let commands = commands.map(|c| self.commands_from(c)).transpose()?;
        let residuals = residuals.map(|c| self.commands_from(c)).transpose()?;
        if (commands.is_some() || residuals.is_some()) && n != 1 {
            return Err(CommandError::new_err("with `commands` or `residuals`, `step` advances one period (n = 1)"));
        }
        match (commands, residuals) {
            (Some(_), Some(_)) => Err(CommandError::new_err("give `commands` or `residuals`, not both")),
            (None, Some(r)) => self.inner.with(py, |run| run.advance_residual(&r)),
            (c, None) => self.inner.with(py, |run| run.advance(n, c.as_deref())),
        }
    }

    /// What drone `i` observes now: a dict with `time`, `position`, `velocity`, `attitude`,
    /// `received` (the messages that reached it: `sender`, `stamp`, `weight`, `position`,
    /// `velocity`, `shared`) and `sensed` (`id`, `relative_position`, `relative_velocity`).
    fn observation<'py>(&self, py: Python<'py>, i: &Bound<'_, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let i = index(i, "i", "drones", self.agents)?;
        let obs = self.with(py, |sim| {
            sim.observation(i).ok_or_else(|| crate::errors::argument_error("i", format!("no drone {i}"), true))
        })?;
        let d = PyDict::new(py);
        let v = |x: &Vec3<f64>| PyArray1::from_slice(py, x.as_slice());
        d.set_item("time", obs.time)?;
        d.set_item("position", v(&obs.own.position))?;
        d.set_item("velocity", v(&obs.own.velocity))?;
        d.set_item("attitude", v(&obs.own.attitude))?;
        let received = obs
            .received
            .iter()
            .map(|r| {
                let m = PyDict::new(py);
                m.set_item("sender", r.message.sender)?;
                m.set_item("stamp", r.message.stamp)?;
                m.set_item("weight", r.weight)?;
                m.set_item("position", v(&r.message.position))?;
                m.set_item("velocity", v(&r.message.velocity))?;
                m.set_item("shared", PyArray1::from_slice(py, &r.message.shared))?;
                Ok(m)
            })
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("received", received)?;
        let sensed = obs
            .sensed
            .iter()
            .map(|s| {
                let m = PyDict::new(py);
                m.set_item("id", s.id)?;
                m.set_item("relative_position", v(&s.relative_position))?;
                m.set_item("relative_velocity", v(&s.relative_velocity))?;
                Ok(m)
            })
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("sensed", sensed)?;
        self.add_readings(py, i, &d)?;
        Ok(d)
    }

    /// The box of commands the plant accepts from `step(commands=)`, as `(low, high)`, each
    /// (N, 3) or (N, 4) in the plant's input variables: the quadrotor's rotor limits, P1's
    /// Table 1 speed and path-angle bounds, `+-F_max` (or five weights when unbounded) on the
    /// double integrator, and on P0's fixed-wing the level-flight lift `m g` widened by `F_max`
    /// each way (the controller clips further, to trim + `F_max`).
    fn command_bounds<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let b = self.with(py, |sim| CommandBox::of(sim.scenario()).map_err(CommandError::new_err))?;
        let shape = [self.agents, b.width];
        Ok((
            PyArray1::from_vec(py, b.low).reshape(shape)?.into_any(),
            PyArray1::from_vec(py, b.high).reshape(shape)?.into_any(),
        ))
    }

    /// The figures an environment's reward and termination read: `safety_distance`,
    /// `start_separation`, `command_limit` (None where the controller has none),
    /// `body_radius` [m], `offsets` (N, 3) formation offsets [m], `has_target`, `plant`,
    /// `controller`, `control_period` [s] and `duration` [s].
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (sep, offsets, has_target, plant, controller, period, duration) = self.with(py, |sim| {
            let s = sim.scenario();
            Ok((
                Separation::of(s),
                offsets(s),
                s.target.is_some(),
                s.plant.name(),
                s.controller.name().to_string(),
                s.simulation.control_period,
                s.simulation.duration,
            ))
        })?;
        let d = PyDict::new(py);
        d.set_item("safety_distance", sep.safety_distance)?;
        d.set_item("start_separation", sep.start_separation)?;
        d.set_item("command_limit", sep.command_limit)?;
        d.set_item("body_radius", sep.body_radius)?;
        d.set_item("offsets", PyArray1::from_vec(py, offsets).reshape([self.agents, 3])?)?;
        d.set_item("has_target", has_target)?;
        d.set_item("plant", plant)?;
        d.set_item("controller", controller)?;
        d.set_item("control_period", period)?;
        d.set_item("duration", duration)?;
        Ok(d)
    }

    /// The plant's whole state vector (1-D; per agent, the plant's own layout).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let state = self.with(py, |sim| Ok(sim.state().to_vec()))?;
        Ok(PyArray1::from_vec(py, state))
    }

    /// Positions [m], shape (N, 3).
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.rows(py, |s| s.position)
    }

    /// Velocities [m/s], shape (N, 3).
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.rows(py, |s| s.velocity)
    }

    /// The commands applied over the last period (after the limits), shape (N, 3), or (N, 4)
    /// `[thrust, torque_x, torque_y, torque_z]` on the quadrotor.
    fn commands<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let width = self.width();
        let flat: Vec<f64> = self.with(py, |sim| {
            Ok(sim
                .commands()
                .iter()
                .flat_map(|c| match c {
                    Actuation::ThrustTorque { thrust, torque } => vec![*thrust, torque.x, torque.y, torque.z],
                    // before the first step: no thrust yet
                    other if width == 4 => {
                        let v = other.as_vec3();
                        vec![0.0, v.x, v.y, v.z]
                    }
                    other => other.as_vec3().iter().copied().collect(),
                })
                .collect())
        })?;
        Ok(PyArray1::from_vec(py, flat).reshape([self.agents, width])?.into_any())
    }

    /// The observers' disturbance estimates [N], shape (N, 3) (NaN rows without observer).
    fn disturbance_estimates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<f64> = self.with(py, |sim| {
            Ok(sim
                .disturbance_estimates()
                .iter()
                .flat_map(|d| d.unwrap_or(Vec3::from_element(f64::NAN)).iter().copied().collect::<Vec<_>>())
                .collect())
        })?;
        Ok(PyArray1::from_vec(py, flat).reshape([self.agents, 3])?.into_any())
    }

    /// Simulated time [s].
    #[getter]
    fn time(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |sim| Ok(sim.time()))
    }

    /// Number of drones.
    #[getter]
    fn agent_count(&self) -> usize {
        self.agents
    }

    /// Control periods done.
    #[getter]
    fn steps_done(&self, py: Python<'_>) -> PyResult<u64> {
        self.with(py, |sim| Ok(sim.progress().0))
    }

    /// Control periods of the whole scenario.
    #[getter]
    fn steps_total(&self, py: Python<'_>) -> PyResult<u64> {
        self.with(py, |sim| Ok(sim.progress().1))
    }

    /// True once the scenario's duration is reached (stepping further raises `SimulationError`).
    #[getter]
    fn finished(&self, py: Python<'_>) -> PyResult<bool> {
        self.with(py, |sim| Ok(sim.is_finished()))
    }

    /// Closes the log and returns the summary of the run so far (metrics, claims) as a dict;
    /// the simulation cannot be stepped afterwards.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let run = self.inner.take(py)?;
        let summary = py.detach(move || run.finish())?;
        summary_dict(py, &summary)
    }
}

impl Simulation {
    /// `target` (the measured target position, or None) and `obstacles` (`distance` [m] and
    /// `normal`, within the sensing range) of drone `i`'s readings, into its observation `d`.
    fn add_readings(&self, py: Python<'_>, i: usize, d: &Bound<'_, PyDict>) -> PyResult<()> {
        let readings = self.with(py, |sim| Ok(readings(sim, &sim.own_state(i).position)))?;
        let (target, obstacles) = match readings {
            Some((t, o)) => (Some(PyArray1::from_slice(py, t.as_slice())), o),
            None => (None, Vec::new()),
        };
        d.set_item("target", target)?;
        let obstacles = obstacles
            .iter()
            .map(|o| {
                let m = PyDict::new(py);
                m.set_item("distance", o.distance)?;
                m.set_item("normal", PyArray1::from_slice(py, o.normal.as_slice()))?;
                Ok(m)
            })
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("obstacles", obstacles)
    }

    fn rows<'py>(
        &self,
        py: Python<'py>,
        field: fn(&formation_core::OwnState<f64>) -> Vec3<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let agents = self.agents;
        let flat: Vec<f64> = self.with(py, |sim| {
            Ok((0..agents).flat_map(|i| field(&sim.own_state(i)).iter().copied().collect::<Vec<_>>()).collect())
        })?;
        Ok(PyArray1::from_vec(py, flat).reshape([self.agents, 3])?.into_any())
    }
}

//! Controller dropouts (`kind = "dropout"`, `mode = "controller"`): in the window the
//! drone's controller still ticks, but its output does not reach the plant; the plant gets
//! a zero command of the same kind, or the last command applied before the window, held.

use formation_core::{Actuation, Vec3};

use crate::fault_window::Window;
use crate::scenario::fault_config::{DropoutMode, FaultConfig, HeldCommand};

/// One controller dropout.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Dropout {
    agent: usize,
    window: Window,
    command: HeldCommand,
}

/// Every controller dropout of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControllerDropouts {
    dropouts: Vec<Dropout>,
}

impl ControllerDropouts {
    /// The controller dropouts among `faults`.
    pub fn new(faults: &[FaultConfig]) -> Self {
        let dropouts = faults
            .iter()
            .filter_map(|f| match f {
                FaultConfig::Dropout { agent, mode: DropoutMode::Controller, command, .. } => {
                    Some(Dropout { agent: *agent, window: Window::new(f.window()?), command: *command })
                }
                _ => None,
            })
            .collect();
        Self { dropouts }
    }

    /// The input of drone `i` at `t` after its controller asked for `commanded`: `input`
    /// (the one applied over the last period) becomes `commanded`, or a zero command, or
    /// stays as it is in a dropout window.
    pub fn apply(&self, i: usize, t: f64, commanded: Actuation<f64>, input: &mut Actuation<f64>) {
        match self.dropouts.iter().find(|d| d.agent == i && d.window.contains(t)) {
            None => *input = commanded,
            // the input before any tick is a placeholder, of no plant's kind: nothing to hold
            Some(d) if d.command == HeldCommand::Zero || input.kind() != commanded.kind() => {
                *input = zero_like(commanded)
            }
            Some(_) => {}
        }
    }
}

/// The command of `a`'s kind with every number zero.
pub fn zero_like(a: Actuation<f64>) -> Actuation<f64> {
    let z = Vec3::zeros();
    match a {
        Actuation::Force(_) => Actuation::Force(z),
        Actuation::WindAxisForce(_) => Actuation::WindAxisForce(z),
        Actuation::ThrustTorque { .. } => Actuation::ThrustTorque { thrust: 0.0, torque: z },
        Actuation::SpeedHeadingPath(_) => Actuation::SpeedHeadingPath(z),
        Actuation::ThrustLoadBank(_) => Actuation::ThrustLoadBank(z),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_decides_what_reaches_the_plant() {
        let faults: Vec<FaultConfig> = toml::from_str::<std::collections::BTreeMap<String, Vec<FaultConfig>>>(
            "[[faults]]\nkind = \"dropout\"\nagent = 1\nmode = \"controller\"\nfrom = 1.0\nuntil = 2.0\n\
             [[faults]]\nkind = \"dropout\"\nagent = 2\nmode = \"controller\"\ncommand = \"hold\"\nfrom = 1.0\n",
        )
        .expect("parses")
        .remove("faults")
        .expect("faults");
        let d = ControllerDropouts::new(&faults);
        let (old, new) = (Actuation::Force(Vec3::new(1.0, 0.0, 0.0)), Actuation::Force(Vec3::new(2.0, 0.0, 0.0)));
        let after = |i: usize, t: f64| {
            let mut input = old;
            d.apply(i, t, new, &mut input);
            input
        };
        assert_eq!(after(1, 0.5), new);
        assert_eq!(after(1, 1.5), Actuation::Force(Vec3::zeros()));
        assert_eq!(after(1, 2.0), new);
        assert_eq!(after(2, 50.0), old);
        assert_eq!(after(0, 1.5), new);
    }
}

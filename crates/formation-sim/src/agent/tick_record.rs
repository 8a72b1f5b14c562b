//! What one tick of a drone's controller produced, in buffers the simulator reuses.

use formation_core::{Actuation, Controller, TickFlags};

/// What one tick produced, in the simulator's reusable buffers.
#[derive(Clone, Debug, Default)]
pub struct TickRecord {
    /// the input to apply
    pub actuation: Option<Actuation<f64>>,
    /// limits hit and inputs refused
    pub flags: TickFlags,
    /// control effort (controller-defined, see `Controller::effort`)
    pub effort: f64,
    /// names of the breakdown terms
    pub names: Vec<&'static str>,
    /// the breakdown, in the order of `names`
    pub terms: Vec<[f64; 3]>,
}

/// `out` filled from one output of a core controller (its buffers reused).
pub fn fill_record<C: Controller<f64>>(output: &C::Output, out: &mut TickRecord) {
    out.actuation = Some(C::actuation(output));
    out.flags = C::flags(output);
    out.effort = C::effort(output);
    out.terms.clear();
    out.names.clear();
    C::terms(output, &mut |name, v| {
        out.names.push(name);
        out.terms.push([v.x, v.y, v.z]);
    });
}

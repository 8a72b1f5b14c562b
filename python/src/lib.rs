//! `formation._formation`: the native module of the `formation` Python package.
//!
//! A thin layer: scenarios, runs and stepping over `formation_sim::Simulation`, the
//! `formation_core` blocks one by one, and the MCAP log reader. Rust errors become the
//! exceptions below; no input reaches a panic.

use pyo3::prelude::*;

mod blocks;
mod campaign;
mod checkout;
mod convert;
mod env_support;
mod errors;
mod estimator_blocks;
mod log;
mod native_run;
mod open_logs;
mod performance_blocks;
mod potential_blocks;
mod run;
mod scenario;
mod sim;

/// The native module; `formation/__init__.py` re-exports it.
#[pymodule]
fn _formation(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    for (name, class) in errors::classes(py)? {
        m.add(name, class)?;
    }
    m.add_class::<scenario::Scenario>()?;
    m.add_function(wrap_pyfunction!(scenario::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(scenario::shipped_scenario_text, m)?)?;
    m.add_class::<sim::Simulation>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign_plan, m)?)?;
    m.add_function(wrap_pyfunction!(campaign::campaign_rows, m)?)?;
    m.add_class::<blocks::Eso>()?;
    m.add_class::<blocks::BarrierPotential>()?;
    m.add_class::<blocks::AntiWindup>()?;
    m.add_function(wrap_pyfunction!(blocks::saturate_norm, m)?)?;
    m.add_function(wrap_pyfunction!(blocks::velocity_consensus, m)?)?;
    m.add_function(wrap_pyfunction!(log::read_log, m)?)?;
    m.add_class::<estimator_blocks::FixedTimeDifferentiator>()?;
    m.add_class::<potential_blocks::CollisionConnectivity>()?;
    m.add_class::<potential_blocks::ObstaclePotential>()?;
    m.add_class::<potential_blocks::RangeWeight>()?;
    m.add_class::<estimator_blocks::DisturbanceObserver>()?;
    m.add_class::<performance_blocks::PerformanceEnvelope>()?;
    m.add_function(wrap_pyfunction!(performance_blocks::transform_error, m)?)?;
    m.add_class::<performance_blocks::AuxiliarySystem>()?;
    Ok(())
}

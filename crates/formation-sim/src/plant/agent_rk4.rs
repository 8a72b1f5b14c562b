//! One classic Runge-Kutta 4 step of one drone's state, on stack buffers: what a swarm of
//! independent drones steps each of them with, bit for bit the same numbers as the
//! swarm-wide RK4 of the integrator.

/// Most state values of one agent that [`rk4_step_of_one_agent`] takes (stage buffers on the stack).
pub(crate) const MAX_AGENT_STATE: usize = 16;

/// The stage times of one RK4 step from `t`: `t`, `t + h/2` (stages 2 and 3), `t + h`.
pub(crate) fn stage_times(t: f64, h: f64) -> [f64; 3] {
    [t, t + 0.5 * h, t + h]
}

/// One RK4 step of `h` of a state `x` (at most [`MAX_AGENT_STATE`] values) whose
/// derivative `f(stage, x, dx)` reads `x` only, `stage` indexing [`stage_times`]: the
/// operations `integrate::Rk4::advance` does to these values across the whole state (`axpy`,
/// `combine`), in the same order, so the numbers are the same bit for bit.
pub(crate) fn rk4_step_of_one_agent(x: &mut [f64], h: f64, mut f: impl FnMut(usize, &[f64], &mut [f64])) {
    let n = x.len();
    let mut k = [[0.0; MAX_AGENT_STATE]; 4];
    let mut tmp = [0.0; MAX_AGENT_STATE];
    let [k1, k2, k3, k4] = &mut k;
    let (k1, k2, k3, k4, tmp) = (&mut k1[..n], &mut k2[..n], &mut k3[..n], &mut k4[..n], &mut tmp[..n]);
    let half = 0.5 * h;
    f(0, x, k1);
    tmp.iter_mut().zip(x.iter()).zip(k1.iter()).for_each(|((o, xi), ki)| *o = xi + half * ki);
    f(1, tmp, k2);
    tmp.iter_mut().zip(x.iter()).zip(k2.iter()).for_each(|((o, xi), ki)| *o = xi + half * ki);
    f(1, tmp, k3);
    tmp.iter_mut().zip(x.iter()).zip(k3.iter()).for_each(|((o, xi), ki)| *o = xi + h * ki);
    f(2, tmp, k4);
    for (i, xi) in x.iter_mut().enumerate() {
        *xi += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

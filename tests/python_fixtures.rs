//! Fixtures for the Python block tests (`python/tests/test_fixtures.py`): inputs and the
//! outputs the Rust blocks of formation-core give for them, in `python/tests/data/blocks.json`.
//! This test regenerates the file's content and fails when the committed file differs, so the
//! fixtures cannot go stale; `FORMATION_BLESS=1 cargo test --test python_fixtures` rewrites it.

use formation_core::ObstacleReading;
use formation_core::graph::velocity_consensus;
use formation_core::graph::{RangeWeight, RangeWeightParams};
use formation_core::observer::{
    DisturbanceObserver, EdoParams, FixedTimeDifferentiator, FixedTimeDifferentiatorParams,
};
use formation_core::observer::{Eso, EsoGainForm, EsoParams};
use formation_core::performance::{Envelope, EnvelopeKind, EnvelopeParams, ErrorSide, transform_error};
use formation_core::potential::{BarrierParams, BarrierPotential};
use formation_core::potential::{
    CollisionConnectivity, CollisionConnectivityParams, ObstaclePotential, ObstaclePotentialParams, PairPotentialForm,
};
use formation_core::saturation::AuxiliarySystem;
use formation_core::saturation::{AntiWindup, AntiWindupParams, saturate_norm};
use formation_core::{Message, Received, Vec3};
use serde_json::{Value, json};

const PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/python/tests/data/blocks.json");

fn v(x: &Vec3<f64>) -> Value {
    json!([x.x, x.y, x.z])
}

/// A deterministic, non-trivial input: `scale * [sin(k a), cos(k b), sin(k c + 1)]`.
fn input(k: usize, scale: f64) -> Vec3<f64> {
    let k = k as f64;
    Vec3::new((0.7 * k).sin(), (1.3 * k).cos(), (0.4 * k + 1.0).sin()) * scale
}

fn eso_case(mass: f64, delta: f64, l: [f64; 3], gain_form: EsoGainForm, form: &str) -> Value {
    let dt = 0.01;
    let mut eso = Eso::new(EsoParams { delta, l, gain_form }, mass).expect("valid ESO");
    let (mut steps, mut outputs) = (Vec::new(), Vec::new());
    for k in 0..80 {
        let (p, a) = (input(k, 5.0) + Vec3::new(k as f64 * 0.3, 0.0, 0.0), input(k + 7, 2.0));
        let ok = eso.update(&p, &a, dt);
        steps.push(json!({ "position": v(&p), "acceleration": v(&a) }));
        outputs.push(json!({
            "ok": ok, "position": v(&eso.position()), "velocity": v(&eso.velocity()),
            "disturbance": v(&eso.disturbance()),
        }));
    }
    json!({ "mass": mass, "delta": delta, "l": l, "gain_form": form, "dt": dt, "steps": steps, "outputs": outputs })
}

fn fixtures() -> Value {
    let eso = vec![
        eso_case(210.0, 0.2, [2.0, 0.1, 0.1], EsoGainForm::HighGain, "high_gain"),
        eso_case(1.5, 0.1, [3.0, 3.0, 1.0], EsoGainForm::Bandwidth, "bandwidth"),
    ];
    let (gain, safety_distance) = (2.0, 10.0);
    let barrier = BarrierPotential::new(BarrierParams { gain, safety_distance }).expect("valid barrier");
    let cases: Vec<Value> = (0..40)
        .map(|k| {
            let p = input(k, 4.0 + 0.8 * k as f64);
            let g = barrier.gradient(&p);
            json!({ "p_ij": v(&p), "value": barrier.value(&p), "gradient": v(&g.gradient), "breached": g.breached })
        })
        .collect();
    let saturation: Vec<Value> = (0..30)
        .map(|k| {
            let (u, max_norm) = (input(k, 10.0 * (1.0 + k as f64 / 10.0)), 12.0);
            let s = saturate_norm(u, max_norm);
            json!({ "u": v(&u), "max_norm": max_norm, "output": v(&s.output), "deficiency": v(&s.deficiency),
                    "saturated": s.saturated })
        })
        .collect();
    let params = AntiWindupParams { gain: 0.5, initial: [1.0, 1.0, 1.0], floor: 1e-3 };
    let mut aw = AntiWindup::new(params).expect("valid anti-windup");
    let (mut steps, mut outputs) = (Vec::new(), Vec::new());
    for k in 0..50 {
        let (vel, deficiency, dt) = (input(k, 30.0), input(k + 3, 20.0), 0.01);
        let ok = aw.update(&vel, &deficiency, dt);
        steps.push(json!({ "velocity": v(&vel), "deficiency": v(&deficiency), "dt": dt }));
        outputs.push(json!({ "ok": ok, "state": v(&aw.state()), "compensation": v(&aw.compensation()) }));
    }
    let anti_windup = json!({ "gain": params.gain, "initial": params.initial, "floor": params.floor, "steps": steps, "outputs": outputs });
    let consensus: Vec<Value> = (0..20)
        .map(|k| {
            let own = input(k, 50.0);
            let count = 1 + k % 4;
            let velocities: Vec<Vec3<f64>> = (0..count).map(|j| input(k * 5 + j + 1, 50.0)).collect();
            let weights: Vec<f64> = (0..count).map(|j| 1.0 + j as f64 * 1.5).collect();
            let received: Vec<Received<f64>> = velocities
                .iter()
                .zip(&weights)
                .enumerate()
                .map(|(j, (vj, &weight))| Received { weight, message: Message::new(j as u16, 0.0, Vec3::zeros(), *vj) })
                .collect();
            let c = velocity_consensus(&own, &received);
            json!({ "own_velocity": v(&own), "velocities": velocities.iter().map(v).collect::<Vec<_>>(),
                    "weights": weights, "force": v(&c.force), "skipped": c.skipped })
        })
        .collect();
    json!({
        "about": "written by tests/python_fixtures.rs from formation-core (f64); compared by python/tests/test_fixtures.py",
        "tolerance": { "relative": 1e-12, "absolute": 1e-12 },
        "eso": eso,
        "barrier": { "gain": gain, "safety_distance": safety_distance, "cases": cases },
        "saturate_norm": saturation,
        "anti_windup": anti_windup,
        "velocity_consensus": consensus,
        "p2_p3": fixtures_p2_p3(),
    })
}

/// The P3 differentiator run on a target moving along `p0 + v t + a t^2 / 2` plus a wobble.
fn differentiator_case() -> Value {
    let params = FixedTimeDifferentiatorParams::<f64>::default();
    let mut ftd = FixedTimeDifferentiator::new(params).expect("valid differentiator");
    let dt = 0.02;
    let (mut steps, mut outputs) = (Vec::new(), Vec::new());
    for k in 0..100 {
        let t = k as f64 * dt;
        let measured = Vec3::new(3.0 + 2.0 * t, -1.0 + 0.5 * t * t, 4.0) + input(k, 0.05);
        let ok = ftd.update(&measured, dt);
        let e = ftd.estimate();
        steps.push(json!({ "measured": v(&measured) }));
        outputs.push(json!({ "ok": ok, "position": v(&e.position), "velocity": v(&e.velocity),
                             "acceleration": v(&e.acceleration) }));
    }
    json!({ "alpha": params.alpha, "beta": params.beta, "kappa": params.kappa, "kappa_bar": params.kappa_bar,
            "substeps": params.substeps, "dt": dt, "steps": steps, "outputs": outputs })
}

fn collision_case(attraction: bool) -> Value {
    let (body_radius, avoidance_radius, sensing_range) = (10.0, 20.0, 100.0);
    let w = CollisionConnectivity::new(CollisionConnectivityParams {
        body_radius,
        avoidance_radius,
        sensing_range,
        attraction,
        form: PairPotentialForm::RatioOfExponential,
    })
    .expect("valid collision/connectivity potential");
    let cases: Vec<Value> = (0..40)
        .map(|k| {
            let p = input(k, 12.0 + 2.5 * k as f64);
            let d = p.norm();
            let g = w.gradient(&p);
            json!({ "p_ij": v(&p), "d": d, "phi": w.phi(d), "value": w.value(d), "gradient": v(&g.gradient),
                    "breached": g.breached })
        })
        .collect();
    json!({ "body_radius": body_radius, "avoidance_radius": avoidance_radius, "sensing_range": sensing_range,
            "attraction": attraction, "rest_distance": w.rest_distance(), "cases": cases })
}

fn obstacle_case() -> Value {
    let params =
        ObstaclePotentialParams { body_radius: 10.0, margin: 2.0, sensing_range: 100.0, gain: 1.0, varpi: 1.5 };
    let o = ObstaclePotential::new(params).expect("valid obstacle potential");
    let scalars: Vec<Value> = (0..30)
        .map(|k| {
            let s = 15.0 + 3.5 * k as f64;
            json!({ "s": s, "phi": o.phi(s), "value": o.value(s) })
        })
        .collect();
    let terms: Vec<Value> = (0..15)
        .map(|k| {
            let readings: Vec<ObstacleReading<f64>> = (0..1 + k % 3)
                .map(|j| ObstacleReading {
                    distance: 18.0 + 7.0 * (k + j) as f64,
                    normal: input(k * 3 + j, 1.0).normalize(),
                })
                .collect();
            let t = o.term(&readings);
            json!({ "distances": readings.iter().map(|r| r.distance).collect::<Vec<_>>(),
                    "normals": readings.iter().map(|r| v(&r.normal)).collect::<Vec<_>>(),
                    "acceleration": v(&t.acceleration), "breached": t.breached, "non_finite": t.non_finite })
        })
        .collect();
    json!({ "body_radius": params.body_radius, "margin": params.margin, "sensing_range": params.sensing_range,
            "gain": params.gain, "varpi": params.varpi, "barrier": o.barrier(), "scalars": scalars, "terms": terms })
}

fn edo_case() -> Value {
    let params = EdoParams { l: [5.0, 50.0, 100.0], phi_gain: 0.5 };
    let mut edo = DisturbanceObserver::new(params).expect("valid EDO");
    let dt = 0.01;
    edo.warm_start(input(0, 1.0));
    let (mut steps, mut outputs) = (Vec::new(), Vec::new());
    for k in 0..100 {
        let (rate, model) = (input(k, 1.0 + 0.02 * k as f64), input(k + 11, 3.0));
        let e = edo.update(rate, model, dt);
        steps.push(json!({ "rate": v(&rate), "model": v(&model) }));
        outputs.push(
            json!({ "disturbance": v(&e.disturbance), "rate": v(&e.rate), "non_finite_input": e.non_finite_input }),
        );
    }
    json!({ "l": params.l, "phi_gain": params.phi_gain, "warm_start": v(&input(0, 1.0)), "dt": dt,
            "steps": steps, "outputs": outputs })
}

fn envelope_case(kind: EnvelopeKind, name: &str) -> Value {
    let params =
        EnvelopeParams { rho_0: 0.5, rho_inf: 0.3, alpha: 0.5, gamma_1: 5.0, gamma_2: 2.0, gamma_3: 2.0, delta: 0.8 };
    let env = Envelope::new(params, kind).expect("valid envelope");
    let cases: Vec<Value> = (0..30)
        .map(|k| {
            let (t, e, e_dot) = (0.25 * k as f64, 0.6 * (0.7 * k as f64).sin(), (1.1 * k as f64).cos());
            let at = env.at(t, e, e_dot);
            json!({ "t": t, "e": e, "e_dot": e_dot, "rho": at.rho, "rho_dot": at.rho_dot, "widest": env.widest(t),
                    "contains_positive": env.contains(t, e, true), "contains_negative": env.contains(t, e, false) })
        })
        .collect();
    json!({ "kind": name, "rho_0": params.rho_0, "rho_inf": params.rho_inf, "alpha": params.alpha,
            "gamma_1": params.gamma_1, "gamma_2": params.gamma_2, "gamma_3": params.gamma_3, "delta": params.delta,
            "cases": cases })
}

fn transform_cases() -> Vec<Value> {
    (0..40)
        .map(|k| {
            let (e, e_dot, rho, rho_dot, delta) =
                (0.6 * (0.7 * k as f64).sin(), (1.3 * k as f64).cos(), 0.5, -0.1, 0.8);
            let (side, name) =
                if k % 2 == 0 { (ErrorSide::Positive, "positive") } else { (ErrorSide::Negative, "negative") };
            let t = transform_error(e, e_dot, rho, rho_dot, delta, side);
            json!({ "e": e, "e_dot": e_dot, "rho": rho, "rho_dot": rho_dot, "delta": delta, "side": name,
                    "xi": t.xi, "e_term": t.e_term, "xi_dot": t.xi_dot, "breached": t.breached })
        })
        .collect()
}

fn auxiliary_case() -> Value {
    let k_h = 5.0;
    let mut aux = AuxiliarySystem::new(k_h).expect("valid auxiliary system");
    let (mut steps, mut outputs) = (Vec::new(), Vec::new());
    for k in 0..50 {
        let (g, delta_u, dt) = (input(k, 2.0).abs(), input(k + 5, 4.0), 0.01);
        let h = aux.update(g, delta_u, dt);
        steps.push(json!({ "g": v(&g), "delta_u": v(&delta_u), "dt": dt }));
        outputs.push(json!({ "h": v(&h) }));
    }
    json!({ "k_h": k_h, "steps": steps, "outputs": outputs })
}

fn range_weight_case() -> Value {
    let (sensing_range, decay_rate) = (100.0, 0.5);
    let w = RangeWeight::new(RangeWeightParams { sensing_range, decay_rate }).expect("valid range weight");
    let cases: Vec<Value> =
        (0..30).map(|k| json!({ "distance": 4.0 * k as f64, "weight": w.weight(4.0 * k as f64) })).collect();
    json!({ "sensing_range": sensing_range, "decay_rate": decay_rate, "cases": cases })
}

/// The P2 and P3 blocks bound in `python/src/` (`estimator_blocks.rs`, `potential_blocks.rs`,
/// `performance_blocks.rs`).
fn fixtures_p2_p3() -> Value {
    json!({
        "fixed_time_differentiator": differentiator_case(),
        "collision_connectivity": [collision_case(true), collision_case(false)],
        "obstacle": obstacle_case(),
        "range_weight": range_weight_case(),
        "disturbance_observer": edo_case(),
        "envelope": [envelope_case(EnvelopeKind::Adaptive, "adaptive"), envelope_case(EnvelopeKind::Fixed, "fixed")],
        "transform_error": transform_cases(),
        "auxiliary_system": auxiliary_case(),
    })
}

#[test]
fn the_python_block_fixtures_are_what_the_rust_blocks_give_now() {
    let text = serde_json::to_string(&fixtures()).expect("serialisable") + "\n";
    if std::env::var_os("FORMATION_BLESS").is_some() {
        std::fs::write(PATH, &text).expect("write the fixtures");
    }
    let committed = std::fs::read_to_string(PATH).unwrap_or_default();
    assert!(
        committed == text,
        "{PATH} is stale: the Rust blocks give other values now; regenerate it with \
         `FORMATION_BLESS=1 cargo test --test python_fixtures` and commit it"
    );
}

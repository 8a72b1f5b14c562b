//! A campaign's neighbourhood of its scenario: each run moves every drone's start by draws
//! from its own seed (uniform in `[-a, a]`), so a claim is counted around its scenario, not
//! only at it. The draws come from a stream of their own, so the run's other random streams
//! are those of the unperturbed scenario with that seed.

use serde::Deserialize;
use toml::Value;

use crate::rng::Rng;

/// The stream of the start draws (apart from every stream a run uses).
const PERTURBATION_STREAM: u64 = 0x6e65_6967_6862_6f72;

/// How far each drone's start may move (each a half-width of a uniform draw; 0: not moved).
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    /// horizontal position, on x and y independently [m]
    #[serde(default)]
    pub position: f64,
    /// altitude [m]
    #[serde(default)]
    pub altitude: f64,
    /// heading, the velocity turned about the vertical [deg]
    #[serde(default)]
    pub heading_deg: f64,
    /// speed [m/s]
    #[serde(default)]
    pub speed: f64,
}

impl Perturbation {
    /// Parses `position=20,heading_deg=10,speed=2` (the `--perturb` argument).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut p = Self::default();
        for item in text.split(',').filter(|s| !s.trim().is_empty()) {
            let (k, v) = item.split_once('=').ok_or_else(|| format!("--perturb `{item}`: expected KEY=VALUE"))?;
            let v: f64 = v.trim().parse().map_err(|_| format!("--perturb `{item}`: `{v}` is not a number"))?;
            match k.trim() {
                "position" => p.position = v,
                "altitude" => p.altitude = v,
                "heading_deg" => p.heading_deg = v,
                "speed" => p.speed = v,
                other => return Err(format!("--perturb: unknown `{other}` (position, altitude, heading_deg, speed)")),
            }
        }
        p.check()?;
        Ok(p)
    }

    /// Every half-width finite and not negative.
    pub fn check(&self) -> Result<(), String> {
        let all = [
            ("position", self.position),
            ("altitude", self.altitude),
            ("heading_deg", self.heading_deg),
            ("speed", self.speed),
        ];
        match all.iter().find(|(_, v)| !(v.is_finite() && *v >= 0.0)) {
            Some((k, v)) => Err(format!("perturb.{k}: must be finite and not negative, got {v}")),
            None => Ok(()),
        }
    }

    /// Whether anything moves.
    pub fn is_none(&self) -> bool {
        *self == Self::default()
    }

    /// Moves the `[[agents]]` of `doc` by the draws of `seed`.
    pub fn apply(&self, doc: &mut Value, seed: u64) -> Result<(), String> {
        if self.is_none() {
            return Ok(());
        }
        let mut rng = Rng::new(seed, PERTURBATION_STREAM);
        let agents =
            doc.get_mut("agents").and_then(Value::as_array_mut).ok_or("perturb: the scenario has no [[agents]]")?;
        for (i, agent) in agents.iter_mut().enumerate() {
            let table = agent.as_table_mut().ok_or_else(|| format!("agents[{i}] is not a table"))?;
            let mut draw = |a: f64| if a > 0.0 { rng.uniform_in(-a, a) } else { 0.0 };
            let moves = [draw(self.position), draw(self.position), draw(self.altitude)];
            let (turn, faster) = (draw(self.heading_deg), draw(self.speed));
            shift(table, "position", &moves, i)?;
            if let Some(speed) = table.get_mut("speed") {
                add(speed, faster);
                if let Some(h) = table.get_mut("heading_deg") {
                    add(h, turn);
                } else if turn != 0.0 {
                    table.insert("heading_deg".into(), Value::Float(turn));
                }
            } else if let Some(v) = table.get_mut("velocity") {
                turn_and_speed(v, turn.to_radians(), faster, i)?;
            }
        }
        Ok(())
    }
}

/// `x += d` on a number.
fn add(x: &mut Value, d: f64) {
    match x {
        Value::Float(f) => *f += d,
        Value::Integer(n) => *x = Value::Float(*n as f64 + d),
        _ => {}
    }
}

/// Adds `d` to the three components of `table[key]`.
fn shift(table: &mut toml::Table, key: &str, d: &[f64; 3], i: usize) -> Result<(), String> {
    let v = table.get_mut(key).and_then(Value::as_array_mut).filter(|a| a.len() == 3);
    let v = v.ok_or_else(|| format!("perturb: agents[{i}].{key} is not three numbers"))?;
    v.iter_mut().zip(d).for_each(|(x, d)| add(x, *d));
    Ok(())
}

/// Turns a velocity vector by `turn` [rad] about the vertical and changes its horizontal
/// speed by `faster` [m/s].
fn turn_and_speed(v: &mut Value, turn: f64, faster: f64, i: usize) -> Result<(), String> {
    let a = v.as_array_mut().filter(|a| a.len() == 3).ok_or_else(|| format!("perturb: agents[{i}].velocity"))?;
    let n: Vec<f64> = a.iter().map(|x| x.as_float().or(x.as_integer().map(|k| k as f64)).unwrap_or(f64::NAN)).collect();
    let ground = n[0].hypot(n[1]);
    let scale = if ground > 0.0 { ((ground + faster) / ground).max(0.0) } else { 1.0 };
    let (s, c) = turn.sin_cos();
    a[0] = Value::Float(scale * (c * n[0] - s * n[1]));
    a[1] = Value::Float(scale * (s * n[0] + c * n[1]));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_draws_stay_inside_their_bounds_and_follow_the_seed() {
        let text = "[[agents]]\nposition = [0.0, 0.0, 100.0]\nspeed = 60.0\nheading_deg = 0.0\n";
        let p = Perturbation::parse("position=20,heading_deg=10,speed=2").expect("parses");
        let moved = |seed| {
            let mut doc: Value = toml::from_str(text).expect("toml");
            p.apply(&mut doc, seed).expect("applies");
            doc
        };
        let (a, b) = (moved(1), moved(1));
        assert_eq!(a, b, "the same seed moves the same way");
        assert_ne!(a, moved(2));
        for seed in 0..50 {
            let d = moved(seed);
            let pos = d["agents"][0]["position"].as_array().expect("position");
            assert!(pos[0].as_float().expect("x").abs() <= 20.0 && pos[2].as_float() == Some(100.0));
            assert!((d["agents"][0]["speed"].as_float().expect("speed") - 60.0).abs() <= 2.0);
            assert!(d["agents"][0]["heading_deg"].as_float().expect("heading").abs() <= 10.0);
        }
        assert!(Perturbation::parse("position=-1").is_err() && Perturbation::parse("spin=1").is_err());
    }
}

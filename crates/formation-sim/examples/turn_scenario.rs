//! Writes a scenario with its whole world turned about the vertical axis.
//!
//! usage: cargo run --release -p formation-sim --example turn_scenario -- IN.toml DEGREES OUT.toml [LAW]
//!
//! `LAW` (`auxiliary` or `printed_direction`) sets P0's anti-windup law; with
//! `printed_direction`, `xi(0)` is left at P0 Table 1's `[1, 1, 1]` in the fixed axes, as the
//! printed law has it, instead of turning with the world.

use formation_core::control::AntiWindupLaw;
use formation_sim::Scenario;
use formation_sim::scenario::ControllerConfig;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, input, degrees, output, rest @ ..] = args.as_slice() else {
        return Err("usage: turn_scenario IN.toml DEGREES OUT.toml [auxiliary|printed_direction]".into());
    };
    let degrees: f64 = degrees.parse()?;
    let mut scenario = Scenario::from_file(input)?.rotated_about_vertical(degrees)?;
    if let (Some(law), ControllerConfig::CollisionFreeFormation(c)) = (rest.first(), &mut scenario.controller) {
        c.anti_windup.law = match law.as_str() {
            "auxiliary" => AntiWindupLaw::Auxiliary,
            "printed_direction" => AntiWindupLaw::PrintedDirection,
            other => return Err(format!("unknown law `{other}`").into()),
        };
        c.anti_windup.initial = match c.anti_windup.law {
            AntiWindupLaw::Auxiliary => [0.0; 3],
            AntiWindupLaw::PrintedDirection => [1.0; 3],
        };
    }
    scenario.name = format!("{}_turned_{degrees}", scenario.name);
    std::fs::write(output, toml::to_string(&scenario)?)?;
    Ok(())
}

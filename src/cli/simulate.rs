//! `musclelab simulate`: the plant alone under a constant command.

use std::io::{BufWriter, Write};

use clap::Args;

use musclelab::preset;
use musclelab::sim::{Activation, ArmState};
use musclelab::{Error, Result};

/// Longest `--duration` accepted, s.
const MAX_DURATION: f64 = 3600.0;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Six activations in [0,1], comma-separated: shoulder flexor, shoulder
    /// extensor, elbow flexor, elbow extensor, bi-articular flexor, extensor.
    #[arg(long, value_name = "A1,..,A6", value_parser = parse_activation, allow_hyphen_values = true)]
    activation: Activation,
    /// Simulated time, s (rows every control step from 0 to this, inclusive).
    #[arg(long, default_value_t = 1.0, value_parser = parse_duration, allow_hyphen_values = true)]
    duration: f64,
    /// Preset name or path to a .ron file (the arm, the muscles and the
    /// force field, on throughout whatever its schedule, come from it).
    #[arg(long, default_value = preset::DEFAULT_PRESET)]
    preset: String,
}

fn parse_activation(text: &str) -> std::result::Result<Activation, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 6 {
        return Err(format!(
            "expected 6 comma-separated activations, got {}",
            parts.len()
        ));
    }
    let mut u = Activation::zeros();
    for (i, p) in parts.iter().enumerate() {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("activation {} `{p}` is not a number", i + 1))?;
        if !(0.0..=1.0).contains(&v) {
            return Err(format!("activation {} = {p} is outside [0, 1]", i + 1));
        }
        u[i] = v;
    }
    Ok(u)
}

fn parse_duration(text: &str) -> std::result::Result<f64, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number of seconds"))?;
    if !(v > 0.0 && v <= MAX_DURATION) {
        return Err(format!("must be in (0, {MAX_DURATION}] s, got {text}"));
    }
    Ok(v)
}

pub fn run(args: &SimulateArgs) -> Result<()> {
    let config = preset::load(&args.preset)?;
    let plant = config.plant.with_field(config.task.force_field());
    let steps = (args.duration / plant.dt + 1e-9).floor() as usize;
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let io = |e: std::io::Error| {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            super::exit_on_write_error(&e);
        }
        Error::failure(format!("writing the CSV: {e}"))
    };
    writeln!(
        out,
        "t,theta1,theta2,dtheta1,dtheta2,hand_x,hand_y,T1,T2,T3,T4,T5,T6"
    )
    .map_err(io)?;
    let mut state = ArmState::at_rest(plant.reference_posture);
    for k in 0..=steps {
        if k > 0 {
            state = plant.step(&state, &args.activation);
        }
        if !state.is_finite() {
            return Err(Error::failure(format!(
                "the simulation diverged at t = {} s",
                k as f64 * plant.dt
            )));
        }
        let hand = plant.arm.hand(&state.angle);
        let tension = plant.tension(&state, &args.activation);
        let t = (k as f64 * plant.dt * 1e9).round() / 1e9;
        write!(out, "{t}").map_err(io)?;
        for v in state
            .to_array()
            .iter()
            .chain(hand.iter())
            .chain(tension.iter())
        {
            write!(out, ",{v}").map_err(io)?;
        }
        writeln!(out).map_err(io)?;
    }
    out.flush().map_err(io)
}

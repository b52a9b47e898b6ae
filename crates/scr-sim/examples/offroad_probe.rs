//! The off-road probe of `torcs-reference/offroad-grass-e-track-2.csv`,
//! driven here with its exact control law, against TORCS's recording:
//! mean acceleration on the grass, the rear wheels' tick-to-tick spin
//! change, the spread of the spin difference and of `z`. The "smooth"
//! column is the same run with every surface's roughness set to 0.
//!
//! `cargo run -p scr-sim --release --example offroad_probe -- [path/to/offroad-grass-e-track-2.csv]`

use scr_proto::SensorFrame;
use scr_sim::bot::offroad_probe::{self, PhaseFigures, ProbePhase, ProbeTick};
use scr_sim::track::Track;
use scr_sim::world::{SimConfig, Simulation};

/// A table row: label, the figure it shows, decimals.
type Row = (&'static str, fn(&PhaseFigures) -> f64, usize);

/// The probe driven from the grid on `track` until distRaced reaches 580 m.
fn run(track: Track) -> Vec<ProbeTick> {
    let mut sim = Simulation::new(track, SimConfig::default());
    let mut frame = SensorFrame::default();
    let mut ticks = Vec::new();
    for _ in 0..5000 {
        sim.sensors_into(&mut frame);
        let Some(action) = offroad_probe::drive(&frame) else {
            break;
        };
        ticks.extend(ProbeTick::of(&frame));
        sim.step(&action);
    }
    ticks
}

fn main() {
    let arg = std::env::args().nth(1);
    if arg.as_deref() == Some("--help") {
        println!("usage: offroad_probe [path/to/offroad-grass-e-track-2.csv]");
        return;
    }
    let path = arg.unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/torcs-reference/offroad-grass-e-track-2.csv"
        )
        .to_string()
    });
    let torcs = std::fs::read_to_string(&path)
        .map_err(|e| format!("{path}: {e}"))
        .and_then(|text| offroad_probe::read_recording(&text, &path));
    let torcs = match torcs {
        Ok(t) => Some(t),
        Err(e) => {
            eprintln!("no TORCS column: {e}");
            None
        }
    };
    let track = Track::builtin("e-track-2").expect("built-in track");
    let mut smooth = track.data().clone();
    for m in smooth.surfaces.values_mut() {
        m.roughness = 0.0;
    }
    let ours = run(track);
    let flat = run(Track::from_data(smooth).expect("same track, smooth"));

    println!("| phase | metric | ours | TORCS | ratio | ours, smooth surfaces |");
    println!("| --- | --- | ---: | ---: | ---: | ---: |");
    for (phase, name) in [
        (ProbePhase::Coast, "B, coast in neutral"),
        (ProbePhase::Throttle, "C, throttle 0.4"),
    ] {
        let get = |t: &[ProbeTick]| offroad_probe::phase_figures(t, phase);
        let (o, f) = (get(&ours), get(&flat));
        let t = torcs.as_deref().and_then(get);
        let rows: [Row; 4] = [
            ("mean acceleration (m/s²)", |x| x.mean_accel, 3),
            (
                "rear wheels' spin change per tick (rad/s)",
                |x| x.rear_spin_step,
                3,
            ),
            (
                "spread of rear − front spin (rad/s)",
                |x| x.spin_difference_spread,
                3,
            ),
            ("spread of z (mm)", |x| 1000.0 * x.z_spread, 2),
        ];
        for (label, value, digits) in rows {
            let show = |x: Option<PhaseFigures>| {
                x.map_or("–".to_string(), |x| format!("{:.*}", digits, value(&x)))
            };
            let ratio = match (o, t) {
                (Some(o), Some(t)) => format!("{:.3}", value(&o) / value(&t)),
                _ => "–".to_string(),
            };
            println!(
                "| {name} | {label} | {} | {} | {ratio} | {} |",
                show(o),
                show(t),
                show(f)
            );
        }
    }
}

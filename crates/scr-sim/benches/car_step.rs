//! One 20 ms control step (10 physics steps at 500 Hz) of the car on flat
//! ground, cornering at speed so that every tyre works in combined slip.
//!
//! `cargo bench -p scr-sim --bench car_step`

use criterion::{Criterion, criterion_group, criterion_main};
use scr_sim::car::fidelity::E_TRACK_5_ASPHALT;
use scr_sim::car::{Car, CarParams, Controls};
use scr_sim::surface::FlatGround;
use std::hint::black_box;

fn car_step(c: &mut Criterion) {
    let ground = FlatGround(E_TRACK_5_ASPHALT);
    let mut car = Car::new(CarParams::trb1(), 0.0, 0.0, 0.0);
    let launch = Controls {
        accel: 1.0,
        brake: 0.0,
        steer: 0.0,
        gear: 1,
        clutch: 0.0,
    };
    for k in 0..300 {
        let gear = 1 + (k / 60).min(3);
        car.step_control(&Controls { gear, ..launch }, &ground, 0.020);
    }
    let cornering = Controls {
        accel: 0.6,
        brake: 0.0,
        steer: 0.2,
        gear: 4,
        clutch: 0.0,
    };
    let start = car.clone();
    c.bench_function("car step_control 20 ms (10 substeps)", |b| {
        let mut car = start.clone();
        let mut n = 0u32;
        b.iter(|| {
            n += 1;
            if n.is_multiple_of(2000) {
                car = start.clone();
            }
            car.step_control(black_box(&cornering), &ground, 0.020);
            black_box(car.state().vx)
        })
    });
}

criterion_group!(benches, car_step);
criterion_main!(benches);

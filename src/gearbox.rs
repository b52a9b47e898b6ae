//! `--gearbox`: which automatic gearbox shifts for the learners. The thesis says only
//! that "the gearbox was set to automatic" (§4.3), with no shift points.

use scr_env::GearShifter;

/// An automatic gearbox a run can drive with (`[experiment.env.action.gears]` in
/// `config.toml` holds its shift points).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Gearbox {
    /// The SCR championship's `SimpleDriver`: up at 5000–7000 rpm (52–73 % of the
    /// trb1's limiter), the default of both tasks.
    Championship,
    /// Up just under the limiter, as the reference bot and `torcs-reference/`'s documented
    /// driver shift: 100 to 200 km/h in 5.7 s instead of 9.6 s
    /// (`cargo run --release -p scr-env --example gear_shifter`).
    Limiter,
}

impl Gearbox {
    /// The flag's spelling.
    pub fn name(self) -> &'static str {
        match self {
            Self::Championship => "championship",
            Self::Limiter => "limiter",
        }
    }

    /// Its shift points.
    pub fn shifter(self) -> GearShifter {
        match self {
            Self::Championship => GearShifter::championship(),
            Self::Limiter => GearShifter::at_the_limiter(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limiter_gearbox_shifts_later_than_the_championship_one_in_every_gear() {
        let (early, late) = (Gearbox::Championship.shifter(), Gearbox::Limiter.shifter());
        for g in 0..5 {
            assert!(late.up_rpm[g] > early.up_rpm[g], "gear {}", g + 1);
        }
        // At 8000 rpm in 3rd: the championship gearbox is in 4th already, the limiter's stays.
        assert_eq!(early.gear(3, 8000.0), 4);
        assert_eq!(late.gear(3, 8000.0), 3);
    }
}

//! Properties: no parser panics on any bytes, and encode → parse gives the
//! value back within the 6-significant-digit wire precision.

use proptest::prelude::*;
use scr_proto::number::{format_float, parse_float, parse_int};
use scr_proto::{
    Action, Control, IdMatch, Identification, SensorFrame, ServerMessage, Strictness,
    parse_server_message,
};

/// A real captured message, for mutation-based inputs.
const CAPTURED: &[u8] = b"(angle -0.00285131)(curLapTime -0.982)(damage 0)(distFromStart 5355.5)(distRaced 0)(fuel 94)(gear 0)(lastLapTime 0)(opponents 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200 200)(racePos 1)(rpm 942.478)(speedX 0.000490489)(speedY 0.00175112)(speedZ -2.65566e-05)(track 4.00009 4.13803 4.61131 5.64089 7.96086 11.6046 15.2924 22.669 44.4473 200 94.8815 46.8272 31.2419 23.575 16.0793 11.346 9.25279 8.2885 7.99996)(trackPos 0.333322)(wheelSpinVel 0 0 0 0)(z 0.345261)(focus -1 -1 -1 -1 -1)\0";

/// Feeds `bytes` to every parser in the crate.
fn parse_everything(bytes: &[u8]) {
    let mut frame = SensorFrame::default();
    let _ = frame.parse_into(bytes, Strictness::Strict);
    let _ = frame.parse_into(bytes, Strictness::Lenient);
    let _ = parse_server_message(bytes, &mut frame, Strictness::Lenient);
    let _ = ServerMessage::parse(bytes, Strictness::Strict);
    let _ = Control::classify(bytes);
    let _ = Action::parse(bytes);
    let _ = Action::parse_strict(bytes);
    let _ = Identification::parse(bytes);
    let _ = Identification::parse_with(bytes, IdMatch::Exact("SCR"));
    let _ = Identification::parse_with(bytes, IdMatch::Any);
    let _ = Identification::parse_strict(bytes);
    let _ = parse_float(bytes);
    let _ = parse_int(bytes);
}

/// Bytes that look like protocol text, to get past the first `(`.
fn wire_like() -> impl Strategy<Value = Vec<u8>> {
    proptest::collection::vec(
        prop_oneof![
            Just(b'('),
            Just(b')'),
            Just(b' '),
            Just(0u8),
            Just(b'-'),
            Just(b'.'),
            Just(b'e'),
            b'0'..=b'9',
            b'a'..=b'z',
        ],
        0..400,
    )
    .prop_map(|mut v| {
        // Sometimes start from a valid field name or the client id.
        let prefixes: [&[u8]; 4] = [b"(track ", b"(accel ", b"SCR(init ", b"(opponents "];
        let p = prefixes[v.len() % 4];
        v.splice(0..0, p.iter().copied());
        v
    })
}

/// A real message with a few bytes replaced, inserted or cut.
fn mutated_capture() -> impl Strategy<Value = Vec<u8>> {
    (
        proptest::collection::vec((0..CAPTURED.len(), any::<u8>(), 0..3u8), 1..6),
        0..=CAPTURED.len(),
    )
        .prop_map(|(edits, cut)| {
            let mut v = CAPTURED[..cut.max(1)].to_vec();
            for (at, byte, kind) in edits {
                let at = at.min(v.len() - 1);
                match kind {
                    0 => v[at] = byte,
                    1 => v.insert(at, byte),
                    _ => {
                        v.remove(at);
                        if v.is_empty() {
                            v.push(byte);
                        }
                    }
                }
            }
            v
        })
}

/// Reals across the whole double range, with the values servers send most.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1000.0..1000.0f64,
        2 => any::<f64>().prop_filter("finite", |v| v.is_finite()),
        1 => -1e-3..1e-3f64,
        1 => prop_oneof![Just(0.0), Just(-0.0), Just(200.0), Just(-1.0), Just(f64::MAX), Just(5e-324)],
        1 => any::<f32>().prop_filter("finite", |v| v.is_finite()).prop_map(f64::from),
    ]
}

fn reals<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    proptest::collection::vec(real(), N).prop_map(|v| std::array::from_fn(|i| v[i]))
}

/// Damage: a C++ int on the server, or any real except non-whole values
/// in [10^6, 2^31), whose %g text reads back as a whole number that is then
/// written in full (so encoding would not be a fixed point there).
fn damage() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<i32>().prop_map(f64::from),
        real().prop_filter("not a fractional value in [1e6, 2^31)", |v| {
            v.abs() < 1e6 || v.abs() > f64::from(i32::MAX) || v.trunc() == *v
        }),
    ]
}

prop_compose! {
    fn frame()(
        mut scalars in proptest::collection::vec(real(), 13),
        damage in damage(),
        gear in any::<i32>(),
        race_pos in any::<i32>(),
        opponents in reals::<36>(),
        track in reals::<19>(),
        wheel_spin_vel in reals::<4>(),
        focus in reals::<5>(),
    ) -> SensorFrame {
        scalars[2] = damage;
        SensorFrame {
            angle: scalars[0], cur_lap_time: scalars[1], damage: scalars[2], dist_from_start: scalars[3],
            dist_raced: scalars[4], fuel: scalars[5], gear, last_lap_time: scalars[6], opponents, race_pos,
            rpm: scalars[7], speed_x: scalars[8], speed_y: scalars[9], speed_z: scalars[10], track,
            track_pos: scalars[11], wheel_spin_vel, z: scalars[12], focus,
        }
    }
}

/// Equal within half a unit in the 6th significant digit.
fn close(a: f64, b: f64) -> bool {
    a == b
        || (a - b).abs() <= 5.0000001e-6 * a.abs().max(b.abs())
        || (a.abs() < 1e-300 && b.abs() < 1e-300)
}

fn all_close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(&x, &y)| close(x, y))
}

fn frames_close(a: &SensorFrame, b: &SensorFrame) -> bool {
    let scalars = |f: &SensorFrame| {
        [
            f.angle,
            f.cur_lap_time,
            f.damage,
            f.dist_from_start,
            f.dist_raced,
            f.fuel,
            f.last_lap_time,
            f.rpm,
            f.speed_x,
            f.speed_y,
            f.speed_z,
            f.track_pos,
            f.z,
        ]
    };
    a.gear == b.gear
        && a.race_pos == b.race_pos
        && all_close(&scalars(a), &scalars(b))
        && all_close(&a.opponents, &b.opponents)
        && all_close(&a.track, &b.track)
        && all_close(&a.wheel_spin_vel, &b.wheel_spin_vel)
        && all_close(&a.focus, &b.focus)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..1600)) {
        parse_everything(&bytes);
    }

    #[test]
    fn wire_like_bytes_never_panic(bytes in wire_like()) {
        parse_everything(&bytes);
    }

    #[test]
    fn mutated_captures_never_panic(bytes in mutated_capture()) {
        parse_everything(&bytes);
    }

    #[test]
    fn float_text_round_trips(v in real()) {
        let mut buf = [0u8; 16];
        let n = format_float(v, &mut buf);
        let back = parse_float(&buf[..n]).unwrap();
        prop_assert!(close(v, back), "{v:e} -> {} -> {back:e}", String::from_utf8_lossy(&buf[..n]));
        // Formatting is a fixed point after one trip.
        let mut again = [0u8; 16];
        let m = format_float(back, &mut again);
        prop_assert_eq!(&buf[..n], &again[..m]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    #[test]
    fn sensor_frames_round_trip(f in frame()) {
        let mut text = Vec::new();
        f.encode_into(&mut text);
        let back = SensorFrame::parse(&text, Strictness::Strict).unwrap();
        prop_assert!(frames_close(&f, &back), "{f:?}\n{back:?}");
        // Re-encoding the parsed frame reproduces the text exactly.
        let mut again = Vec::new();
        back.encode_into(&mut again);
        prop_assert_eq!(&text, &again);
        // The slice encoder writes the same bytes; the datagram adds one NUL.
        let mut buf = [0u8; 2048];
        let n = f.encode_to_slice(&mut buf).unwrap();
        prop_assert_eq!(&buf[..n], &text[..]);
        let mut datagram = Vec::new();
        ServerMessage::Sensors(f).encode_into(&mut datagram);
        prop_assert_eq!(datagram.len(), text.len() + 1);
        let parsed = match ServerMessage::parse(&datagram, Strictness::Strict).unwrap() {
            ServerMessage::Sensors(s) => s,
            other => panic!("not sensors: {other:?}"),
        };
        prop_assert!(frames_close(&f, &parsed));
    }

    #[test]
    fn actions_round_trip(
        accel in real(), brake in real(), steer in real(), clutch in real(), focus_real in real(),
        gear in any::<i32>(), meta in any::<i32>(), focus_deg in -90i32..=90,
    ) {
        let a = Action { accel, brake, gear, steer, clutch, focus: focus_real, meta };
        let mut text = Vec::new();
        a.encode_into(&mut text);
        let strict = Action::parse_strict(&text).unwrap();
        prop_assert!(all_close(&[a.accel, a.brake, a.steer, a.clutch, a.focus],
            &[strict.accel, strict.brake, strict.steer, strict.clutch, strict.focus]), "{a:?} {strict:?}");
        prop_assert_eq!((strict.gear, strict.meta), (gear, meta));
        // The server's reading: floats in f32 (saturating at FLT_MAX), focus an int.
        let b = Action { focus: f64::from(focus_deg), ..a };
        text.clear();
        b.encode_into(&mut text);
        let server = Action::parse(&text);
        let exact = Action::parse_strict(&text).unwrap();
        prop_assert_eq!((server.gear, server.meta, server.focus), (gear, meta, f64::from(focus_deg)));
        // The text carries 6 significant digits; the server reads that text as an
        // f32, so compare with the f32 of the text's own value (one f32 ulp of slack).
        for (written, got) in [(exact.accel, server.accel), (exact.brake, server.brake), (exact.steer, server.steer), (exact.clutch, server.clutch)] {
            let want = f64::from(strict_f32(written));
            let ulp = f64::from(f32::EPSILON) * want.abs();
            prop_assert!((want - got).abs() <= ulp || (want.abs() < 1e-37 && got.abs() < 1e-37), "{written:e} -> {got:e}");
        }
    }

    #[test]
    fn identifications_round_trip(id in "[A-Za-z0-9_-]{1,12}", angles in reals::<19>()) {
        let ident = Identification::new(id.clone(), angles);
        let mut text = Vec::new();
        ident.encode_into(&mut text);
        let strict = Identification::parse_strict(&text).unwrap();
        prop_assert_eq!(&strict.id, &id);
        prop_assert!(all_close(&strict.angles, &angles));
        // The server accepts any id under IdMatch::Any; angles beyond float range make it fall back.
        let server = Identification::parse_with(&text, IdMatch::Any).unwrap();
        prop_assert_eq!(&server.id, &id);
        if angles.iter().all(|a| a.abs() < 3e38) {
            for (&sent, &got) in angles.iter().zip(&server.angles) {
                let want = f64::from(strict_f32(sent));
                prop_assert!(close(want, got) || (want.abs() < 1e-37 && got.abs() < 1e-37));
            }
        }
        prop_assert_eq!(Identification::parse_with(&text, IdMatch::Exact(&id)).unwrap().id, id);
    }
}

/// `value` as the server's C `float` would hold it (saturating).
fn strict_f32(value: f64) -> f32 {
    (value as f32).clamp(f32::MIN, f32::MAX)
}

//! The server's documented reading of each bad action in
//! `malformed-actions.txt`, reproduced by `Action::parse`, and checked
//! against the gear the server reported in the next sensor message.

mod common;

use common::{Datagram, Dir, datagrams, read_capture};
use scr_proto::{Action, Control, ParseError, SensorFrame, Strictness};

/// The marked datagrams (those after a `# malformed`/`# oversized`/`# the
/// identification` comment) with the server message that answered each.
fn cases() -> Option<Vec<(Datagram, SensorFrame)>> {
    let ds = datagrams(&read_capture("malformed-actions.txt")?);
    let mut out = Vec::new();
    for (i, d) in ds.iter().enumerate() {
        let marked = [
            "malformed action",
            "oversized action",
            "identification string sent again",
        ];
        if d.dir == Dir::ClientToServer && marked.iter().any(|m| d.comment.contains(m)) {
            let reply = ds[i + 1..]
                .iter()
                .find(|r| r.dir == Dir::ServerToClient)
                .expect("a reply");
            assert_eq!(
                Control::classify(&reply.bytes),
                None,
                "line {}: no restart/shutdown follows",
                d.line
            );
            let frame = SensorFrame::parse(&reply.bytes, Strictness::Strict).unwrap();
            out.push((d.clone(), frame));
        }
    }
    assert_eq!(out.len(), 8, "eight marked cases in the capture");
    Some(out)
}

fn defaults_but(f: impl FnOnce(&mut Action)) -> Action {
    let mut a = Action::default();
    f(&mut a);
    a
}

#[test]
fn every_case_reads_as_the_server_read_it() {
    let Some(cases) = cases() else { return };
    let expected: [(&str, Action, i32); 8] = [
        // (what the comment says, the server's reading, gear shown one tick later)
        ("no parentheses", Action::default(), 1),
        ("empty datagram", Action::default(), 1),
        (
            "non-numeric",
            defaults_but(|a| (a.gear, a.steer) = (0, 0.5)),
            0,
        ),
        (
            "unterminated last group",
            defaults_but(|a| a.accel = 1.0),
            1,
        ),
        (
            "out-of-range",
            defaults_but(|a| (a.accel, a.gear, a.steer) = (5.0, 9, -3.0)),
            2, // the simulator refuses gear 9: it stays in 2
        ),
        (
            "unterminated meta",
            defaults_but(|a| (a.accel, a.gear) = (1.0, 2)),
            2,
        ),
        (
            "oversized",
            defaults_but(|a| (a.accel, a.gear) = (1.0, 2)),
            2,
        ),
        ("identification string sent again", Action::default(), 1),
    ];
    for ((datagram, reply), (what, want, gear_after)) in cases.iter().zip(expected) {
        assert!(
            datagram.comment.contains(what),
            "case order: expected {what:?}, comment {:?}",
            datagram.comment
        );
        let got = Action::parse(&datagram.bytes);
        assert_eq!(got, want, "{what}");
        assert!(!got.is_restart(), "{what}: the server did not restart");
        assert_eq!(reply.gear, gear_after, "{what}: gear reported after");
    }
}

#[test]
fn strict_parsing_rejects_what_the_server_silently_repairs() {
    let Some(cases) = cases() else { return };
    let strict: Vec<_> = cases
        .iter()
        .map(|(d, _)| Action::parse_strict(&d.bytes))
        .collect();
    assert!(matches!(
        strict[0],
        Err(ParseError::ExpectedOpen {
            offset: 0,
            found: 'h'
        })
    ));
    assert_eq!(strict[1], Err(ParseError::Empty));
    assert!(matches!(
        strict[2],
        Err(ParseError::BadNumber {
            offset: 7,
            field: "accel",
            index: 0
        })
    ));
    assert!(matches!(
        strict[3],
        Err(ParseError::Unclosed { offset: 27 })
    ));
    // Out of range is still well-formed: the server passes it on unclamped.
    assert_eq!(
        strict[4].unwrap(),
        Action {
            accel: 5.0,
            gear: 9,
            steer: -3.0,
            ..Action::default()
        }
    );
    assert!(matches!(
        strict[5],
        Err(ParseError::Unclosed { offset: 35 })
    ));
    assert_eq!(
        strict[6],
        Err(ParseError::TooLong {
            len: 1503,
            max: 1000
        })
    );
    assert!(matches!(
        strict[7],
        Err(ParseError::ExpectedOpen {
            offset: 0,
            found: 'S'
        })
    ));
}

#[test]
fn oversized_datagram_loses_the_group_after_byte_1000() {
    let Some(cases) = cases() else { return };
    let (big, _) = &cases[6];
    assert_eq!(big.bytes.len(), 1503);
    let meta = big.bytes.windows(8).position(|w| w == b"(meta 1)").unwrap();
    assert!(meta >= 1000, "the capture puts (meta 1) after byte 1000");
    // The same bytes cut to 1000 read the same; moved before byte 1000 the restart counts.
    assert_eq!(Action::parse(&big.bytes[..1000]), Action::parse(&big.bytes));
    let mut early = big.bytes[..40].to_vec();
    early.extend_from_slice(b"(meta 1)");
    assert!(Action::parse(&early).is_restart());
}

#[test]
fn server_quirks_beyond_the_capture() {
    // The first group with a tag wins; later copies are ignored.
    assert_eq!(Action::parse(b"(gear 3)(gear 4)").gear, 3);
    // A group runs from `(` to the next `)`, no nesting.
    assert_eq!(Action::parse(b"((accel 1)").accel, 0.0);
    assert_eq!(
        Action::parse(b"(accel 1 (brake 1)(steer 0.5)"),
        Action {
            accel: 1.0,
            steer: 0.5,
            ..Action::default()
        }
    );
    // istream reads the longest numeric prefix.
    assert_eq!(
        Action::parse(b"(accel 0.5abc)(gear 2.7)(focus 30.9)").accel,
        0.5
    );
    assert_eq!(Action::parse(b"(gear 2.7)").gear, 2);
    assert_eq!(Action::parse(b"(focus 30.9)").focus, 30.0);
    assert_eq!(Action::parse(b"(accel 1e)").accel, 0.0);
    // Floats beyond float range become FLT_MAX; ints beyond int range INT_MAX.
    assert_eq!(Action::parse(b"(accel 1e39)").accel, f64::from(f32::MAX));
    assert_eq!(Action::parse(b"(gear 99999999999)").gear, i32::MAX);
    // A NUL ends the C string the server builds.
    assert_eq!(
        Action::parse(b"(accel 1)\0(meta 1)"),
        Action {
            accel: 1.0,
            ..Action::default()
        }
    );
    // Tags are case-sensitive and must be the group's first word.
    assert_eq!(Action::parse(b"(Accel 1)(x accel 1)").accel, 0.0);
    // Reals are C floats on the server.
    assert_eq!(Action::parse(b"(steer 0.1)").steer, f64::from(0.1f32));
    assert!(Action::parse(b"(accel 0)(meta 1)").is_restart());
}

//! Behaviour of the public API on hand-made messages: field order,
//! unknown and missing fields, error positions, identification rules,
//! range-finder layouts, fixed-buffer encoding.

use scr_proto::{
    Action, AngleError, AngleSelection, CLIENT_DEFAULT_ANGLES, Control, EncodeError, FieldSet,
    IdMatch, Identification, ParseError, SERVER_DEFAULT_ANGLES, SensorField, SensorFrame,
    ServerKind, ServerMessage, Span, Strictness, THESIS_ANGLES, parse_server_message,
};

fn full_message() -> Vec<u8> {
    let mut frame = SensorFrame {
        gear: 3,
        race_pos: 2,
        speed_x: 120.5,
        track: [7.5; 19],
        ..SensorFrame::default()
    };
    frame.opponents[35] = 12.25;
    let mut out = Vec::new();
    frame.encode_into(&mut out);
    out
}

#[test]
fn fields_may_come_in_any_order_with_whitespace() {
    let text = b" (gear 4)\n(speedX 1.5)\t(angle -0.25) ";
    let mut frame = SensorFrame::default();
    let report = frame.parse_into(text, Strictness::Lenient).unwrap();
    assert_eq!((frame.gear, frame.speed_x, frame.angle), (4, 1.5, -0.25));
    assert_eq!(report.seen.len(), 3);
    assert!(report.seen.contains(SensorField::SpeedX) && !report.seen.contains(SensorField::Track));
}

#[test]
fn unknown_fields_are_skipped_and_reported() {
    let mut text = b"(totalDistFromStart 25.5)".to_vec();
    text.extend(full_message());
    text.extend(b"(img 1 2 3)");
    let mut frame = SensorFrame::default();
    let report = frame.parse_into(&text, Strictness::Strict).unwrap();
    assert!(report.seen.is_complete());
    assert_eq!(report.unknown_count, 2);
    let span = report.first_unknown.unwrap();
    assert_eq!(span, Span { start: 1, end: 19 });
    assert_eq!(span.of(&text), b"totalDistFromStart");
    assert_eq!(frame.opponents[35], 12.25);
}

#[test]
fn lenient_parsing_keeps_missing_fields_and_strict_names_the_first() {
    let mut frame = SensorFrame {
        fuel: 50.0,
        ..SensorFrame::default()
    };
    let report = frame.parse_into(b"(rpm 900)", Strictness::Lenient).unwrap();
    assert_eq!((frame.fuel, frame.rpm), (50.0, 900.0));
    assert_eq!(report.seen.missing().count(), 18);
    assert_eq!(report.seen.missing().next(), Some(SensorField::Angle));
    assert_eq!(
        frame.parse_into(b"(rpm 900)", Strictness::Strict),
        Err(ParseError::Missing { field: "angle" })
    );
    let mut no_focus = full_message();
    let at = no_focus.windows(6).position(|w| w == b"(focus").unwrap();
    no_focus.truncate(at);
    assert_eq!(
        SensorFrame::parse(&no_focus, Strictness::Strict),
        Err(ParseError::Missing { field: "focus" })
    );
    assert_eq!(FieldSet::ALL.missing().count(), 0);
}

#[test]
fn duplicates_fail_strict_and_last_wins_lenient() {
    let mut text = full_message();
    text.extend(b"(gear 5)");
    let dup = text.len() - 8;
    assert_eq!(
        SensorFrame::parse(&text, Strictness::Strict),
        Err(ParseError::Duplicate {
            offset: dup,
            field: "gear"
        })
    );
    assert_eq!(
        SensorFrame::parse(&text, Strictness::Lenient).unwrap().gear,
        5
    );
}

#[test]
fn errors_say_where() {
    let parse = |t: &[u8]| SensorFrame::parse(t, Strictness::Lenient);
    assert_eq!(parse(b""), Err(ParseError::Empty));
    assert_eq!(parse(b" \0garbage"), Err(ParseError::Empty));
    assert_eq!(
        parse(b"(angle 1) x"),
        Err(ParseError::ExpectedOpen {
            offset: 10,
            found: 'x'
        })
    );
    assert_eq!(
        parse(b"(angle 1)( 2)"),
        Err(ParseError::EmptyName { offset: 9 })
    );
    assert_eq!(
        parse(b"(angle 1)(rpm 2"),
        Err(ParseError::Unclosed { offset: 9 })
    );
    assert_eq!(
        parse(b"(angle 1(rpm 2)"),
        Err(ParseError::Unclosed { offset: 0 })
    );
    assert_eq!(
        parse(b"(mystery 1"),
        Err(ParseError::Unclosed { offset: 0 })
    );
    assert_eq!(
        parse(b"(wheelSpinVel 1 2 3)"),
        Err(ParseError::WrongCount {
            offset: 0,
            field: "wheelSpinVel",
            expected: 4,
            found: 3
        })
    );
    assert_eq!(
        parse(b"(z 1 2 3)"),
        Err(ParseError::WrongCount {
            offset: 0,
            field: "z",
            expected: 1,
            found: 3
        })
    );
    assert_eq!(
        parse(b"(gear)"),
        Err(ParseError::WrongCount {
            offset: 0,
            field: "gear",
            expected: 1,
            found: 0
        })
    );
    assert_eq!(
        parse(b"(track 1 2 x3)"),
        Err(ParseError::BadNumber {
            offset: 11,
            field: "track",
            index: 2
        })
    );
    assert_eq!(
        parse(b"(gear 2.0)"),
        Err(ParseError::BadNumber {
            offset: 6,
            field: "gear",
            index: 0
        })
    );
    let e = parse(b"(track 1 2 x3)").unwrap_err();
    assert_eq!(
        e.to_string(),
        "byte 11: field `track` value 2 is not a valid number"
    );
}

#[test]
fn trailing_nul_and_special_values_are_accepted() {
    let mut text = full_message();
    text.push(0);
    assert!(SensorFrame::parse(&text, Strictness::Strict).is_ok());
    let f = SensorFrame::parse(b"(angle -0)(z -0)", Strictness::Lenient).unwrap();
    assert!(f.angle.is_sign_negative() && f.z.is_sign_negative());
}

#[test]
fn nan_and_infinite_sensor_values_are_errors_naming_the_field() {
    for (text, field, index, offset) in [
        (&b"(angle nan)"[..], "angle", 0, 7),
        (b"(rpm -inf)", "rpm", 0, 5),
        (b"(angle 0)(track 1 2 inf 4)", "track", 2, 20),
        (b"(speedX 1e999)", "speedX", 0, 8),
        (b"(z -nan)", "z", 0, 3),
    ] {
        let e = SensorFrame::parse(text, Strictness::Lenient).unwrap_err();
        assert_eq!(
            e,
            ParseError::NotFinite {
                offset,
                field,
                index
            },
            "{}",
            String::from_utf8_lossy(text)
        );
        assert!(e.to_string().contains(&format!("field `{field}`")), "{e}");
        assert!(e.to_string().contains("not a finite number"), "{e}");
    }
}

#[test]
fn control_strings_are_recognised_with_or_without_nul() {
    for c in [Control::Identified, Control::Restart, Control::Shutdown] {
        assert_eq!(Control::classify(c.datagram()), Some(c));
        assert_eq!(Control::classify(c.text().as_bytes()), Some(c));
        let mut frame = SensorFrame::default();
        let kind = parse_server_message(c.datagram(), &mut frame, Strictness::Strict).unwrap();
        let msg = ServerMessage::from(c);
        assert_eq!(msg.control(), Some(c));
        let mut out = Vec::new();
        msg.encode_into(&mut out);
        assert_eq!(out, c.datagram());
        assert!(!matches!(kind, ServerKind::Sensors(_)));
    }
    assert_eq!(Control::datagram(Control::Identified).len(), 17);
    assert_eq!(Control::classify(b"***restart"), None);
    assert_eq!(Control::classify(b"***identified***x"), None);
}

#[test]
fn actions_default_like_the_server_and_encode_like_the_client() {
    assert_eq!(
        Action::default(),
        Action {
            accel: 0.0,
            brake: 0.0,
            gear: 1,
            steer: 0.0,
            clutch: 0.0,
            focus: 0.0,
            meta: 0
        }
    );
    assert!(Action::restart().is_restart());
    let a = Action {
        accel: 1.0,
        gear: 2,
        steer: 0.0172833,
        ..Action::default()
    };
    let mut out = Vec::new();
    a.encode_into(&mut out);
    assert_eq!(
        out,
        b"(accel 1)(brake 0)(gear 2)(steer 0.0172833)(clutch 0)(focus 0)(meta 0)"
    );
    let mut small = [0u8; 10];
    assert_eq!(
        a.encode_to_slice(&mut small),
        Err(EncodeError::BufferTooSmall {
            capacity: 10,
            needed: out.len()
        })
    );
    assert_eq!(
        Action::parse_strict(b"(accel 1)(meta 1)").unwrap(),
        Action {
            accel: 1.0,
            ..Action::restart()
        }
    );
    assert_eq!(Action::parse_strict(b"(focus 12.5)").unwrap().focus, 12.5);
    assert_eq!(
        Action::parse_strict(b"(speed 1)"),
        Err(ParseError::UnknownField { offset: 1 })
    );
    assert_eq!(
        Action::parse_strict(b"(accel nan)"),
        Err(ParseError::BadNumber {
            offset: 7,
            field: "accel",
            index: 0
        })
    );
    assert_eq!(
        Action::parse_strict(b"(gear 1)(gear 2)"),
        Err(ParseError::Duplicate {
            offset: 8,
            field: "gear"
        })
    );
}

#[test]
fn identification_follows_the_server_rules() {
    let ident = Identification::default();
    let mut text = Vec::new();
    ident.encode_into(&mut text);
    assert_eq!(
        text,
        b"SCR(init -90 -75 -60 -45 -30 -20 -15 -10 -5 0 5 10 15 20 30 45 60 75 90)"
    );
    assert_eq!(Identification::parse(&text).unwrap(), ident);

    // More than 19 angles: the server reads the first 19.
    let mut more = b"SCR(init".to_vec();
    for i in 0..25 {
        more.extend(format!(" {i}").as_bytes());
    }
    more.push(b')');
    let parsed = Identification::parse(&more).unwrap();
    assert_eq!(parsed.angles[18], 18.0);
    assert!(Identification::parse_strict(&more).is_err());
    // A non-number, an overflow or too few: the defaults.
    for bad in [
        &b"SCR(init 1 2 x)"[..],
        b"SCR(init 1e39 2)",
        b"SCR(init 1 2 3)",
        b"SCR(init)",
    ] {
        assert_eq!(
            Identification::parse(bad).unwrap().angles,
            SERVER_DEFAULT_ANGLES
        );
    }
    // The init group is looked for anywhere.
    let mut late = b"SCR (x)(init".to_vec();
    late.extend(b" 1".repeat(19));
    late.push(b')');
    assert_eq!(Identification::parse(&late).unwrap().angles, [1.0; 19]);
    assert_eq!(Identification::parse(&late).unwrap().id, "SCR");

    // Which ids pass.
    assert!(Identification::parse(b"SCRfoo").is_ok());
    assert_eq!(
        Identification::parse(b"SCX"),
        Err(ParseError::NotIdentification { offset: 2 })
    );
    assert_eq!(
        Identification::parse(b"  SCR"),
        Err(ParseError::NotIdentification { offset: 0 })
    );
    assert!(Identification::parse_with(b"bot7(init)", IdMatch::Exact("bot7")).is_ok());
    assert_eq!(
        Identification::parse_with(b"bot70(init)", IdMatch::Exact("bot7")),
        Err(ParseError::NotIdentification { offset: 4 })
    );
    assert!(Identification::parse_with(b"hello", IdMatch::Any).is_ok());
    assert!(Identification::parse_with(b"championship2011", IdMatch::Prefix("champ")).is_ok());
    // Strict: any id, exactly 19 angles or none.
    assert_eq!(
        Identification::parse_strict(b"SCR").unwrap().angles,
        SERVER_DEFAULT_ANGLES
    );
    assert_eq!(
        Identification::parse_strict(b"(init 1)"),
        Err(ParseError::NotIdentification { offset: 0 })
    );
    assert_eq!(
        Identification::parse_strict(b"SCR(foo)"),
        Err(ParseError::UnknownField { offset: 4 })
    );
}

#[test]
fn angle_selection_builds_19_angles_containing_the_wanted_ones() {
    let thesis = AngleSelection::new(THESIS_ANGLES).unwrap();
    assert_eq!(thesis.angles, CLIENT_DEFAULT_ANGLES);
    for (k, &i) in thesis.indices.iter().enumerate() {
        assert_eq!(thesis.angles[i], THESIS_ANGLES[k]);
    }
    let odd = AngleSelection::new([-7.5, 33.0, -7.5]).unwrap();
    assert!(
        odd.angles.windows(2).all(|w| w[0] < w[1]),
        "sorted, distinct"
    );
    assert_eq!(odd.angles[odd.indices[0]], -7.5);
    assert_eq!(odd.angles[odd.indices[1]], 33.0);
    assert_eq!(odd.indices[0], odd.indices[2]);
    let mut track = [0.0; 19];
    track[odd.indices[1]] = 42.0;
    assert_eq!(odd.select(&track)[1], 42.0);
    assert_eq!(
        Identification::for_selection("SCR", &odd).angles,
        odd.angles
    );
    let many: [f64; 20] = std::array::from_fn(|i| i as f64);
    assert_eq!(
        AngleSelection::new(many),
        Err(AngleError::TooMany { distinct: 20 })
    );
    assert!(matches!(
        AngleSelection::new([0.0, f64::NAN]),
        Err(AngleError::NotFinite { index: 1, .. })
    ));
    // A 19-angle selection is sent unchanged, just sorted.
    let all = AngleSelection::new(SERVER_DEFAULT_ANGLES).unwrap();
    assert_eq!(all.angles, SERVER_DEFAULT_ANGLES);
    assert_eq!(all.indices, std::array::from_fn(|i| i));
}

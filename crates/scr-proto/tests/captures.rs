//! Every message recorded from a real TORCS scr_server parses, field for
//! field as `../shared/scr-captures/README.md` describes, and re-encodes to
//! the same bytes. Skips (with a message) when the captures are absent.

mod common;

use common::{Datagram, Dir, datagrams, read_capture};
use scr_proto::{
    Action, CLIENT_DEFAULT_ANGLES, Control, Identification, ParseError, SERVER_DEFAULT_ANGLES,
    SensorFrame, ServerMessage, Strictness, parse_server_message,
};

fn strict(line: &[u8]) -> SensorFrame {
    SensorFrame::parse(line, Strictness::Strict)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(line)))
}

fn encoded(frame: &SensorFrame) -> Vec<u8> {
    let mut out = Vec::new();
    frame.encode_into(&mut out);
    out
}

/// Each sensor line of a NUL-stripped file parses strictly and re-encodes
/// to exactly the same bytes.
fn check_sensor_file(name: &str) -> Option<Vec<SensorFrame>> {
    let text = read_capture(name)?;
    let frames: Vec<SensorFrame> = text
        .lines()
        .map(|line| {
            let frame = strict(line.as_bytes());
            assert_eq!(
                String::from_utf8(encoded(&frame)).unwrap(),
                line,
                "{name}: re-encoding differs"
            );
            frame
        })
        .collect();
    Some(frames)
}

#[test]
fn first_200_sensor_messages_parse_and_reencode_exactly() {
    let Some(frames) = check_sensor_file("sensors-first-200.txt") else {
        return;
    };
    assert_eq!(frames.len(), 200);
    let first = &frames[0];
    // README: countdown start, grid 25 m before the line, idle engine, car left of centre.
    assert_eq!(first.cur_lap_time, -0.982);
    assert_eq!(first.dist_from_start, 5355.5);
    assert_eq!(first.dist_raced, 0.0);
    assert_eq!(first.fuel, 94.0);
    assert_eq!(first.gear, 0);
    assert_eq!(first.race_pos, 1);
    assert_eq!(first.last_lap_time, 0.0);
    assert_eq!(first.damage, 0.0);
    assert_eq!(first.rpm, 942.478);
    assert_eq!(first.speed_z, -2.65566e-05);
    assert_eq!(first.track_pos, 0.333322);
    assert_eq!(first.track[0], 4.00009);
    assert_eq!(first.track[18], 7.99996);
    assert_eq!(first.track[9], 200.0);
    assert_eq!(first.opponents, [200.0; 36]);
    assert_eq!(first.wheel_spin_vel, [0.0; 4]);
    assert_eq!(first.focus, [-1.0; 5]);
    assert_eq!(first.z, 0.345261);
    // The clock advances by 20 or 22 ms per message (README: 2 ms steps in
    // floating point), except once at the green light where it is reset to 0.
    let mut resets = 0;
    for pair in frames.windows(2) {
        let dt = ((pair[1].cur_lap_time - pair[0].cur_lap_time) * 1000.0).round();
        if pair[0].cur_lap_time < 0.0 && pair[1].cur_lap_time >= 0.0 && dt != 20.0 {
            resets += 1;
        } else {
            assert!(
                dt == 20.0 || dt == 22.0,
                "step {dt} ms at curLapTime {}",
                pair[0].cur_lap_time
            );
        }
    }
    assert!(resets <= 1);
}

#[test]
fn noisy_sensor_messages_parse_and_reencode_exactly() {
    let Some(frames) = check_sensor_file("sensors-noisy-first-50.txt") else {
        return;
    };
    assert_eq!(frames.len(), 50);
    // -nofuel: fuel stays at 94; noise makes even "no opponent" readings differ from 200.
    assert!(frames.iter().all(|f| f.fuel == 94.0));
    assert!(
        frames
            .iter()
            .any(|f| f.opponents.iter().any(|&o| o != 200.0))
    );
    assert!(
        frames
            .iter()
            .flat_map(|f| f.opponents)
            .all(|o| (180.0..220.0).contains(&o))
    );
}

/// The actions the sample client sent parse strictly, agree with the
/// server's lenient reading, and re-encode exactly.
#[test]
fn recorded_actions_parse_and_reencode_exactly() {
    let Some(text) = read_capture("actions-first-200.txt") else {
        return;
    };
    let mut count = 0;
    for line in text.lines() {
        let action =
            Action::parse_strict(line.as_bytes()).unwrap_or_else(|e| panic!("{e}: {line}"));
        let mut out = Vec::new();
        action.encode_into(&mut out);
        assert_eq!(String::from_utf8(out).unwrap(), line);
        let server = Action::parse(line.as_bytes());
        assert_eq!(server.gear, action.gear);
        assert_eq!(server.meta, 0);
        assert_eq!(server.steer, f64::from(action.steer as f32));
        count += 1;
    }
    assert_eq!(count, 200);
}

/// Every datagram in every timestamped transcript: server messages parse
/// strictly (control strings or full frames) and re-encode to the exact
/// datagram, NUL included; client datagrams other than the deliberately
/// malformed ones parse strictly as actions or identifications.
#[test]
fn every_transcript_datagram_parses() {
    let files = [
        "identification.txt",
        "transcript-start.txt",
        "lap-boundaries.txt",
        "timeout-silent-client.txt",
        "malformed-actions.txt",
        "focus.txt",
        "restart.txt",
        "shutdown.txt",
    ];
    let mut server_messages = 0;
    for name in files {
        let Some(text) = read_capture(name) else {
            return;
        };
        for d in datagrams(&text) {
            match d.dir {
                Dir::ServerToClient => {
                    let msg = ServerMessage::parse(&d.bytes, Strictness::Strict)
                        .unwrap_or_else(|e| panic!("{name}:{}: {e}", d.line));
                    let mut out = Vec::new();
                    msg.encode_into(&mut out);
                    assert_eq!(
                        out, d.bytes,
                        "{name}:{}: re-encoded datagram differs",
                        d.line
                    );
                    server_messages += 1;
                }
                Dir::ClientToServer if name != "malformed-actions.txt" && d.bytes != b"hello" => {
                    if d.bytes.starts_with(b"SCRfoo") {
                        // Deliberately only 5 angles: the server falls back to its defaults.
                        let err = Identification::parse_strict(&d.bytes).unwrap_err();
                        assert!(
                            matches!(
                                err,
                                ParseError::WrongCount {
                                    found: 5,
                                    expected: 19,
                                    ..
                                }
                            ),
                            "{err}"
                        );
                        assert_eq!(
                            Identification::parse(&d.bytes).unwrap().angles,
                            SERVER_DEFAULT_ANGLES
                        );
                    } else if d.bytes.starts_with(b"SCR") {
                        Identification::parse_strict(&d.bytes)
                            .unwrap_or_else(|e| panic!("{name}:{}: {e}", d.line));
                    } else {
                        Action::parse_strict(&d.bytes)
                            .unwrap_or_else(|e| panic!("{name}:{}: {e}", d.line));
                    }
                }
                Dir::ClientToServer => {}
            }
        }
    }
    assert!(
        server_messages > 300,
        "only {server_messages} server messages found"
    );
}

fn server_frames(datagrams: &[Datagram]) -> Vec<SensorFrame> {
    datagrams
        .iter()
        .filter(|d| d.dir == Dir::ServerToClient && Control::classify(&d.bytes).is_none())
        .map(|d| strict(&d.bytes))
        .collect()
}

#[test]
fn identification_handshake_follows_readme() {
    let Some(text) = read_capture("identification.txt") else {
        return;
    };
    let ds = datagrams(&text);
    let identified: Vec<_> = ds
        .iter()
        .filter(|d| Control::classify(&d.bytes) == Some(Control::Identified))
        .collect();
    assert_eq!(identified.len(), 3);
    assert!(
        identified
            .iter()
            .all(|d| d.bytes.len() == 17 && d.bytes == Control::Identified.datagram())
    );

    let client: Vec<&Datagram> = ds.iter().filter(|d| d.dir == Dir::ClientToServer).collect();
    // (a) junk is not an identification.
    assert_eq!(client[0].bytes, b"hello");
    assert!(Identification::parse(&client[0].bytes).is_err());
    // (a) the full init string gives the client's angles.
    let full = Identification::parse(&client[1].bytes).unwrap();
    assert_eq!(full.id, "SCR");
    assert_eq!(full.angles, CLIENT_DEFAULT_ANGLES);
    // (b) plain "SCR": default angles -90..90 step 10.
    let plain = Identification::parse(&client[2].bytes).unwrap();
    assert_eq!(plain.angles, SERVER_DEFAULT_ANGLES);
    // (c) "SCRfoo" with 5 angles: accepted (3-char check), default angles.
    let foo = Identification::parse(&client[3].bytes).unwrap();
    assert_eq!(foo.id, "SCRfoo");
    assert_eq!(foo.angles, SERVER_DEFAULT_ANGLES);

    // The sensor messages after (a) and (c) differ exactly as the angles do:
    // the sensors at -90, -60, -30, 0, 30, 60, 90 read the same.
    let frames = server_frames(&ds);
    assert_eq!(frames.len(), 2);
    for angle in [-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0] {
        let a = CLIENT_DEFAULT_ANGLES
            .iter()
            .position(|&x| x == angle)
            .unwrap();
        let c = SERVER_DEFAULT_ANGLES
            .iter()
            .position(|&x| x == angle)
            .unwrap();
        assert_eq!(frames[0].track[a], frames[1].track[c], "angle {angle}");
    }
}

#[test]
fn lap_boundaries_follow_readme() {
    let Some(text) = read_capture("lap-boundaries.txt") else {
        return;
    };
    let frames = server_frames(&datagrams(&text));
    let mut laps = Vec::new();
    for pair in frames.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        assert!(b.dist_raced >= a.dist_raced, "distRaced keeps adding up");
        if b.last_lap_time != a.last_lap_time {
            laps.push(b.last_lap_time);
            assert!(b.cur_lap_time < 0.1, "curLapTime goes back to about 0");
            assert!(
                b.dist_from_start < 50.0 && a.dist_from_start > 5300.0,
                "distFromStart wraps"
            );
        }
    }
    assert_eq!(laps, [197.822, 192.758, 192.112]);
}

#[test]
fn restart_and_shutdown_follow_readme() {
    let Some(restart) = read_capture("restart.txt") else {
        return;
    };
    let ds = datagrams(&restart);
    let meta = ds
        .iter()
        .position(|d| d.dir == Dir::ClientToServer && Action::parse(&d.bytes).is_restart())
        .unwrap();
    // After (meta 1) no sensor message, then ***restart*** (14 bytes).
    let next = &ds[meta + 1];
    assert_eq!(Control::classify(&next.bytes), Some(Control::Restart));
    assert_eq!(next.bytes.len(), 14);
    // The race after the restart starts from scratch.
    let mut frame = SensorFrame::default();
    let after = ds[meta + 1..]
        .iter()
        .find(|d| d.dir == Dir::ServerToClient && Control::classify(&d.bytes).is_none())
        .unwrap();
    parse_server_message(&after.bytes, &mut frame, Strictness::Strict).unwrap();
    assert_eq!((frame.cur_lap_time, frame.dist_raced), (-0.982, 0.0));

    let Some(shutdown) = read_capture("shutdown.txt") else {
        return;
    };
    let ds = datagrams(&shutdown);
    let last = ds.last().unwrap();
    assert_eq!(last.bytes, b"***shutdown***\0");
    assert_eq!(Control::classify(&last.bytes), Some(Control::Shutdown));
    let frames = server_frames(&ds);
    assert!(frames.iter().all(|f| f.last_lap_time == 192.112));
}

#[test]
fn focus_readings_follow_readme() {
    let Some(text) = read_capture("focus.txt") else {
        return;
    };
    let ds = datagrams(&text);
    let mut readings = 0;
    for pair in ds.windows(2) {
        let (ask, reply) = (&pair[0], &pair[1]);
        if ask.dir != Dir::ClientToServer || reply.dir != Dir::ServerToClient {
            continue;
        }
        let focus = Action::parse(&ask.bytes).focus;
        let frame = strict(&reply.bytes);
        if frame.focus == [-1.0; 5] {
            continue;
        }
        readings += 1;
        assert!(
            (-90.0..=90.0).contains(&focus),
            "a reading only for a focus in -90..90, got {focus}"
        );
        assert!(frame.focus.iter().all(|&v| (0.0..=200.0).contains(&v)));
    }
    assert!(readings >= 1);
}

#[test]
fn silent_client_keeps_getting_messages() {
    let Some(text) = read_capture("timeout-silent-client.txt") else {
        return;
    };
    let ds = datagrams(&text);
    // Arrival gaps of consecutive unanswered messages: ~10 ms (default) or ~50 ms (-t 50000).
    let frames: Vec<&Datagram> = ds.iter().filter(|d| d.dir == Dir::ServerToClient).collect();
    let gaps: Vec<f64> = frames
        .windows(2)
        .map(|p| (p[1].time - p[0].time) * 1000.0)
        .collect();
    assert!(gaps.iter().filter(|&&g| (9.0..12.0).contains(&g)).count() > 20);
    assert!(gaps.iter().filter(|&&g| (49.0..53.0).contains(&g)).count() > 10);
}

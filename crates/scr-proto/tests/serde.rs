//! JSON round trips through the optional `serde` derives.
#![cfg(feature = "serde")]

use scr_proto::{Action, Identification, SensorFrame, ServerMessage};

#[test]
fn messages_survive_json() {
    let mut frame = SensorFrame {
        gear: 2,
        speed_x: 88.5,
        ..SensorFrame::default()
    };
    frame.opponents[35] = 7.0;
    let json = serde_json::to_string(&frame).unwrap();
    assert!(json.contains("\"opponents\":["));
    assert_eq!(serde_json::from_str::<SensorFrame>(&json).unwrap(), frame);
    let msg = ServerMessage::Sensors(frame);
    assert_eq!(
        serde_json::from_str::<ServerMessage>(&serde_json::to_string(&msg).unwrap()).unwrap(),
        msg
    );
    let action = Action {
        steer: -0.25,
        ..Action::restart()
    };
    assert_eq!(
        serde_json::from_str::<Action>(&serde_json::to_string(&action).unwrap()).unwrap(),
        action
    );
    let ident = Identification::default();
    assert_eq!(
        serde_json::from_str::<Identification>(&serde_json::to_string(&ident).unwrap()).unwrap(),
        ident
    );
    // 35 opponents is not a frame.
    let short = json.replacen(",7.0]", "]", 1);
    assert!(serde_json::from_str::<SensorFrame>(&short).is_err());
}

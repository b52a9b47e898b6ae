//! A scriptable fake SCR server on loopback, for fault tests.
#![allow(dead_code)]

pub mod scr_server;

use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

use scr_env::UdpConfig;
use scr_proto::{Action, SensorFrame};

/// One end of a fake scr_server: a socket on an ephemeral loopback port.
pub struct FakeServer {
    pub socket: UdpSocket,
    pub client: Option<SocketAddr>,
}

impl FakeServer {
    pub fn bind() -> Self {
        Self::bind_at("127.0.0.1:0".parse().unwrap())
    }

    pub fn bind_at(addr: SocketAddr) -> Self {
        let socket = UdpSocket::bind(addr).unwrap();
        socket
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        Self {
            socket,
            client: None,
        }
    }

    pub fn addr(&self) -> SocketAddr {
        self.socket.local_addr().unwrap()
    }

    /// Waits for a datagram; returns its bytes and remembers the sender.
    pub fn recv(&mut self) -> Vec<u8> {
        let mut buf = [0u8; 2048];
        let (len, from) = self
            .socket
            .recv_from(&mut buf)
            .expect("fake server: nothing received");
        self.client = Some(from);
        buf[..len].to_vec()
    }

    /// Waits for an identification and answers `***identified***`.
    pub fn accept(&mut self) -> Vec<u8> {
        loop {
            let bytes = self.recv();
            if bytes.starts_with(b"SCR") {
                self.send_raw(b"***identified***\0");
                return bytes;
            }
        }
    }

    pub fn send_raw(&self, bytes: &[u8]) {
        self.socket
            .send_to(bytes, self.client.expect("no client yet"))
            .unwrap();
    }

    pub fn send_frame(&self, frame: &SensorFrame) {
        let mut out = Vec::new();
        frame.encode_into(&mut out);
        out.push(0);
        self.send_raw(&out);
    }

    /// The next action. Extra identifications are skipped: the client retries every
    /// few milliseconds, so on a loaded machine a second one can follow the first
    /// (real TORCS reads it as an all-default action, harmless during the countdown).
    pub fn recv_action(&mut self) -> Action {
        loop {
            let bytes = self.recv();
            if !bytes.starts_with(b"SCR") {
                return Action::parse(&bytes);
            }
        }
    }

    /// A client configuration for this server with short waits.
    pub fn client_config(&self) -> UdpConfig {
        UdpConfig {
            identify_timeout: Duration::from_secs(3),
            identify_retry: Duration::from_millis(5),
            restart_timeout: Duration::from_secs(2),
            reply_timeout: Duration::from_millis(300),
            ..UdpConfig::new(self.addr())
        }
    }
}

/// A car on the track axis at `speed_x` km/h, `t` seconds into the lap.
pub fn frame_at(t: f64, speed_x: f64, dist: f64) -> SensorFrame {
    SensorFrame {
        cur_lap_time: t,
        speed_x,
        dist_from_start: 100.0 + dist,
        dist_raced: dist,
        track: [50.0; 19],
        gear: 3,
        rpm: 5000.0,
        fuel: 94.0,
        race_pos: 1,
        opponents: [200.0; 36],
        focus: [-1.0; 5],
        ..SensorFrame::default()
    }
}

/// A small left-hand oval (two 250 m straights, two 180° turns of radius 60 m,
/// 12 m wide, 4 m of grass and then a wall on both sides): a lap of about 877 m,
/// short enough for lap tests and independent of the built-in tracks.
#[cfg(feature = "embedded")]
pub fn oval() -> scr_sim::track::Track {
    use scr_sim::track::data::{GridData, MainData, SegmentData, SegmentKind, SideData};
    use scr_sim::track::{Material, TrackData};

    let material = |friction, rolling_resistance, damage, rebound| Material {
        friction,
        rolling_resistance,
        roughness: 0.0,
        roughness_wavelength: 1.0,
        damage,
        rebound,
    };
    let side = SideData {
        side_width: Some(4.0),
        side_surface: Some("grass".into()),
        barrier_style: Some("wall".into()),
        barrier_surface: Some("wall".into()),
        ..SideData::default()
    };
    let straight = |name: &str| SegmentData {
        lg: Some(250.0),
        ..SegmentData::new(name, SegmentKind::Str)
    };
    let turn = |name: &str| SegmentData {
        radius: Some(60.0),
        arc_deg: Some(180.0),
        ..SegmentData::new(name, SegmentKind::Lft)
    };
    let data = TrackData {
        format: "scr-sim-track/1".into(),
        name: "test-oval".into(),
        title: "Test oval".into(),
        category: "oval".into(),
        torcs_version: 4,
        author: "scr-env tests".into(),
        copyright: String::new(),
        source: String::new(),
        license: String::new(),
        main: MainData {
            width: 12.0,
            surface: "asphalt".into(),
            profil_steps_length: Some(5.0),
            right: side.clone(),
            left: side,
        },
        grid: GridData::default(),
        surfaces: [
            ("asphalt".to_string(), material(1.2, 0.001, 10.0, 0.5)),
            ("grass".to_string(), material(0.4, 0.01, 10.0, 0.5)),
            ("wall".to_string(), material(0.1, 0.001, 10.0, 0.5)),
        ]
        .into_iter()
        .collect(),
        segments: vec![
            straight("front"),
            turn("turn 1"),
            straight("back"),
            turn("turn 2"),
        ],
    };
    scr_sim::track::Track::from_data(data).expect("the test oval is a valid track")
}

//! A stand-in for TORCS's one-car scr_server that behaves as `scr-captures/` shows:
//!
//! - before a race it ignores every datagram that does not start with `SCR`, and answers
//!   the first that does with `***identified***` (to its sender, the peer);
//! - in a race it sends one sensor message per tick to the peer only, waits 10 ms for a
//!   datagram and reads **whatever arrives, from anyone**, as the action (a second
//!   identification becomes an all-default action, `malformed-actions.txt`); with none it
//!   re-applies the last action and ticks on (`timeout-silent-client.txt`);
//! - `meta 1` gets `***restart***`, then the port closes for a few milliseconds (tries
//!   sent meanwhile are lost, `restart.txt`) and opens again for a new identification.
//!
//! The frames are synthetic (a car on the axis, time and distance going up); the double
//! records what happened, for the tests to check.

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use scr_env::UdpConfig;
use scr_proto::Action;

use super::frame_at;

/// What the double saw, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// A race started for this peer.
    Identified(SocketAddr),
    /// The peer's `meta 1` restarted the race.
    Restarted(SocketAddr),
    /// A datagram from someone other than the peer was read as the action (as
    /// scr_server does); its first bytes.
    ActionFromStranger(SocketAddr, String),
}

/// A running double; [`ScrServerDouble::stop`] ends it and returns its events.
pub struct ScrServerDouble {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<Vec<Event>>>,
}

/// scr_server's `UDP_TIMEOUT`.
const TICK_TIMEOUT: Duration = Duration::from_millis(10);
/// How long the port stays closed after `***restart***` (TORCS reloads the race).
const RELOAD: Duration = Duration::from_millis(5);

impl ScrServerDouble {
    pub fn start() -> Self {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        let addr = socket.local_addr().unwrap();
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let stop = Arc::clone(&stop);
            std::thread::spawn(move || serve(socket, addr, &stop))
        };
        Self {
            addr,
            stop,
            thread: Some(thread),
        }
    }

    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Client settings with short waits (the double answers within a tick).
    pub fn client_config(&self) -> UdpConfig {
        UdpConfig {
            identify_timeout: Duration::from_millis(500),
            identify_retry: Duration::from_millis(20),
            restart_timeout: Duration::from_secs(2),
            reply_timeout: Duration::from_millis(500),
            ..UdpConfig::new(self.addr)
        }
    }

    /// Stops the double and returns what it saw.
    pub fn stop(mut self) -> Vec<Event> {
        self.stop.store(true, Ordering::SeqCst);
        self.thread.take().unwrap().join().unwrap()
    }
}

impl Drop for ScrServerDouble {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn serve(mut socket: UdpSocket, addr: SocketAddr, stop: &AtomicBool) -> Vec<Event> {
    let mut events = Vec::new();
    let mut buf = [0u8; 1000];
    socket.set_read_timeout(Some(TICK_TIMEOUT)).unwrap();
    'session: while !stop.load(Ordering::SeqCst) {
        // Waiting for an identification: anything else gets no answer.
        let peer = match socket.recv_from(&mut buf) {
            Ok((n, from)) if buf[..n].starts_with(b"SCR") => from,
            _ => continue,
        };
        socket.send_to(b"***identified***\0", peer).unwrap();
        events.push(Event::Identified(peer));
        let mut tick = 0u32;
        while !stop.load(Ordering::SeqCst) {
            let t = -0.982 + 0.02 * f64::from(tick);
            let mut out = Vec::new();
            frame_at(t, 50.0, f64::from(tick)).encode_into(&mut out);
            out.push(0);
            socket.send_to(&out, peer).unwrap();
            tick += 1;
            let Ok((n, from)) = socket.recv_from(&mut buf) else {
                continue; // Timeout for client answer: the last action again.
            };
            if from != peer {
                let head = String::from_utf8_lossy(&buf[..n.min(16)]).into_owned();
                events.push(Event::ActionFromStranger(from, head));
            }
            if Action::parse(&buf[..n]).is_restart() {
                socket.send_to(b"***restart***\0", peer).unwrap();
                events.push(Event::Restarted(peer));
                drop(socket);
                std::thread::sleep(RELOAD);
                socket = UdpSocket::bind(addr).unwrap();
                socket.set_read_timeout(Some(TICK_TIMEOUT)).unwrap();
                continue 'session;
            }
        }
    }
    events
}

//! An SCR-compatible UDP server over [`Simulation`]: what TORCS's `scr_server`
//! robot does, so any SCR client can drive the embedded simulator.
//!
//! Per port: wait for a datagram starting with the client id (`SCR`), answer
//! `***identified***`, then one sensor message per tick and one action back,
//! reusing the last action when none arrives within the timeout. `meta 1`
//! answers `***restart***` and waits for a new identification; the end of the
//! race (or [`ServerHandle::shutdown`]) answers `***shutdown***`. Every
//! datagram the server sends ends with a NUL byte, as the real server's do.
//!
//! Several clients get consecutive ports, one thread and one [`Simulation`]
//! each. TORCS would put them in one race with each other as opponents; here
//! they race alone, so `opponents` stays 200 and `racePos` 1.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use scr_proto::{Action, IdMatch, Identification, SensorFrame};

use crate::track::Track;
use crate::world::{SimConfig, Simulation};

/// What scr_server sends after a good identification.
pub const IDENTIFIED: &[u8] = b"***identified***\0";
/// What scr_server sends when a client asked for a restart.
pub const RESTART: &[u8] = b"***restart***\0";
/// What scr_server sends when the race is over.
pub const SHUTDOWN: &[u8] = b"***shutdown***\0";
/// scr_server reads at most this many bytes of a datagram.
const MAX_DATAGRAM: usize = 1000;
/// How often a waiting session looks at the shutdown flag.
const POLL: Duration = Duration::from_millis(50);

/// How the server runs.
#[derive(Debug, Clone)]
pub struct ServerOptions {
    /// Number of clients, on ports `port`, `port + 1`, …
    pub clients: usize,
    /// How long a tick waits for the action (scr_server's `UDP_TIMEOUT`, 10 ms;
    /// `-t` in µs); the last action is reused after it.
    pub timeout: Duration,
    /// Pace ticks to the wall clock instead of stepping as soon as the action arrives.
    pub real_time: bool,
    /// The client id the datagram must start with (scr_server checks its first 3 characters).
    pub client_id: String,
    /// The simulation each client gets (start, laps, rules).
    pub sim: SimConfig,
    /// End each client's session after this many races (restarts count), `None` for no limit.
    pub max_races: Option<u32>,
    /// Print what scr_server prints (waiting, timeouts, laps) to stderr.
    pub verbose: bool,
}

impl Default for ServerOptions {
    fn default() -> Self {
        Self {
            clients: 1,
            timeout: Duration::from_millis(10),
            real_time: false,
            client_id: scr_proto::DEFAULT_ID.to_owned(),
            sim: SimConfig::default(),
            max_races: None,
            verbose: false,
        }
    }
}

/// Why the server could not start or stopped.
#[derive(Debug, thiserror::Error)]
pub enum ServerError {
    /// A port could not be bound.
    #[error("cannot bind UDP 127.0.0.1:{port}: {source}")]
    Bind {
        /// The port.
        port: u16,
        /// The OS error.
        source: io::Error,
    },
    /// A socket failed while serving.
    #[error("UDP socket on port {port} failed: {source}")]
    Io {
        /// The port.
        port: u16,
        /// The OS error.
        source: io::Error,
    },
    /// A client thread panicked.
    #[error("the session thread for port {port} panicked")]
    SessionPanicked {
        /// The port.
        port: u16,
    },
}

/// What one port's session saw.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SessionReport {
    /// The port.
    pub port: u16,
    /// Races started (one per identification).
    pub races: u32,
    /// Ticks simulated.
    pub ticks: u64,
    /// Ticks with no answer in time (the last action was reused).
    pub timeouts: u64,
    /// Datagrams ignored while waiting for an identification.
    pub ignored: u64,
    /// Lap times of every race, in order.
    pub lap_times: Vec<f64>,
}

/// Stops a running server from another thread.
#[derive(Debug, Clone)]
pub struct ServerHandle(Arc<AtomicBool>);

impl ServerHandle {
    /// Ends every session: clients in a race get `***shutdown***`.
    pub fn shutdown(&self) {
        self.0.store(true, Ordering::SeqCst);
    }
}

/// The bound server; [`Server::run`] serves until every session ends.
#[derive(Debug)]
pub struct Server {
    track: Arc<Track>,
    sockets: Vec<UdpSocket>,
    options: ServerOptions,
    stop: Arc<AtomicBool>,
}

impl Server {
    /// Binds `options.clients` consecutive UDP ports on 127.0.0.1 from `port`
    /// (3001 is scr_server's). Port 0 lets the OS pick each port.
    pub fn bind(
        track: impl Into<Arc<Track>>,
        port: u16,
        options: ServerOptions,
    ) -> Result<Self, ServerError> {
        let mut sockets = Vec::with_capacity(options.clients);
        for k in 0..options.clients.max(1) {
            let p = if port == 0 { 0 } else { port + k as u16 };
            let socket = UdpSocket::bind((Ipv4Addr::LOCALHOST, p))
                .map_err(|source| ServerError::Bind { port: p, source })?;
            sockets.push(socket);
        }
        Ok(Self {
            track: track.into(),
            sockets,
            options,
            stop: Arc::new(AtomicBool::new(false)),
        })
    }

    /// The bound ports, in client order.
    pub fn ports(&self) -> Vec<u16> {
        self.sockets
            .iter()
            .map(|s| s.local_addr().map(|a| a.port()).unwrap_or(0))
            .collect()
    }

    /// A handle that stops the server.
    pub fn handle(&self) -> ServerHandle {
        ServerHandle(Arc::clone(&self.stop))
    }

    /// Serves every port, one thread each, until all sessions end.
    pub fn run(self) -> Result<Vec<SessionReport>, ServerError> {
        let Server {
            track,
            sockets,
            options,
            stop,
        } = self;
        let threads: Vec<_> = sockets
            .into_iter()
            .map(|socket| {
                let port = socket.local_addr().map(|a| a.port()).unwrap_or(0);
                let session = Session {
                    socket,
                    port,
                    world: Simulation::new(Arc::clone(&track), options.sim.clone()),
                    options: options.clone(),
                    stop: Arc::clone(&stop),
                    report: SessionReport {
                        port,
                        ..SessionReport::default()
                    },
                };
                (port, std::thread::spawn(move || session.serve()))
            })
            .collect();
        let mut reports = Vec::with_capacity(threads.len());
        for (port, thread) in threads {
            let report = thread
                .join()
                .map_err(|_| ServerError::SessionPanicked { port })??;
            reports.push(report);
        }
        Ok(reports)
    }
}

/// One port: one client, one simulation.
struct Session {
    socket: UdpSocket,
    port: u16,
    world: Simulation,
    options: ServerOptions,
    stop: Arc<AtomicBool>,
    report: SessionReport,
}

/// How a race ended.
enum RaceEnd {
    /// The client asked for a restart (meta 1).
    Restart,
    /// The race is over or the server was stopped.
    Shutdown,
}

impl Session {
    fn io(&self, source: io::Error) -> ServerError {
        ServerError::Io {
            port: self.port,
            source,
        }
    }

    fn log(&self, what: std::fmt::Arguments<'_>) {
        if self.options.verbose {
            eprintln!("[scr-sim :{}] {what}", self.port);
        }
    }

    fn serve(mut self) -> Result<SessionReport, ServerError> {
        loop {
            let Some((client, angles)) = self.wait_for_identification()? else {
                return Ok(self.report);
            };
            self.report.races += 1;
            match self.race(client, angles)? {
                RaceEnd::Restart => {
                    self.log(format_args!("restarting the race"));
                    if self
                        .options
                        .max_races
                        .is_some_and(|m| self.report.races >= m)
                    {
                        return Ok(self.report);
                    }
                }
                RaceEnd::Shutdown => return Ok(self.report),
            }
        }
    }

    /// Waits for `SCR…`, ignoring anything else; `None` when stopped.
    fn wait_for_identification(&mut self) -> Result<Option<(SocketAddr, [f64; 19])>, ServerError> {
        self.log(format_args!("waiting for request on port {}", self.port));
        self.socket
            .set_read_timeout(Some(POLL))
            .map_err(|e| self.io(e))?;
        let mut buf = [0u8; MAX_DATAGRAM];
        loop {
            if self.stop.load(Ordering::SeqCst) {
                return Ok(None);
            }
            let (n, from) = match self.socket.recv_from(&mut buf) {
                Ok(got) => got,
                Err(e) if is_timeout(&e) => continue,
                // A previous peer's port closed (ICMP): nothing to do with us.
                Err(e) if e.kind() == io::ErrorKind::ConnectionReset => continue,
                Err(e) => return Err(self.io(e)),
            };
            let rule = IdMatch::Prefix(&self.options.client_id);
            match Identification::parse_with(&buf[..n], rule) {
                Ok(id) => {
                    self.socket
                        .send_to(IDENTIFIED, from)
                        .map_err(|e| self.io(e))?;
                    self.log(format_args!("client {from} identified as {:?}", id.id));
                    return Ok(Some((from, id.angles)));
                }
                Err(e) => {
                    self.report.ignored += 1;
                    self.log(format_args!("ignoring a datagram from {from}: {e}"));
                }
            }
        }
    }

    /// One race from the start until restart or shutdown.
    fn race(&mut self, client: SocketAddr, angles: [f64; 19]) -> Result<RaceEnd, ServerError> {
        // A fresh world, or one the previous race's `meta 1` already restarted.
        self.world.set_angles(angles);
        self.socket
            .set_read_timeout(Some(self.options.timeout.max(Duration::from_micros(1))))
            .map_err(|e| self.io(e))?;
        let mut frame = SensorFrame::default();
        let mut out = Vec::with_capacity(1024);
        let mut buf = [0u8; MAX_DATAGRAM];
        let mut action = Action::default();
        let wall_start = Instant::now();
        let sim_start = self.world.time();
        loop {
            if self.stop.load(Ordering::SeqCst) {
                self.socket
                    .send_to(SHUTDOWN, client)
                    .map_err(|e| self.io(e))?;
                return Ok(RaceEnd::Shutdown);
            }
            self.world.sensors_into(&mut frame);
            out.clear();
            frame.encode_into(&mut out);
            out.push(0);
            self.socket.send_to(&out, client).map_err(|e| self.io(e))?;

            match self.socket.recv_from(&mut buf) {
                Ok((n, _)) => action = Action::parse(&buf[..n]),
                Err(e) if is_timeout(&e) || e.kind() == io::ErrorKind::ConnectionReset => {
                    self.report.timeouts += 1;
                    self.log(format_args!("Timeout for client answer"));
                }
                Err(e) => return Err(self.io(e)),
            }
            let outcome = self.world.step(&action);
            self.report.ticks += 1;
            if let Some(lap) = outcome.lap_time {
                self.report.lap_times.push(lap);
                self.log(format_args!("lap {lap:.3} s"));
            }
            if outcome.restarted {
                self.socket
                    .send_to(RESTART, client)
                    .map_err(|e| self.io(e))?;
                return Ok(RaceEnd::Restart);
            }
            if outcome.race_over {
                self.socket
                    .send_to(SHUTDOWN, client)
                    .map_err(|e| self.io(e))?;
                return Ok(RaceEnd::Shutdown);
            }
            if self.options.real_time {
                let due = Duration::from_secs_f64((self.world.time() - sim_start).max(0.0));
                if let Some(wait) = due.checked_sub(wall_start.elapsed()) {
                    std::thread::sleep(wait);
                }
            }
        }
    }
}

fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}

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
//! Unlike scr_server, which reads an action from whoever sends one, a race
//! listens only to the peer that identified: every other datagram is counted
//! ([`PortCounts::foreign`]) and dropped, without a tick, an action or a restart.
//! A client silent for [`ServerOptions::silence_limit`] loses its race
//! (`***shutdown***`), and the port waits for the next identification, so one
//! server serves client after client.
//!
//! Several clients get consecutive ports, one thread and one [`Simulation`]
//! each. TORCS would put them in one race with each other as opponents; here
//! they race alone, so `opponents` stays 200 and `racePos` 1.

use std::io;
use std::net::{IpAddr, Ipv4Addr, SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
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
    /// The local address to listen on: loopback by default; `0.0.0.0` (or a host's
    /// own address) serves clients on other machines.
    pub address: IpAddr,
    /// Number of clients, on ports `port`, `port + 1`, … (at least 1).
    pub clients: usize,
    /// How long a tick waits for the action (scr_server's `UDP_TIMEOUT`, 10 ms;
    /// `-t` in µs); the last action is reused after it.
    pub timeout: Duration,
    /// A client that sends nothing for this long loses its race: it gets
    /// `***shutdown***` and the port waits for a new identification. `None`: races
    /// never end for silence (scr_server's behaviour).
    pub silence_limit: Option<Duration>,
    /// Pace ticks to the wall clock instead of stepping as soon as the action arrives.
    pub real_time: bool,
    /// The client id the datagram must start with (scr_server checks its first 3 characters).
    pub client_id: String,
    /// The simulation each client gets (start, laps, rules). `laps` must not be `Some(0)`.
    pub sim: SimConfig,
    /// End each client's session after this many races (restarts count), `None` for no limit.
    pub max_races: Option<u32>,
    /// Print what scr_server prints (waiting, timeouts, laps) and the datagrams
    /// dropped from other addresses to stderr.
    pub verbose: bool,
}

impl Default for ServerOptions {
    fn default() -> Self {
        Self {
            address: IpAddr::V4(Ipv4Addr::LOCALHOST),
            clients: 1,
            timeout: Duration::from_millis(10),
            silence_limit: Some(Duration::from_secs(10)),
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
    /// An option is out of its meaningful range.
    #[error("invalid server option {option} = {value}: {why}")]
    Option {
        /// The option's name (`clients`, `laps`, `port`).
        option: &'static str,
        /// The offending value, formatted.
        value: String,
        /// Why it is refused.
        why: &'static str,
    },
    /// A port could not be bound.
    #[error("cannot bind UDP {address}: {source}")]
    Bind {
        /// The address and port.
        address: SocketAddr,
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
    /// The counts at the end of the session.
    pub counts: PortCounts,
    /// Lap times of every race, in order.
    pub lap_times: Vec<f64>,
}

/// The counts of one port so far ([`ServerHandle::counts`] while it runs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PortCounts {
    /// The port.
    pub port: u16,
    /// Races started (one per identification).
    pub races: u64,
    /// Ticks simulated.
    pub ticks: u64,
    /// Ticks with no answer in time (the last action was reused).
    pub timeouts: u64,
    /// Datagrams ignored while waiting for an identification.
    pub ignored: u64,
    /// Datagrams from an address other than the racing client's, dropped.
    pub foreign: u64,
    /// Races ended because the client was silent for [`ServerOptions::silence_limit`].
    pub abandoned: u64,
}

/// The live counters behind [`PortCounts`], shared by a session and the handles.
#[derive(Debug, Default)]
struct LiveCounts {
    port: u16,
    races: AtomicU64,
    ticks: AtomicU64,
    timeouts: AtomicU64,
    ignored: AtomicU64,
    foreign: AtomicU64,
    abandoned: AtomicU64,
}

impl LiveCounts {
    fn bump(counter: &AtomicU64) -> u64 {
        counter.fetch_add(1, Ordering::Relaxed) + 1
    }

    fn snapshot(&self) -> PortCounts {
        let read = |c: &AtomicU64| c.load(Ordering::Relaxed);
        PortCounts {
            port: self.port,
            races: read(&self.races),
            ticks: read(&self.ticks),
            timeouts: read(&self.timeouts),
            ignored: read(&self.ignored),
            foreign: read(&self.foreign),
            abandoned: read(&self.abandoned),
        }
    }
}

/// Stops a running server, and reads its counts, from another thread.
#[derive(Debug, Clone)]
pub struct ServerHandle {
    stop: Arc<AtomicBool>,
    counts: Arc<[LiveCounts]>,
}

impl ServerHandle {
    /// Ends every session: clients in a race get `***shutdown***`.
    pub fn shutdown(&self) {
        self.stop.store(true, Ordering::SeqCst);
    }

    /// Each port's counts so far, in client order.
    pub fn counts(&self) -> Vec<PortCounts> {
        self.counts.iter().map(LiveCounts::snapshot).collect()
    }
}

/// The bound server; [`Server::run`] serves until every session ends.
#[derive(Debug)]
pub struct Server {
    track: Arc<Track>,
    sockets: Vec<UdpSocket>,
    options: ServerOptions,
    handle: ServerHandle,
}

impl Server {
    /// Binds `options.clients` consecutive UDP ports on `options.address` from
    /// `port` (3001 is scr_server's). Port 0 lets the OS pick each port.
    ///
    /// Refuses 0 clients, a 0-lap race, and ports that would run past 65535.
    pub fn bind(
        track: impl Into<Arc<Track>>,
        port: u16,
        options: ServerOptions,
    ) -> Result<Self, ServerError> {
        let ports = ports(port, options.clients)?;
        if options.sim.laps == Some(0) {
            return Err(ServerError::Option {
                option: "laps",
                value: "0".into(),
                why: "a race needs at least 1 lap (or no limit)",
            });
        }
        let mut sockets = Vec::with_capacity(ports.len());
        for p in ports {
            let address = SocketAddr::new(options.address, p);
            let socket =
                UdpSocket::bind(address).map_err(|source| ServerError::Bind { address, source })?;
            sockets.push(socket);
        }
        let counts: Arc<[LiveCounts]> = sockets
            .iter()
            .map(|s| LiveCounts {
                port: s.local_addr().map(|a| a.port()).unwrap_or(0),
                ..LiveCounts::default()
            })
            .collect();
        Ok(Self {
            track: track.into(),
            sockets,
            options,
            handle: ServerHandle {
                stop: Arc::new(AtomicBool::new(false)),
                counts,
            },
        })
    }

    /// The bound ports, in client order.
    pub fn ports(&self) -> Vec<u16> {
        self.handle.counts.iter().map(|c| c.port).collect()
    }

    /// The bound addresses, in client order.
    pub fn local_addrs(&self) -> Vec<SocketAddr> {
        self.ports()
            .into_iter()
            .map(|p| SocketAddr::new(self.options.address, p))
            .collect()
    }

    /// A handle that stops the server and reads its counts.
    pub fn handle(&self) -> ServerHandle {
        self.handle.clone()
    }

    /// Serves every port, one thread each, until all sessions end.
    pub fn run(self) -> Result<Vec<SessionReport>, ServerError> {
        let Server {
            track,
            sockets,
            options,
            handle,
        } = self;
        let threads: Vec<_> = sockets
            .into_iter()
            .enumerate()
            .map(|(k, socket)| {
                let counts = Arc::clone(&handle.counts);
                let port = counts[k].port;
                let session = Session {
                    socket,
                    port,
                    world: Simulation::new(Arc::clone(&track), options.sim.clone()),
                    options: options.clone(),
                    stop: Arc::clone(&handle.stop),
                    counts,
                    index: k,
                    lap_times: Vec::new(),
                    read_timeout: None,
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

/// The ports of `clients` clients from `first` (all 0 when the OS picks them).
fn ports(first: u16, clients: usize) -> Result<Vec<u16>, ServerError> {
    if clients == 0 {
        return Err(ServerError::Option {
            option: "clients",
            value: "0".into(),
            why: "a server needs at least 1 client port",
        });
    }
    if first == 0 {
        return Ok(vec![0; clients]);
    }
    let last = usize::from(first) + clients - 1;
    if last > usize::from(u16::MAX) {
        return Err(ServerError::Option {
            option: "port",
            value: format!("{first} with {clients} clients (last port {last})"),
            why: "the consecutive ports run past 65535",
        });
    }
    Ok((0..clients).map(|k| first + k as u16).collect())
}

/// One port: one client at a time, one simulation.
struct Session {
    socket: UdpSocket,
    port: u16,
    world: Simulation,
    options: ServerOptions,
    stop: Arc<AtomicBool>,
    counts: Arc<[LiveCounts]>,
    index: usize,
    lap_times: Vec<f64>,
    /// The socket's read timeout as last set (set again only when it changes).
    read_timeout: Option<Duration>,
}

/// How a race ended.
enum RaceEnd {
    /// The client asked for a restart (meta 1).
    Restart,
    /// The client was silent for the silence limit; the port serves the next one.
    Abandoned,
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

    fn counts(&self) -> &LiveCounts {
        &self.counts[self.index]
    }

    fn log(&self, what: std::fmt::Arguments<'_>) {
        if self.options.verbose {
            eprintln!("[scr-sim :{}] {what}", self.port);
        }
    }

    fn set_read_timeout(&mut self, timeout: Duration) -> Result<(), ServerError> {
        // Never zero, which the OS reads as "block forever".
        let timeout = timeout.max(Duration::from_micros(1));
        if self.read_timeout != Some(timeout) {
            self.socket
                .set_read_timeout(Some(timeout))
                .map_err(|e| self.io(e))?;
            self.read_timeout = Some(timeout);
        }
        Ok(())
    }

    fn serve(mut self) -> Result<SessionReport, ServerError> {
        loop {
            let Some((client, angles)) = self.wait_for_identification()? else {
                return Ok(self.report());
            };
            let races = LiveCounts::bump(&self.counts().races);
            let end = self.race(client, angles)?;
            let counts = self.counts().snapshot();
            let why = match end {
                RaceEnd::Restart => "the client asked for a restart",
                RaceEnd::Abandoned => "the client went silent",
                RaceEnd::Shutdown => "the race is over",
            };
            self.log(format_args!(
                "race {races} with {client} ended ({why}); on this port so far: {} ticks, \
                 {} timeouts, {} datagrams from other addresses dropped, {} ignored",
                counts.ticks, counts.timeouts, counts.foreign, counts.ignored
            ));
            match end {
                RaceEnd::Restart | RaceEnd::Abandoned => {
                    if self
                        .options
                        .max_races
                        .is_some_and(|m| races >= u64::from(m))
                    {
                        return Ok(self.report());
                    }
                }
                RaceEnd::Shutdown => return Ok(self.report()),
            }
        }
    }

    fn report(self) -> SessionReport {
        SessionReport {
            counts: self.counts().snapshot(),
            lap_times: self.lap_times,
        }
    }

    /// Waits for `SCR…` from anyone, ignoring anything else; `None` when stopped.
    fn wait_for_identification(&mut self) -> Result<Option<(SocketAddr, [f64; 19])>, ServerError> {
        self.log(format_args!("waiting for request on port {}", self.port));
        self.set_read_timeout(POLL)?;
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
                    LiveCounts::bump(&self.counts().ignored);
                    self.log(format_args!("ignoring a datagram from {from}: {e}"));
                }
            }
        }
    }

    /// Waits until `deadline` for a datagram from `client`; every datagram from
    /// another address is counted and dropped. `Ok(None)` on timeout.
    fn recv_from_client(
        &mut self,
        client: SocketAddr,
        deadline: Instant,
        buf: &mut [u8],
    ) -> Result<Option<usize>, ServerError> {
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Ok(None);
            }
            // The whole tick's timeout in the usual case, so the call is skipped.
            self.set_read_timeout(if left >= self.options.timeout {
                self.options.timeout
            } else {
                left
            })?;
            match self.socket.recv_from(buf) {
                Ok((n, from)) if from == client => return Ok(Some(n)),
                Ok((_, from)) => {
                    let dropped = LiveCounts::bump(&self.counts().foreign);
                    // The first and then every power of ten: a flood must not flood stderr.
                    if is_power_of_ten(dropped) {
                        self.log(format_args!(
                            "dropped a datagram from {from}: the race belongs to {client} \
                             ({dropped} dropped on this port)"
                        ));
                    }
                }
                Err(e) if is_timeout(&e) || e.kind() == io::ErrorKind::ConnectionReset => {
                    return Ok(None);
                }
                Err(e) => return Err(self.io(e)),
            }
        }
    }

    /// One race from the start until restart, silence or shutdown.
    fn race(&mut self, client: SocketAddr, angles: [f64; 19]) -> Result<RaceEnd, ServerError> {
        // A fresh world, or one the previous race's end already restarted.
        self.world.set_angles(angles);
        let mut frame = SensorFrame::default();
        let mut out = Vec::with_capacity(1024);
        let mut buf = [0u8; MAX_DATAGRAM];
        let mut action = Action::default();
        let wall_start = Instant::now();
        let sim_start = self.world.time();
        let mut last_heard = Instant::now();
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

            let deadline = Instant::now() + self.options.timeout;
            match self.recv_from_client(client, deadline, &mut buf)? {
                Some(n) => {
                    action = Action::parse(&buf[..n]);
                    last_heard = Instant::now();
                }
                None => {
                    LiveCounts::bump(&self.counts().timeouts);
                    self.log(format_args!("Timeout for client answer"));
                    if self
                        .options
                        .silence_limit
                        .is_some_and(|limit| last_heard.elapsed() >= limit)
                    {
                        // Tell the client, in case it comes back, and serve the next one.
                        self.socket
                            .send_to(SHUTDOWN, client)
                            .map_err(|e| self.io(e))?;
                        self.world.restart();
                        LiveCounts::bump(&self.counts().abandoned);
                        return Ok(RaceEnd::Abandoned);
                    }
                }
            }
            let outcome = self.world.step(&action);
            LiveCounts::bump(&self.counts().ticks);
            if let Some(lap) = outcome.lap_time {
                self.lap_times.push(lap);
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

fn is_power_of_ten(mut n: u64) -> bool {
    while n >= 10 && n.is_multiple_of(10) {
        n /= 10;
    }
    n == 1
}

fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ports_are_consecutive_and_never_wrap() {
        assert_eq!(ports(3001, 3).unwrap(), vec![3001, 3002, 3003]);
        assert_eq!(ports(65533, 3).unwrap(), vec![65533, 65534, 65535]);
        assert_eq!(ports(0, 2).unwrap(), vec![0, 0]);
        let err = ports(65535, 3).unwrap_err().to_string();
        assert!(
            err.contains("65535 with 3 clients") && err.contains("65537"),
            "{err}"
        );
        let err = ports(3001, 0).unwrap_err().to_string();
        assert!(err.contains("clients = 0"), "{err}");
    }

    #[test]
    fn powers_of_ten_are_logged() {
        let logged: Vec<u64> = (1..=1000).filter(|&n| is_power_of_ten(n)).collect();
        assert_eq!(logged, vec![1, 10, 100, 1000]);
    }
}

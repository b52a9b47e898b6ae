//! [`UdpLink`]: an SCR client over UDP, for real TORCS (scr_server) or
//! `erl-racing serve`.
//!
//! The protocol as the server behaves (`scr-captures/`): identify with
//! `SCR(init a1 … a19)` until `***identified***`; then one sensor datagram per tick,
//! answered by one action; `meta 1` asks for a restart, answered by `***restart***`,
//! after which the server reopens its port and waits for a new identification (the
//! first try is often lost); `***shutdown***` ends the race.
//!
//! A one-car server races one client at a time and ignores (real TORCS: reads as an
//! action) every identification while its race runs, so a link is meant to live for a
//! whole run: each [`Link::reset`] ends the running race with `meta 1` and identifies
//! again from the same socket, and [`UdpLink::close`] (or dropping the link) sends a
//! last `meta 1`, leaving the server waiting for its next client.

use std::io;
use std::net::{Ipv4Addr, Ipv6Addr, SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::{Duration, Instant};

use scr_proto::{Action, CLIENT_DEFAULT_ANGLES, SensorFrame};
use socket2::{Domain, Protocol, Socket, Type};

use crate::EnvError;
use crate::launcher::TorcsLauncher;
use crate::link::{Link, Tick};
use crate::wire::{self, ServerDatagram};

/// Largest datagram we read; scr_server's sensor messages are about 600 bytes.
const RECV_BUFFER: usize = 4096;

/// Where the server is and how long to wait for it.
#[derive(Debug, Clone, PartialEq)]
pub struct UdpConfig {
    /// The server's address; TORCS's first scr_server car listens on port 3001.
    pub server: SocketAddr,
    /// The client id the server expects ("SCR" for scr_server).
    pub client_id: String,
    /// Give up identifying after this long (covers a TORCS that is still loading).
    pub identify_timeout: Duration,
    /// Send the identification again after this long without an answer.
    pub identify_retry: Duration,
    /// Give up waiting for `***restart***` after a `meta 1` after this long.
    pub restart_timeout: Duration,
    /// Give up waiting for the next sensor message after an action after this long.
    /// Real TORCS sends one at least every 10 ms, so silence this long means it is gone.
    pub reply_timeout: Duration,
}

impl UdpConfig {
    /// A server on this machine at `port` (3001 for TORCS's first SCR car), with the
    /// default waits: identify 30 s retrying every 5 ms, restart 5 s, reply 1 s.
    pub fn localhost(port: u16) -> Self {
        Self::new(SocketAddr::from((Ipv4Addr::LOCALHOST, port)))
    }

    /// A server given as `host:port` (e.g. `"torcs-box:3001"`), resolved now; the
    /// first address found is used.
    pub fn resolve(host_port: &str) -> Result<Self, EnvError> {
        let bad = |why| EnvError::Config {
            key: "udp.server",
            value: host_port.to_owned(),
            why,
        };
        let mut addrs = host_port
            .to_socket_addrs()
            .map_err(|_| bad("cannot resolve host:port"))?;
        let addr = addrs.next().ok_or_else(|| bad("the name has no address"))?;
        Ok(Self::new(addr))
    }

    /// A server at `server`, with the default waits.
    pub fn new(server: SocketAddr) -> Self {
        Self {
            server,
            client_id: "SCR".into(),
            identify_timeout: Duration::from_secs(30),
            identify_retry: Duration::from_millis(5),
            restart_timeout: Duration::from_secs(5),
            reply_timeout: Duration::from_secs(1),
        }
    }
}

/// What a [`UdpLink`] has seen, for diagnosing a flaky connection.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UdpCounters {
    /// Identifications sent (each retry counts).
    pub identifications_sent: u64,
    /// Races started (identifications answered).
    pub races: u64,
    /// Datagrams from an address other than the server's, ignored.
    pub foreign_datagrams: u64,
    /// Sensor messages dropped because a newer one was already queued.
    pub stale_frames: u64,
    /// `meta 1` requests that got no `***restart***` in time (the link identified
    /// afresh anyway).
    pub restarts_unanswered: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Session {
    /// Nobody has identified with the current server process.
    Unidentified,
    /// A race is running and we are its driver.
    Racing,
    /// The server sent `***shutdown***`.
    RaceOver,
}

/// An SCR client over UDP.
#[derive(Debug)]
pub struct UdpLink {
    config: UdpConfig,
    socket: UdpSocket,
    angles: [f64; 19],
    session: Session,
    launcher: Option<TorcsLauncher>,
    recv_buf: Vec<u8>,
    send_buf: Vec<u8>,
    read_timeout: Option<Duration>,
    counters: UdpCounters,
}

impl UdpLink {
    /// Opens a socket to `config.server`. Nothing is sent until the first reset.
    pub fn connect(config: UdpConfig) -> Result<Self, EnvError> {
        let server = config.server;
        let socket_err = |source| EnvError::Socket { server, source };
        let socket = Socket::new(
            Domain::for_address(server),
            Type::DGRAM,
            Some(Protocol::UDP),
        )
        .map_err(socket_err)?;
        let local: SocketAddr = if server.is_ipv4() {
            (Ipv4Addr::UNSPECIFIED, 0).into()
        } else {
            (Ipv6Addr::UNSPECIFIED, 0).into()
        };
        socket.bind(&local.into()).map_err(socket_err)?;
        // A connected UDP socket only receives from the server; we still check below.
        socket.connect(&server.into()).map_err(socket_err)?;
        Ok(Self {
            config,
            socket: socket.into(),
            angles: CLIENT_DEFAULT_ANGLES,
            session: Session::Unidentified,
            launcher: None,
            recv_buf: vec![0; RECV_BUFFER],
            send_buf: Vec::with_capacity(256),
            read_timeout: None,
            counters: UdpCounters::default(),
        })
    }

    /// Lets `launcher` start (and restart) the server process before episodes.
    pub fn with_launcher(mut self, launcher: TorcsLauncher) -> Self {
        self.launcher = Some(launcher);
        self
    }

    /// The launcher, if any.
    pub fn launcher_mut(&mut self) -> Option<&mut TorcsLauncher> {
        self.launcher.as_mut()
    }

    /// The configuration.
    pub fn config(&self) -> &UdpConfig {
        &self.config
    }

    /// Our local address (useful for tests and firewall rules).
    pub fn local_addr(&self) -> io::Result<SocketAddr> {
        self.socket.local_addr()
    }

    /// What the link has seen so far.
    pub fn counters(&self) -> UdpCounters {
        self.counters
    }

    fn send(&self, bytes: &[u8]) -> Result<(), EnvError> {
        match self.socket.send(bytes) {
            Ok(_) => Ok(()),
            Err(source) => Err(EnvError::Io {
                op: "send",
                server: self.config.server,
                source,
            }),
        }
    }

    fn send_action(&mut self, action: &Action) -> Result<(), EnvError> {
        wire::encode_action(action, &mut self.send_buf);
        let buf = std::mem::take(&mut self.send_buf);
        let sent = self.send(&buf);
        self.send_buf = buf;
        sent
    }

    /// Receives one datagram from the server before `deadline`; `Ok(None)` on timeout.
    /// Ignores datagrams from other addresses. `refused_is_silence` treats an ICMP
    /// "port unreachable" (the server's port is closed, e.g. during a TORCS restart)
    /// as no answer yet.
    fn recv(
        &mut self,
        deadline: Instant,
        frame: &mut SensorFrame,
        refused_is_silence: bool,
    ) -> Result<Option<ServerDatagram>, EnvError> {
        loop {
            let now = Instant::now();
            if now >= deadline {
                return Ok(None);
            }
            self.set_read_timeout(deadline - now)?;
            match self.socket.recv_from(&mut self.recv_buf) {
                Ok((len, from)) => {
                    if from != self.config.server {
                        self.counters.foreign_datagrams += 1;
                        continue;
                    }
                    return self.decode(len, frame).map(Some);
                }
                Err(e) if is_timeout(&e) => return Ok(None),
                Err(e) if e.kind() == io::ErrorKind::ConnectionRefused && refused_is_silence => {
                    // Nobody listens yet; wait out the rest of this try.
                    let left = deadline.saturating_duration_since(Instant::now());
                    std::thread::sleep(self.config.identify_retry.min(left));
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(source) => {
                    return Err(EnvError::Io {
                        op: "receive",
                        server: self.config.server,
                        source,
                    });
                }
            }
        }
    }

    fn decode(&self, len: usize, frame: &mut SensorFrame) -> Result<ServerDatagram, EnvError> {
        let bytes = &self.recv_buf[..len];
        wire::read_server(bytes, frame).map_err(|reason| EnvError::Garbled {
            server: self.config.server,
            len,
            preview: String::from_utf8_lossy(&bytes[..len.min(48)]).into_owned(),
            reason,
        })
    }

    fn set_read_timeout(&mut self, timeout: Duration) -> Result<(), EnvError> {
        // Whole milliseconds, rounded up: the usual wait then repeats exactly and costs
        // no system call; never zero, which the OS reads as "block forever".
        let millis = timeout.as_nanos().div_ceil(1_000_000).max(1);
        let timeout = Duration::from_millis(u64::try_from(millis).unwrap_or(u64::MAX));
        if self.read_timeout != Some(timeout) {
            self.socket
                .set_read_timeout(Some(timeout))
                .map_err(|source| EnvError::Io {
                    op: "receive",
                    server: self.config.server,
                    source,
                })?;
            self.read_timeout = Some(timeout);
        }
        Ok(())
    }

    /// Sends the identification every `identify_retry` until `***identified***`.
    fn identify(&mut self, frame: &mut SensorFrame) -> Result<(), EnvError> {
        wire::encode_identification(&self.config.client_id, &self.angles, &mut self.send_buf);
        let identification = self.send_buf.clone();
        let started = Instant::now();
        let deadline = started + self.config.identify_timeout;
        while Instant::now() < deadline {
            match self.send(&identification) {
                Ok(()) => {}
                // The server's port is closed right now (restarting); try again.
                Err(EnvError::Io { source, .. })
                    if source.kind() == io::ErrorKind::ConnectionRefused => {}
                Err(e) => return Err(e),
            }
            self.counters.identifications_sent += 1;
            let try_deadline = (Instant::now() + self.config.identify_retry).min(deadline);
            loop {
                match self.recv(try_deadline, frame, true) {
                    Ok(Some(ServerDatagram::Identified)) => {
                        self.counters.races += 1;
                        self.session = Session::Racing;
                        return Ok(());
                    }
                    // Leftovers of an old race: keep listening.
                    Ok(Some(_)) => {}
                    Ok(None) => break,
                    // Garbage while identifying is most likely an old race's tail
                    // (or a stranger); a real answer can still follow.
                    Err(EnvError::Garbled { .. }) => {}
                    Err(e) => return Err(e),
                }
            }
        }
        Err(EnvError::ServerSilent {
            server: self.config.server,
            waited: started.elapsed(),
            phase: "identifying (no ***identified***)",
        })
    }

    /// Sends `meta 1` and waits for `***restart***` (or `***shutdown***`). Whatever
    /// happens the session is over: the next step is an identification.
    fn request_restart(&mut self, frame: &mut SensorFrame) -> Result<(), EnvError> {
        self.session = Session::Unidentified;
        // Ticks the server ran while nobody answered (between episodes) are stale; a
        // `***shutdown***` among them means the race is over already (the server gave
        // it up, or it ended) and there is nothing to restart.
        loop {
            match self.recv_queued(frame) {
                Ok(None) => break,
                Ok(Some(ServerDatagram::Shutdown | ServerDatagram::Restart)) => return Ok(()),
                Ok(Some(_)) | Err(EnvError::Garbled { .. }) => {}
                Err(e) => return Err(e),
            }
        }
        let restart = Action::restart();
        self.send_action(&restart)?;
        let started = Instant::now();
        let deadline = started + self.config.restart_timeout;
        loop {
            // A `meta 1` answering a tick that crossed the restart reaches a closed port
            // (TORCS reloads the race): the "port unreachable" it earns is no failure.
            match self.recv(deadline, frame, true)? {
                Some(ServerDatagram::Restart | ServerDatagram::Shutdown) => return Ok(()),
                // Ticks already on their way when the server read meta 1: TORCS's race
                // manager may still run a few; each may wait for an answer.
                Some(ServerDatagram::Sensors) => self.send_action(&restart)?,
                Some(ServerDatagram::Identified) => {}
                None => {
                    return Err(EnvError::ServerSilent {
                        server: self.config.server,
                        waited: started.elapsed(),
                        phase: "waiting for ***restart*** after meta 1",
                    });
                }
            }
        }
    }

    /// Ends the running race with `meta 1` and waits (up to `restart_timeout`) for
    /// the server's `***restart***`, so the server is ready for another client; does
    /// nothing when no race runs. Dropping the link sends the `meta 1` without waiting.
    pub fn close(&mut self) -> Result<(), EnvError> {
        if self.session != Session::Racing {
            return Ok(());
        }
        let mut frame = SensorFrame::default();
        self.request_restart(&mut frame)
    }

    /// Waits for the next sensor message; keeps only the newest if several are queued.
    fn next_frame(
        &mut self,
        frame: &mut SensorFrame,
        phase: &'static str,
    ) -> Result<Tick, EnvError> {
        let started = Instant::now();
        let deadline = started + self.config.reply_timeout;
        loop {
            match self.recv(deadline, frame, false)? {
                Some(ServerDatagram::Sensors) => break,
                Some(ServerDatagram::Identified) => {}
                Some(ServerDatagram::Shutdown) => {
                    self.session = Session::RaceOver;
                    return Ok(Tick::RaceOver);
                }
                Some(ServerDatagram::Restart) => {
                    self.session = Session::Unidentified;
                    return Err(EnvError::UnexpectedRestart {
                        server: self.config.server,
                    });
                }
                None => {
                    return Err(EnvError::ServerSilent {
                        server: self.config.server,
                        waited: started.elapsed(),
                        phase,
                    });
                }
            }
        }
        self.drain_stale(frame)
    }

    /// After a late answer TORCS has queued newer ticks: use the newest frame.
    fn drain_stale(&mut self, frame: &mut SensorFrame) -> Result<Tick, EnvError> {
        loop {
            match self.recv_queued(frame)? {
                None => return Ok(Tick::Sensors),
                Some(ServerDatagram::Sensors) => self.counters.stale_frames += 1,
                Some(ServerDatagram::Identified) => {}
                Some(ServerDatagram::Shutdown) => {
                    self.session = Session::RaceOver;
                    return Ok(Tick::RaceOver);
                }
                Some(ServerDatagram::Restart) => {
                    self.session = Session::Unidentified;
                    return Err(EnvError::UnexpectedRestart {
                        server: self.config.server,
                    });
                }
            }
        }
    }

    /// One datagram that is already waiting, without blocking.
    fn recv_queued(&mut self, frame: &mut SensorFrame) -> Result<Option<ServerDatagram>, EnvError> {
        let io_err = |server, source| EnvError::Io {
            op: "receive",
            server,
            source,
        };
        self.socket
            .set_nonblocking(true)
            .map_err(|e| io_err(self.config.server, e))?;
        let result = loop {
            match self.socket.recv_from(&mut self.recv_buf) {
                Ok((_, from)) if from != self.config.server => {
                    self.counters.foreign_datagrams += 1;
                }
                Ok((len, _)) => break Ok(Some(len)),
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => break Ok(None),
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => break Err(io_err(self.config.server, e)),
            }
        };
        self.socket
            .set_nonblocking(false)
            .map_err(|e| io_err(self.config.server, e))?;
        match result? {
            Some(len) => self.decode(len, frame).map(Some),
            None => Ok(None),
        }
    }
}

fn is_timeout(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}

impl Link for UdpLink {
    fn set_angles(&mut self, angles: [f64; 19]) {
        self.angles = angles;
    }

    fn reset(&mut self, _seed: u64, frame: &mut SensorFrame) -> Result<(), EnvError> {
        if let Some(launcher) = &mut self.launcher
            && launcher.before_episode()?
        {
            self.session = Session::Unidentified;
        }
        if self.session == Session::Racing {
            match self.request_restart(frame) {
                Ok(()) => {}
                // No ***restart***: the server may have given the race up and be waiting
                // for an identification already (its ***shutdown*** lost in a full
                // receive buffer). If it is not, identifying fails in its turn.
                Err(EnvError::ServerSilent { .. }) => self.counters.restarts_unanswered += 1,
                Err(e) => return Err(e),
            }
        }
        self.identify(frame)?;
        match self.next_frame(frame, "waiting for the first sensor message")? {
            Tick::Sensors => Ok(()),
            Tick::RaceOver => Err(EnvError::ServerSilent {
                server: self.config.server,
                waited: Duration::ZERO,
                phase: "starting a race (the server shut down at once)",
            }),
        }
    }

    fn step(&mut self, action: &Action, frame: &mut SensorFrame) -> Result<Tick, EnvError> {
        match self.session {
            Session::Racing => {}
            Session::RaceOver => return Ok(Tick::RaceOver),
            Session::Unidentified => return Err(EnvError::NotReset),
        }
        self.send_action(action)?;
        self.next_frame(frame, "waiting for sensors after an action")
    }

    fn close(&mut self) -> Result<(), EnvError> {
        UdpLink::close(self)
    }
}

impl Drop for UdpLink {
    /// Leaves the server free for the next client: a race still running gets `meta 1`
    /// (one datagram, not waited for; [`UdpLink::close`] waits for the answer).
    fn drop(&mut self) {
        if self.session == Session::Racing {
            let _ = self.send_action(&Action::restart());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resolves_host_and_port() {
        let config = UdpConfig::resolve("127.0.0.1:3005").unwrap();
        assert_eq!(config.server, SocketAddr::from((Ipv4Addr::LOCALHOST, 3005)));
        let err = UdpConfig::resolve("no port here").unwrap_err();
        assert!(err.to_string().contains("no port here"), "{err}");
    }
}

//! Everything that can go wrong between a policy and an SCR server.

use std::io;
use std::net::SocketAddr;
use std::time::Duration;

/// An error from the environment or from the link under it.
///
/// Every variant names the address, phase or value that was wrong, so that a CLI can
/// print it as one readable line.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// The local UDP socket could not be created, bound or connected.
    #[error("cannot open a UDP socket to {server}: {source}")]
    Socket {
        /// The SCR server we wanted to talk to.
        server: SocketAddr,
        /// What the operating system said.
        source: io::Error,
    },
    /// Sending or receiving a datagram failed for a reason other than a timeout.
    #[error("UDP {op} with {server} failed: {source}")]
    Io {
        /// `"send"` or `"receive"`.
        op: &'static str,
        /// The SCR server.
        server: SocketAddr,
        /// What the operating system said.
        source: io::Error,
    },
    /// The server did not answer within the configured time.
    #[error("SCR server {server} sent nothing for {waited:?} while {phase}")]
    ServerSilent {
        /// The SCR server.
        server: SocketAddr,
        /// How long we waited.
        waited: Duration,
        /// What we were waiting for, e.g. `"identifying"` or `"waiting for sensors"`.
        phase: &'static str,
    },
    /// A datagram from the server was neither a sensor message nor a control message.
    #[error(
        "SCR server {server} sent an unreadable datagram ({len} bytes, starts {preview:?}): {reason}"
    )]
    Garbled {
        /// The SCR server.
        server: SocketAddr,
        /// Length of the datagram in bytes.
        len: usize,
        /// The first bytes of the datagram, lossily decoded.
        preview: String,
        /// The parser's explanation.
        reason: String,
    },
    /// The server sent `***restart***` in the middle of an episode, which it does only
    /// when some other client asked for a restart or the race was reset under us.
    #[error("SCR server {server} restarted the race in the middle of an episode")]
    UnexpectedRestart {
        /// The SCR server.
        server: SocketAddr,
    },
    /// The simulator could not be built or stepped.
    #[error("embedded simulator: {0}")]
    Simulator(String),
    /// The TORCS launcher could not start its command.
    #[error("cannot launch `{command}`: {source}")]
    Launch {
        /// The program that was started.
        command: String,
        /// What the operating system said.
        source: io::Error,
    },
    /// `step` was called before the first `reset`.
    #[error("step called before reset")]
    NotReset,
    /// `step` was called after the episode had ended; call `reset` first.
    #[error("step called after the episode ended ({0}); call reset first")]
    EpisodeOver(crate::EndReason),
    /// A configuration value is out of its meaningful range.
    #[error("invalid environment configuration: {key} = {value} ({why})")]
    Config {
        /// The configuration key.
        key: &'static str,
        /// The offending value, formatted.
        value: String,
        /// Why it is invalid.
        why: &'static str,
    },
}

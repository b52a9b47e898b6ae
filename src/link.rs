//! Where a run drives: the embedded simulator (the default) or an SCR server over UDP
//! (real TORCS with scr_server, or `erl-racing serve`), named as on the command line.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// `embedded` or `udp://HOST:PORT`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum LinkSpec {
    /// scr-sim in process, one simulator per episode (so episodes can run in parallel).
    #[default]
    Embedded,
    /// An SCR server at `host:port`; its own track and grid, one episode at a time.
    Udp(String),
}

/// A `--link` value that is neither `embedded` nor `udp://HOST:PORT`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("link {0:?}: expected `embedded` or `udp://HOST:PORT` (e.g. udp://127.0.0.1:3001)")]
pub struct BadLink(String);

impl FromStr for LinkSpec {
    type Err = BadLink;

    fn from_str(s: &str) -> Result<Self, BadLink> {
        if s == "embedded" {
            return Ok(Self::Embedded);
        }
        match s.strip_prefix("udp://") {
            Some(host_port)
                if host_port.rsplit_once(':').is_some_and(|(host, port)| {
                    !host.is_empty() && port.parse::<u16>().is_ok()
                }) =>
            {
                Ok(Self::Udp(host_port.to_owned()))
            }
            _ => Err(BadLink(s.to_owned())),
        }
    }
}

impl fmt::Display for LinkSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Embedded => f.write_str("embedded"),
            Self::Udp(host_port) => write!(f, "udp://{host_port}"),
        }
    }
}

impl Serialize for LinkSpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for LinkSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// The client settings for the server at `host_port`: scr-env's defaults, but the
/// identification is repeated every 500 ms rather than 5 ms, since a repeat that arrives
/// after the server answered is read as the race's first action.
pub fn udp_config(host_port: &str) -> Result<scr_env::UdpConfig, scr_env::EnvError> {
    Ok(scr_env::UdpConfig {
        identify_retry: std::time::Duration::from_millis(500),
        ..scr_env::UdpConfig::resolve(host_port)?
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_what_it_prints() {
        for text in ["embedded", "udp://127.0.0.1:3001", "udp://torcs-box:3002"] {
            let link: LinkSpec = text.parse().unwrap();
            assert_eq!(link.to_string(), text);
        }
        assert_eq!(
            "udp://localhost:3001".parse::<LinkSpec>().unwrap(),
            LinkSpec::Udp("localhost:3001".to_owned())
        );
    }

    #[test]
    fn rejects_what_is_not_a_link_and_says_what_would_be() {
        for text in [
            "",
            "udp://",
            "udp://host",
            "udp://:3001",
            "udp://h:99999",
            "tcp://h:1",
            "3001",
        ] {
            let err = text.parse::<LinkSpec>().unwrap_err().to_string();
            assert!(err.contains("udp://HOST:PORT"), "{text}: {err}");
        }
    }
}

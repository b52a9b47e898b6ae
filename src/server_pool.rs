//! A pool of SCR servers (`--link udp://… --link udp://…`): one persistent client per
//! server for the whole run, and a batch of episodes raced across the pool in parallel,
//! one episode per server at a time. A one-car server serves one client, so a client
//! per episode would never be identified while the previous one's race runs
//! (`docs/torcs.md`).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};

use anyhow::{Result, anyhow, bail};
use scr_env::{EnvConfig, RacingEnv, TorcsLauncher, UdpLink};
use serde::{Deserialize, Serialize};

use crate::link::LinkSpec;

/// The environment of one server in a pool.
pub type ServerEnv = RacingEnv<UdpLink>;

/// One environment per SCR server, each used by one episode at a time.
#[derive(Debug)]
pub struct ServerPool {
    envs: Vec<Mutex<ServerEnv>>,
}

impl ServerPool {
    /// Connects one client to every server of `links` (each `udp://HOST:PORT`, each
    /// once). Nothing is sent before the first episode.
    pub fn connect(
        links: &[LinkSpec],
        config: &EnvConfig,
        torcs: Option<&TorcsCommand>,
    ) -> Result<Self> {
        if links.is_empty() {
            bail!("a pool of SCR servers needs at least one --link udp://HOST:PORT");
        }
        check_links(links)?;
        let mut envs = Vec::with_capacity(links.len());
        for link in links {
            let LinkSpec::Udp(host_port) = link else {
                bail!("--link embedded is the simulator in process, not an SCR server");
            };
            let udp = udp_link(host_port, torcs)?;
            envs.push(Mutex::new(RacingEnv::new(udp, config.clone())?));
        }
        Ok(Self { envs })
    }

    /// Number of servers.
    pub fn len(&self) -> usize {
        self.envs.len()
    }

    /// Always false: [`ServerPool::connect`] refuses an empty pool.
    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    /// Runs `episode(i, env)` for every `i` in `0..count`, each on whichever server is
    /// free, and returns the results in the order of `i`. A server whose episode fails
    /// takes no more work; the others race the rest.
    pub fn run<T: Send>(
        &self,
        count: usize,
        episode: impl Fn(usize, &mut ServerEnv) -> Result<T> + Sync,
    ) -> Vec<Result<T>> {
        let next = AtomicUsize::new(0);
        let results: Mutex<Vec<Option<Result<T>>>> = Mutex::new((0..count).map(|_| None).collect());
        std::thread::scope(|scope| {
            for env in &self.envs {
                let (next, results, episode) = (&next, &results, &episode);
                scope.spawn(move || {
                    let mut env = env.lock().unwrap_or_else(PoisonError::into_inner);
                    loop {
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i >= count {
                            return;
                        }
                        let result = episode(i, &mut env);
                        let failed = result.is_err();
                        results.lock().unwrap_or_else(PoisonError::into_inner)[i] = Some(result);
                        if failed {
                            return;
                        }
                    }
                });
            }
        });
        results
            .into_inner()
            .unwrap_or_else(PoisonError::into_inner)
            .into_iter()
            .map(|r| {
                r.unwrap_or_else(|| Err(anyhow!("not raced: every server of the pool failed")))
            })
            .collect()
    }
}

/// Checks `--link`s a run may use together: each server once (a server has one car, so
/// one client), and the embedded simulator only alone.
pub fn check_links(links: &[LinkSpec]) -> Result<()> {
    if links.len() > 1 && links.contains(&LinkSpec::Embedded) {
        bail!("--link embedded cannot be mixed with SCR servers (udp://HOST:PORT)");
    }
    for (k, link) in links.iter().enumerate() {
        if links[..k].contains(link) {
            bail!("--link {link} is given twice: a server has one car, so one client");
        }
    }
    Ok(())
}

/// How a run starts the process behind each of its SCR servers (`--torcs-command`):
/// a [`TorcsLauncher`] per server, its `{port}` the server's port.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TorcsCommand {
    /// The command line, as typed (split as a POSIX shell splits words).
    pub line: String,
    /// Start a fresh process every this many episodes (`None`: only when it exited).
    pub relaunch_every: Option<u32>,
}

/// The client of the server at `host_port`, with its launcher when the run has one.
pub fn udp_link(host_port: &str, torcs: Option<&TorcsCommand>) -> Result<UdpLink> {
    let config = crate::link::udp_config(host_port)?;
    let port = config.server.port();
    let link = UdpLink::connect(config)?;
    Ok(match torcs {
        Some(torcs) => link.with_launcher(
            TorcsLauncher::from_command_line(&torcs.line, port)?
                .relaunch_every(torcs.relaunch_every),
        ),
        None => link,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn udp(port: u16) -> LinkSpec {
        LinkSpec::Udp(format!("127.0.0.1:{port}"))
    }

    #[test]
    fn a_pool_refuses_duplicates_and_embedded() {
        let config = EnvConfig::thesis();
        let err = ServerPool::connect(&[udp(3001), udp(3001)], &config, None).unwrap_err();
        assert!(err.to_string().contains("given twice"), "{err}");
        let err = ServerPool::connect(&[udp(3001), LinkSpec::Embedded], &config, None).unwrap_err();
        assert!(err.to_string().contains("embedded"), "{err}");
        assert_eq!(
            ServerPool::connect(&[udp(3001), udp(3002)], &config, None)
                .unwrap()
                .len(),
            2
        );
    }

    #[test]
    fn results_come_back_in_order_whichever_server_ran_them() {
        let pool = ServerPool::connect(
            &[udp(3001), udp(3002), udp(3003)],
            &EnvConfig::thesis(),
            None,
        )
        .unwrap();
        let results = pool.run(10, |i, _env| {
            std::thread::sleep(std::time::Duration::from_millis((10 - i as u64) * 2));
            Ok(i * i)
        });
        let squares: Vec<usize> = results.into_iter().map(Result::unwrap).collect();
        assert_eq!(squares, (0..10).map(|i| i * i).collect::<Vec<_>>());
    }

    #[test]
    fn a_failing_server_leaves_the_rest_to_the_others() {
        let pool =
            ServerPool::connect(&[udp(3001), udp(3002)], &EnvConfig::thesis(), None).unwrap();
        let bad = pool.envs[0].lock().unwrap().link().local_addr().unwrap();
        let failed = std::sync::atomic::AtomicBool::new(false);
        let results = pool.run(8, |i, env| {
            if env.link().local_addr().unwrap() == bad {
                failed.store(true, Ordering::SeqCst);
                bail!("server down");
            }
            // The good server waits until the bad one has had its episode.
            let waiting = std::time::Instant::now();
            while !failed.load(Ordering::SeqCst) && waiting.elapsed().as_secs() < 5 {
                std::thread::yield_now();
            }
            Ok(i)
        });
        assert_eq!(results.iter().filter(|r| r.is_err()).count(), 1);
        assert_eq!(results.iter().filter(|r| r.is_ok()).count(), 7);
    }
}

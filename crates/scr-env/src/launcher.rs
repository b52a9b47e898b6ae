//! Starts the SCR server process (TORCS) and starts it afresh every N episodes.
//!
//! Long TORCS sessions grow with every `meta 1` restart, and a race that ends with
//! `***shutdown***` ends the process; a launcher keeps a server available either way.
//! gym_torcs relaunches TORCS every few episodes for the same reason.
//!
//! A command line from a user (`--torcs-command "torcs -r ~/race-{port}.xml"`) is split
//! as a POSIX shell would split it (quotes, backslashes; no variables or globs), and
//! `{port}` becomes the port of the server the launcher belongs to, so one command
//! line serves a pool of servers with one race file per port.

use std::process::{Child, Command, Stdio};

use crate::EnvError;

/// A server process started from a command line.
#[derive(Debug)]
pub struct TorcsLauncher {
    command: String,
    args: Vec<String>,
    relaunch_every: Option<u32>,
    child: Option<Child>,
    episodes_since_launch: u32,
    launches: u32,
}

impl TorcsLauncher {
    /// A launcher for `command args…`, e.g. `torcs -r /path/race.xml -nofuel`.
    /// Nothing is started until the first [`TorcsLauncher::before_episode`].
    pub fn new<I, S>(command: impl Into<String>, args: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        Self {
            command: command.into(),
            args: args.into_iter().map(Into::into).collect(),
            relaunch_every: None,
            child: None,
            episodes_since_launch: 0,
            launches: 0,
        }
    }

    /// A launcher for a command line typed by a user, split into words as a POSIX
    /// shell does; every `{port}` in it becomes `port`. An empty line or an unclosed
    /// quote is an error naming the line.
    pub fn from_command_line(line: &str, port: u16) -> Result<Self, EnvError> {
        let bad = |why| EnvError::Config {
            key: "torcs_command",
            value: format!("{line:?}"),
            why,
        };
        let words =
            shlex::split(line).ok_or_else(|| bad("an unclosed quote or a trailing backslash"))?;
        let port = port.to_string();
        let mut words = words.into_iter().map(|w| w.replace("{port}", &port));
        let command = words.next().ok_or_else(|| bad("no command"))?;
        Ok(Self::new(command, words))
    }

    /// The program and its arguments, as they will be started.
    pub fn command_line(&self) -> (&str, &[String]) {
        (&self.command, &self.args)
    }

    /// Starts a fresh process every `episodes` episodes (0 or `None`: only when the
    /// process has exited).
    pub fn relaunch_every(mut self, episodes: impl Into<Option<u32>>) -> Self {
        self.relaunch_every = episodes.into().filter(|&n| n > 0);
        self
    }

    /// Called before each episode: (re)starts the process when none runs, it has
    /// exited, or `relaunch_every` episodes have passed. Returns whether it started one,
    /// in which case the caller must identify afresh.
    pub fn before_episode(&mut self) -> Result<bool, EnvError> {
        let due = self
            .relaunch_every
            .is_some_and(|n| self.episodes_since_launch >= n);
        let launched = if due || !self.is_running() {
            self.stop();
            let child = Command::new(&self.command)
                .args(&self.args)
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .map_err(|source| EnvError::Launch {
                    command: self.command.clone(),
                    source,
                })?;
            self.child = Some(child);
            self.episodes_since_launch = 0;
            self.launches += 1;
            true
        } else {
            false
        };
        self.episodes_since_launch += 1;
        Ok(launched)
    }

    /// Whether the process is alive.
    pub fn is_running(&mut self) -> bool {
        match &mut self.child {
            Some(child) => matches!(child.try_wait(), Ok(None)),
            None => false,
        }
    }

    /// The running process's id.
    pub fn pid(&self) -> Option<u32> {
        self.child.as_ref().map(Child::id)
    }

    /// How many processes this launcher has started.
    pub fn launches(&self) -> u32 {
        self.launches
    }

    /// Kills the process (if any) and waits for it.
    pub fn stop(&mut self) {
        if let Some(mut child) = self.child.take() {
            // It may have exited already; either way, reap it.
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

impl Drop for TorcsLauncher {
    fn drop(&mut self) {
        self.stop();
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn relaunches_every_n_episodes_and_kills_the_old_process() {
        let mut launcher = TorcsLauncher::new("sleep", ["30"]).relaunch_every(2);
        assert!(launcher.before_episode().unwrap());
        let first = launcher.pid().unwrap();
        assert!(!launcher.before_episode().unwrap());
        assert_eq!(launcher.pid(), Some(first));
        assert!(launcher.before_episode().unwrap());
        assert_ne!(launcher.pid(), Some(first));
        assert_eq!(launcher.launches(), 2);
        // The first process is gone: /proc has no entry for it once reaped.
        assert!(!std::path::Path::new(&format!("/proc/{first}")).exists());
        launcher.stop();
        assert!(!launcher.is_running());
    }

    #[test]
    fn a_process_that_exited_is_started_again() {
        let mut launcher = TorcsLauncher::new("true", Vec::<String>::new());
        assert!(launcher.before_episode().unwrap());
        // `true` exits at once; wait until it has.
        for _ in 0..200 {
            if !launcher.is_running() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        assert!(launcher.before_episode().unwrap());
        assert_eq!(launcher.launches(), 2);
    }

    #[test]
    fn a_command_line_is_split_like_a_shell_and_gets_its_port() {
        let launcher = TorcsLauncher::from_command_line(
            r#"torcs -r "/home/me/my races/race-{port}.xml" -nofuel -t 1000000"#,
            3002,
        )
        .unwrap();
        let (command, args) = launcher.command_line();
        assert_eq!(command, "torcs");
        assert_eq!(
            args,
            [
                "-r",
                "/home/me/my races/race-3002.xml",
                "-nofuel",
                "-t",
                "1000000"
            ]
        );
        for bad in ["", "   ", "torcs -r 'race.xml"] {
            let err = TorcsLauncher::from_command_line(bad, 3001).unwrap_err();
            assert!(err.to_string().contains("torcs_command"), "{bad:?}: {err}");
        }
    }

    #[test]
    fn a_command_line_launcher_starts_its_command() {
        let mut launcher = TorcsLauncher::from_command_line("sleep '30'", 3001)
            .unwrap()
            .relaunch_every(3);
        assert!(launcher.before_episode().unwrap());
        assert!(launcher.is_running());
        launcher.stop();
    }

    #[test]
    fn a_missing_command_is_a_launch_error_naming_it() {
        let mut launcher = TorcsLauncher::new("/nonexistent/torcs", ["-r"]);
        let err = launcher.before_episode().unwrap_err();
        assert!(err.to_string().contains("/nonexistent/torcs"), "{err}");
    }
}

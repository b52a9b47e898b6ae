//! The `erl-racing` command line: a thin layer over the workspace's libraries.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use scr_sim::server::{Server, ServerOptions};
use scr_sim::track::{Track, import_file};
use scr_sim::world::{SimConfig, Start};

use erl_racing::drive::bot_race;
use erl_racing::laptimes::{self, format_lap_time, markdown_table};
use erl_racing::link::LinkSpec;
use erl_racing::plot::learning_curves;
use erl_racing::run::{self, RunArgs};
use erl_racing::saved_agent::{Pick, run_label};

#[derive(Debug, Parser)]
#[command(
    name = "erl-racing",
    version,
    about = "Train and race autonomous drivers (NEAT, DDPG, ERL) on TORCS/SCR or the embedded simulator"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Train a learner on e-track-2 with the thesis's config, then evaluate it on the four
    /// thesis tracks. Writes a run directory (config, manifest, episodes.csv, checkpoints,
    /// best genome/actor, laptimes.md/.csv, learning-curve.png).
    Train {
        /// The learner: neat (Appendix A), ddpg (Appendix B), erl (Appendix C then B),
        /// erl-iterative (rounds of NEAT → DDPG, the thesis's future work).
        algorithm: Algorithm,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Train all four learners side by side, race the reference bot, and write the
    /// combined lap-time table and learning curves (the thesis's Table 5 and Figure 23).
    Compare {
        #[command(flatten)]
        run: RunArgs,
    },
    /// Drive the agent saved in a run directory: one lap of each thesis track on the
    /// embedded simulator, or one lap on an SCR server (real TORCS) with --link.
    Eval {
        /// The run directory (e.g. runs/erl-seed1).
        #[arg(long)]
        agent: PathBuf,
        /// `embedded`, or `udp://HOST:PORT` of an SCR server (TORCS's first scr_server car
        /// listens on 3001).
        #[arg(long, default_value = "embedded")]
        link: LinkSpec,
        /// The server's track, as the table should name it (with --link udp://…).
        #[arg(long, default_value = "server")]
        track: String,
        /// Also write laptimes.md and laptimes.csv into this directory.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Drive the agent of the last checkpoint, not the run's best (the agent of its
        /// fastest selection lap on the training track, which is the default).
        #[arg(long)]
        last: bool,
    },
    /// Draw the learning curves of one or more run directories on one chart.
    Plot {
        /// Run directories (each holds episodes.csv).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// The PNG to write.
        #[arg(long, default_value = "learning-curves.png")]
        out: PathBuf,
        /// Chart title.
        #[arg(long, default_value = "Learning curves on e-track-2")]
        title: String,
    },
    /// Race the built-in reference bot on the embedded simulator and print its lap times.
    Drive {
        /// Drive the built-in bot (the reference driver; the only driver `drive` has today).
        #[arg(long, required = true)]
        bot: bool,
        /// Built-in track name (e-track-2, e-track-5, alpine-1, forza) or a TORCS track XML
        /// file; repeat for several. Default: every built-in track.
        #[arg(long = "track")]
        tracks: Vec<String>,
        /// Laps per race, from the grid.
        #[arg(long, default_value_t = 2)]
        laps: u32,
    },
    /// Run an SCR-compatible UDP server that any SCR client can race on. Each port
    /// listens only to the client that identified; a silent client loses its race to
    /// the next one (docs/torcs.md).
    Serve {
        /// Local address to listen on (0.0.0.0 or the host's address serves other hosts).
        #[arg(long, default_value = "127.0.0.1")]
        bind: std::net::IpAddr,
        /// End the race of a client silent this long, in s, and wait for the next client
        /// (0: never, as scr_server).
        #[arg(long, default_value_t = 10.0)]
        silence_s: f64,
        /// Built-in track name or TORCS track XML file.
        #[arg(long, default_value = "e-track-2")]
        track: String,
        /// First UDP port; client k gets port + k (scr_server's base port is 3001).
        #[arg(long, default_value_t = scr_proto::DEFAULT_PORT)]
        port: u16,
        /// Number of clients, on consecutive ports.
        #[arg(long, default_value_t = 1)]
        clients: usize,
        /// How long a tick waits for the client's action, in ms, before reusing the last
        /// one (scr_server: 10 ms).
        #[arg(long, default_value_t = 10)]
        timeout_ms: u64,
        /// Pace ticks to the wall clock (default: step as soon as the action arrives).
        #[arg(long)]
        real_time: bool,
        /// Race length in laps (the server sends ***shutdown*** after it); default endless.
        #[arg(long)]
        laps: Option<u32>,
        /// Start at a seeded random position instead of the grid.
        #[arg(long)]
        random_start_seed: Option<u64>,
        /// Print what scr_server prints (waiting, timeouts, laps), and each race's counts
        /// of datagrams dropped from other addresses.
        #[arg(long, short)]
        verbose: bool,
    },
    /// Import a TORCS track XML file into the simulator's track format (JSON on stdout).
    ImportTrack {
        /// Path to `<category>/<name>/<name>.xml` from TORCS's data.
        xml: PathBuf,
    },
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Algorithm {
    Neat,
    Ddpg,
    Erl,
    ErlIterative,
}

fn load_track(name: &str) -> Result<Track> {
    if name.ends_with(".xml") {
        Track::from_torcs_xml(name).with_context(|| format!("cannot import TORCS track {name}"))
    } else {
        Track::builtin(name).with_context(|| {
            format!(
                "unknown track {name:?}; built-in tracks: {}",
                Track::builtin_names().join(", ")
            )
        })
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Train { algorithm, run } => {
            let trained = match algorithm {
                Algorithm::Neat => run::neat(&run),
                Algorithm::Ddpg => run::ddpg(&run),
                Algorithm::Erl => run::erl(&run),
                Algorithm::ErlIterative => run::erl_iterative(&run),
            }?;
            println!("run directory: {}", trained.dir.display());
            print!("{}", markdown_table(&trained.laps));
            Ok(())
        }
        Command::Compare { run } => {
            print!("{}", markdown_table(&run::compare(&run)?));
            Ok(())
        }
        Command::Eval {
            agent,
            link,
            track,
            out,
            last,
        } => {
            let pick = if last { Pick::Last } else { Pick::Best };
            let laps = run::evaluate_run(&agent, pick, &link, &track)?;
            if let Some(out) = out {
                std::fs::create_dir_all(&out)
                    .with_context(|| format!("cannot create {}", out.display()))?;
                laptimes::write(&out, &laps)
                    .with_context(|| format!("cannot write lap times into {}", out.display()))?;
            }
            print!("{}", markdown_table(&laps));
            Ok(())
        }
        Command::Plot { runs, out, title } => {
            let curves = runs
                .iter()
                .map(|dir| run::run_curve(&run_label(dir)?, dir))
                .collect::<Result<Vec<_>>>()?;
            learning_curves(&out, &title, &curves)
                .map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", out.display()))?;
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Command::Drive {
            bot: _,
            tracks,
            laps,
        } => {
            if laps == 0 {
                bail!("--laps must be at least 1");
            }
            let tracks = if tracks.is_empty() {
                Track::builtin_names()
                    .iter()
                    .map(|s| s.to_string())
                    .collect()
            } else {
                tracks
            };
            println!("| track | laps | best | wall contacts | off track (s) | note |");
            println!("| --- | --- | --- | --- | --- | --- |");
            for name in tracks {
                let report = bot_race(&load_track(&name)?, laps);
                let times: Vec<String> = report
                    .lap_times
                    .iter()
                    .map(|&t| format_lap_time(t))
                    .collect();
                let best = report.lap_times.iter().copied().reduce(f64::min);
                println!(
                    "| {} | {} | {} | {} | {:.1} | {} |",
                    report.track,
                    if times.is_empty() {
                        "none".to_owned()
                    } else {
                        times.join(", ")
                    },
                    best.map_or("–".to_owned(), format_lap_time),
                    report.wall_contacts,
                    report.off_track_s,
                    report.stopped.as_deref().unwrap_or(""),
                );
            }
            Ok(())
        }
        Command::Serve {
            bind,
            silence_s,
            track,
            port,
            clients,
            timeout_ms,
            real_time,
            laps,
            random_start_seed,
            verbose,
        } => {
            let track = load_track(&track)?;
            let start = random_start_seed.map_or(Start::Grid, |seed| Start::Random { seed });
            if !(silence_s.is_finite() && silence_s >= 0.0) {
                bail!("--silence-s must be a number of seconds ≥ 0, not {silence_s}");
            }
            let options = ServerOptions {
                address: bind,
                silence_limit: (silence_s > 0.0).then(|| Duration::from_secs_f64(silence_s)),
                clients,
                timeout: Duration::from_millis(timeout_ms),
                real_time,
                sim: SimConfig {
                    start,
                    laps,
                    ..SimConfig::default()
                },
                verbose,
                ..ServerOptions::default()
            };
            let name = track.name().to_owned();
            let server =
                Server::bind(track, port, options).context("cannot start the SCR server")?;
            eprintln!(
                "serving {name} on {bind} ports {:?}; Ctrl-C to stop",
                server.ports()
            );
            let sessions = server.run().context("the SCR server stopped")?;
            for session in &sessions {
                let c = session.counts;
                eprintln!(
                    "port {}: {} races, {} ticks, {} timeouts, {} foreign datagrams dropped, \
                     {} races of silent clients ended",
                    c.port, c.races, c.ticks, c.timeouts, c.foreign, c.abandoned
                );
            }
            Ok(())
        }
        Command::ImportTrack { xml } => {
            let mut data =
                import_file(&xml).with_context(|| format!("cannot import {}", xml.display()))?;
            data.source = format!("TORCS track file {}", xml.display());
            let json = data.to_json();
            let track = Track::from_data(data).context("imported, but the track does not build")?;
            eprintln!(
                "{}: {:.1} m long, {} m wide",
                track.name(),
                track.length(),
                track.width()
            );
            println!("{json}");
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("erl-racing: {e:#}");
            ExitCode::FAILURE
        }
    }
}

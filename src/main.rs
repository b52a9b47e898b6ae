//! The `erl-racing` command line: a thin layer over the workspace's libraries.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use scr_sim::server::{Server, ServerOptions};
use scr_sim::track::{Track, import_file};
use scr_sim::world::{SimConfig, Start};

use erl_racing::atomic::write_atomic;
use erl_racing::drive::bot_race;
use erl_racing::laptimes::{self, LapResult, format_lap_time, markdown_table};
use erl_racing::link::LinkSpec;
use erl_racing::plot::learning_curves;
use erl_racing::run::{self, RunArgs};
use erl_racing::run_dir::files;
use erl_racing::saved_agent::{Pick, run_label};
use erl_racing::train::learner::Algorithm;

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
    ///
    /// With --seeds, a study instead: every learner of --learners on every seed, --jobs
    /// runs at a time, each resumable, then `aggregate.md`/`.csv` in --out (default
    /// runs/study): laps finished out of N seeds, median, best and IQR per track.
    Compare {
        #[command(flatten)]
        run: RunArgs,
        /// Seeds of a study: `1-5`, `1,3,7` or a mix.
        #[arg(long)]
        seeds: Option<erl_racing::study::SeedList>,
        /// The learners of a study.
        #[arg(
            long,
            value_enum,
            value_delimiter = ',',
            default_value = "neat,ddpg,erl"
        )]
        learners: Vec<Algorithm>,
        /// Runs of a study trained at a time (each NEAT run also races in parallel).
        #[arg(long, default_value_t = 2)]
        jobs: usize,
    },
    /// Draw one lap from the grid of a saved agent beside the reference bot's: the track
    /// map with each path coloured by speed, braking and throttle marked, and position
    /// across the road, speed and pedal along the lap (PNG), plus every step as CSV.
    Trace {
        /// The run directory (e.g. docs/results/runs/erl-seed1).
        #[arg(long)]
        agent: PathBuf,
        /// The track to drive: a built-in name, a TORCS track XML file or the JSON
        /// `import-track` writes.
        #[arg(long, default_value = "e-track-2")]
        track: String,
        /// Drive the run's last agent instead of its best (fastest selection lap).
        #[arg(long)]
        last: bool,
        /// The picture (default: <agent>/trace-<track>.png); the CSV goes beside it.
        #[arg(long)]
        out: Option<PathBuf>,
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
        /// Built-in track name (e-track-2, e-track-5, alpine-1, forza), a TORCS track XML
        /// file or the JSON `import-track` writes; repeat for several. Default: every
        /// built-in track.
        #[arg(long = "track")]
        tracks: Vec<String>,
        /// Laps per race, from the grid.
        #[arg(long, default_value_t = 2)]
        laps: u32,
        /// Race on this SCR server (`udp://HOST:PORT`: real TORCS with scr_server, or
        /// `erl-racing serve`) instead of the embedded simulator; name the server's
        /// track with one --track [default: embedded].
        #[arg(long, default_value = "embedded")]
        link: LinkSpec,
    },
    /// Run an SCR-compatible UDP server that any SCR client can race on. Each port
    /// listens only to the client that identified; a silent client loses its race to
    /// the next one (docs/torcs.md).
    Serve {
        /// Local address to listen on (0.0.0.0 or the host's own address serves other
        /// hosts).
        #[arg(long, default_value = "127.0.0.1")]
        bind: std::net::IpAddr,
        /// End the race of a client silent this long, in seconds, and wait for the next
        /// client's identification (0: never, as scr_server).
        #[arg(long, default_value_t = 10.0)]
        silence_s: f64,
        /// Built-in track name, TORCS track XML file or the JSON `import-track` writes.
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
        /// Print what scr_server prints (waiting, timeouts, laps).
        #[arg(long, short)]
        verbose: bool,
    },
    /// Import a TORCS track XML file into the simulator's track format (JSON on stdout,
    /// or into --out).
    ImportTrack {
        /// Path to `<category>/<name>/<name>.xml` from TORCS's data.
        xml: PathBuf,
        /// Write the JSON to this file (only once the import succeeded; a shell's `>`
        /// creates its file even when the import fails).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn load_track(spec: &str) -> Result<Track> {
    Ok(erl_racing::track_source::load(spec)?.as_ref().clone())
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Train { algorithm, run } => train(algorithm, &run),
        Command::Compare {
            run,
            seeds: Some(seeds),
            learners,
            jobs,
        } => {
            let rows = run::study(&run, &seeds.0, &learners, jobs)?;
            print!("{}", erl_racing::study::markdown(&rows));
            Ok(())
        }
        Command::Compare { run, .. } => {
            print!("{}", markdown_table(&run::compare(&run)?));
            Ok(())
        }
        Command::Trace {
            agent,
            track,
            last,
            out,
        } => trace(&agent, &track, last, out),
        Command::Eval {
            agent,
            link,
            track,
            out,
            last,
        } => eval(&agent, &link, &track, out.as_deref(), last),
        Command::Plot { runs, out, title } => plot(&runs, &out, &title),
        Command::Drive {
            bot: _,
            tracks,
            laps,
            link,
        } => drive(tracks, laps, &link),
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
            serve(load_track(&track)?, port, options)
        }
        Command::ImportTrack { xml, out } => import_track(&xml, out.as_deref()),
    }
}

fn train(algorithm: Algorithm, args: &RunArgs) -> Result<()> {
    let trained = run::train_algorithm(algorithm, args)?;
    println!("run directory: {}", trained.dir.display());
    print!("{}", markdown_table(&trained.laps));
    Ok(())
}

fn trace(agent: &Path, track: &str, last: bool, out: Option<PathBuf>) -> Result<()> {
    // The picture is a PNG (plotters picks the encoder by extension): refuse before the
    // laps are driven, not after.
    if let Some(png) = &out
        && !png
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        bail!(
            "--out {}: the picture is a PNG; name it FILE.png (the CSV goes beside it)",
            png.display()
        );
    }
    let pick = if last { Pick::Last } else { Pick::Best };
    let map = load_track(track)?;
    let lap = erl_racing::trace::record_agent_lap(agent, &map, pick)?;
    let bot = erl_racing::trace::record_bot_lap(&map);
    let (png, csv) = match out {
        Some(png) => {
            let csv = png.with_extension("csv");
            (png, csv)
        }
        None => (
            agent.join(files::trace_png(track)),
            agent.join(files::trace_csv(track)),
        ),
    };
    erl_racing::trace::write_csv(&csv, &lap)?;
    erl_racing::trace::draw(&png, &map, &[lap.clone(), bot.clone()])?;
    for t in [&lap, &bot] {
        let time = t.lap_time_s.map_or(t.ended.clone(), format_lap_time);
        println!("{}: {time}", t.driver);
    }
    println!("wrote {} and {}", png.display(), csv.display());
    Ok(())
}

fn eval(agent: &Path, link: &LinkSpec, track: &str, out: Option<&Path>, last: bool) -> Result<()> {
    let pick = if last { Pick::Last } else { Pick::Best };
    let laps = run::evaluate_run(agent, pick, link, track)?;
    if let Some(out) = out {
        std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
        laptimes::write(out, &laps)
            .with_context(|| format!("cannot write lap times into {}", out.display()))?;
    }
    print!("{}", markdown_table(&laps));
    Ok(())
}

fn plot(runs: &[PathBuf], out: &Path, title: &str) -> Result<()> {
    let curves = runs
        .iter()
        .map(|dir| run::run_curve(&run_label(dir)?, dir))
        .collect::<Result<Vec<_>>>()?;
    learning_curves(out, title, &curves)
        .map_err(|e| anyhow::anyhow!("cannot draw {}: {e}", out.display()))?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

/// The bot's races as the lap-time table (its best lap per track); every lap on stderr.
fn drive(names: Vec<String>, laps: u32, link: &LinkSpec) -> Result<()> {
    if laps == 0 {
        bail!("--laps must be at least 1");
    }
    if let LinkSpec::Udp(_) = link
        && names.len() != 1
    {
        bail!("--link {link}: name the server's track with one --track (the bot follows its line)");
    }
    let names = if names.is_empty() {
        Track::builtin_names()
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        names
    };
    // Every track is loaded before the first race, so a wrong name stops it all at once.
    let tracks = names
        .iter()
        .map(|name| load_track(name))
        .collect::<Result<Vec<_>>>()?;
    let mut rows = Vec::new();
    for track in &tracks {
        let report = match link {
            LinkSpec::Embedded => bot_race(track, laps),
            LinkSpec::Udp(host_port) => {
                let udp = scr_env::UdpLink::connect(erl_racing::link::udp_config(host_port)?)?;
                erl_racing::drive::bot_race_on(udp, track, laps)
                    .with_context(|| format!("the bot's race on {link}"))?
            }
        };
        let times: Vec<String> = report
            .lap_times
            .iter()
            .map(|&t| format_lap_time(t))
            .collect();
        eprintln!(
            "{}: laps {}",
            report.track,
            if times.is_empty() {
                "none".to_owned()
            } else {
                times.join(", ")
            }
        );
        rows.push(LapResult {
            agent: format!("Bot (best of {laps})"),
            track: report.track,
            lap_time_s: report.lap_times.iter().copied().reduce(f64::min),
            wall_contacts: report.wall_contacts as u32,
            off_track_s: report.off_track_s,
            dnf_reason: report.stopped,
            driver: None,
        });
    }
    print!("{}", markdown_table(&rows));
    Ok(())
}

fn serve(track: Track, port: u16, options: ServerOptions) -> Result<()> {
    let name = track.name().to_owned();
    let address = options.address;
    let server = Server::bind(track, port, options).context("cannot start the SCR server")?;
    eprintln!(
        "serving {name} on {address} ports {:?}; Ctrl-C to stop",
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

fn import_track(xml: &Path, out: Option<&Path>) -> Result<()> {
    let mut data = import_file(xml).with_context(|| format!("cannot import {}", xml.display()))?;
    data.source = format!("TORCS track file {}", xml.display());
    let json = data.to_json();
    let track = Track::from_data(data).context("imported, but the track does not build")?;
    eprintln!(
        "{}: {:.1} m long, {} m wide",
        track.name(),
        track.length(),
        track.width()
    );
    match out {
        Some(out) => write_atomic(out, format!("{json}\n").as_bytes())
            .with_context(|| format!("cannot write {}", out.display()))?,
        None => println!("{json}"),
    }
    Ok(())
}

/// The error and its causes in one line, each cause once: a cause whose text its
/// context already ends with (`file: No such file` above `No such file`) is left out.
fn one_line(error: &anyhow::Error) -> String {
    let mut line = String::new();
    let mut previous = String::new();
    for cause in error.chain() {
        let text = cause.to_string();
        if previous.ends_with(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
        previous = text;
    }
    line
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("erl-racing: {}", one_line(&e));
            ExitCode::FAILURE
        }
    }
}

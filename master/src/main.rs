//! The `hail` command-line tool: a thin layer over the `hail` library.
//!
//! Exit codes: 0 success, 1 the run failed while stepping (outputs marked
//! incomplete), 2 input error (scenario, `--set`, FMU, system description,
//! not enough memory for the scenario; nothing was run), 130 interrupted
//! by Ctrl-C / SIGTERM (checkpoint written; `hail resume DIR` continues).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, Parser, Subcommand, ValueEnum};
use hail::fmu::FmiVersion;
use hail::scenario::{Override, Scenario};

#[derive(Parser)]
#[command(
    name = "hail",
    version,
    about = "Force history of a hailstone striking a pressure bar: a co-simulation of two FMI units.",
    after_help = "Exit codes: 0 completed; 1 the run failed while stepping (outputs marked incomplete); 2 input error, nothing run (scenario, --set, FMU, system description, or the scenario needs more memory than this machine has available); 130 interrupted by Ctrl-C or SIGTERM at a communication step (DIR/checkpoint/ written, summary.json status \"interrupted\"; continue with `hail resume DIR`)."
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Clone, Copy, ValueEnum)]
enum Fmi {
    #[value(name = "2")]
    V2,
    #[value(name = "3")]
    V3,
}

impl From<Fmi> for FmiVersion {
    fn from(f: Fmi) -> Self {
        match f {
            Fmi::V2 => FmiVersion::V2,
            Fmi::V3 => FmiVersion::V3,
        }
    }
}

/// `--set KEY=VALUE ...`: the scenario overrides of every command that
/// loads a scenario.
#[derive(Args)]
struct SetArgs {
    /// Override a scenario field by dotted path, e.g. --set projectile.velocity_mps=50
    /// (repeatable; in a sweep, study or threshold: of every run).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

impl SetArgs {
    fn overrides(&self) -> Result<Vec<Override>, hail::Error> {
        self.set.iter().map(|s| Override::parse(s)).collect()
    }
}

/// `--fmi 2|3`.
#[derive(Args)]
struct FmiArg {
    /// FMI version of the FMUs built (and loaded).
    #[arg(long, value_enum, default_value = "2")]
    fmi: Fmi,
}

/// `--quiet`.
#[derive(Args)]
struct QuietArg {
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

/// What every batch of runs takes (sweep, study, threshold).
#[derive(Args)]
struct BatchArgs {
    #[command(flatten)]
    set: SetArgs,
    /// Runs at the same time (each gets cores / jobs threads unless run.threads is set).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    #[command(flatten)]
    fmi: FmiArg,
}

impl BatchArgs {
    fn options(&self) -> hail::sweep::BatchOptions {
        hail::sweep::BatchOptions {
            jobs: self.jobs,
            threads: None,
            fmi_version: self.fmi.fmi.into(),
        }
    }
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a scenario: writes DIR/forces.csv, DIR/energy.csv, DIR/summary.json.
    Run {
        /// Scenario file (see models/scenarios/README.md).
        scenario: PathBuf,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        set: SetArgs,
        #[command(flatten)]
        quiet: QuietArg,
        #[command(flatten)]
        fmi: FmiArg,
        /// Write DIR/checkpoint/ every this many seconds of simulated time
        /// (a whole number of coupling steps); `hail resume DIR` continues
        /// from it. Ctrl-C always writes one and exits with 130.
        #[arg(long, value_name = "SECONDS")]
        checkpoint_every: Option<f64>,
        /// Load the FMUs already built in DIR (projectile.fmu, sensor.fmu or
        /// target.fmu, system.ssd; e.g. by `hail fmu build --scenario` or an
        /// earlier run's DIR/fmus) instead of building them; refused when
        /// they were built for another structural configuration.
        #[arg(long, value_name = "DIR")]
        fmus_from: Option<PathBuf>,
    },
    /// Continue an interrupted run from DIR/checkpoint/ (written by Ctrl-C or
    /// --checkpoint-every) to its end time, with the FMUs in DIR/fmus/ (or
    /// those of the run's --fmus-from);
    /// the outputs are bit for bit those of an uninterrupted run.
    Resume {
        /// Run directory (the --out of the interrupted `hail run`).
        dir: PathBuf,
        #[command(flatten)]
        quiet: QuietArg,
    },
    /// FMU packaging.
    Fmu {
        #[command(subcommand)]
        cmd: FmuCmd,
    },
    /// Print the documentation of every scenario field (Markdown).
    ScenarioDoc,
    /// Run every combination of the varied values: DIR/plan.json, DIR/<k>-<key=value,...>/,
    /// DIR/sweep.csv, DIR/<quantity>_vs_<key>.png, DIR/progress.json. Exit 1 if any point is
    /// not completed. A plan can also be run case by case anywhere (--plan-only, --run-case,
    /// --collect; hail-dask): see docs/sweeps.md.
    #[command(group(
        clap::ArgGroup::new("mode")
            .args(["run_case", "collect", "status"])
            .conflicts_with_all(["vary", "out", "set", "jobs", "fmi", "plan_only"])
    ))]
    Sweep {
        /// Base scenario file.
        #[arg(required_unless_present = "mode")]
        scenario: Option<PathBuf>,
        /// A field and its values, e.g. --vary projectile.velocity_mps=40,70,100,150 (repeatable: cartesian product).
        #[arg(
            long = "vary",
            value_name = "KEY=V1,V2,...",
            required_unless_present = "mode"
        )]
        vary: Vec<String>,
        /// Output directory (the plan's folder).
        #[arg(long, required_unless_present = "mode")]
        out: Option<PathBuf>,
        #[command(flatten)]
        batch: BatchArgs,
        /// Write DIR/plan.json (every case: scenario, --set, folder) and build the FMUs into
        /// DIR/fmus/, run nothing.
        #[arg(long)]
        plan_only: bool,
        /// Run case K of the plan in DIR with the code of `hail run` (a completed case is not
        /// run again; an interrupted one resumes). What a cluster task runs.
        #[arg(long, num_args = 2, value_names = ["DIR", "K"])]
        run_case: Option<Vec<String>>,
        /// Write DIR/sweep.csv (or sensitivity.csv) and the plots of the plan in DIR from the
        /// cases that completed; list those missing or failed (exit 1 if any). Runs nothing.
        #[arg(long, value_name = "DIR")]
        collect: Option<PathBuf>,
        /// Print the state of every case of the plan in DIR (completed, failed, interrupted,
        /// running, incomplete, corrupt, not-run).
        #[arg(long, value_name = "DIR")]
        status: Option<PathBuf>,
        /// With --status: print JSON.
        #[arg(long, requires = "status")]
        json: bool,
        // with --run-case
        #[command(flatten)]
        quiet: QuietArg,
    },
    /// Failure threshold: the lowest value of a scenario field (e.g. projectile.velocity_mps)
    /// at which the target is damaged (a target output > 0, default plate.damaged_area_m2),
    /// by bisection between --lo (undamaged) and --hi (damaged) down to --tol. Each round is a
    /// sweep in DIR/round-NN/ (resumable); DIR/threshold.json and DIR/threshold.csv give the
    /// bracket, the impact energies m v^2 / 2 and every run.
    Threshold {
        /// Base scenario file.
        scenario: PathBuf,
        /// The field varied, e.g. projectile.velocity_mps.
        #[arg(long)]
        param: String,
        /// Lower end of the bracket (must give no damage).
        #[arg(long, allow_hyphen_values = true)]
        lo: f64,
        /// Upper end of the bracket (must give damage).
        #[arg(long, allow_hyphen_values = true)]
        hi: f64,
        /// Stop when the bracket is this narrow (the field's unit).
        #[arg(long)]
        tol: f64,
        /// Values run per round (1: bisection; more: multisection, run --jobs at a time).
        #[arg(long, default_value_t = 1)]
        points: usize,
        /// Target output (summary.json target_outputs) whose value > 0 means damaged.
        #[arg(long, default_value = hail::threshold::DEFAULT_CRITERION)]
        criterion: String,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        batch: BatchArgs,
    },
    /// One-at-a-time parametric study (e.g. models/scenarios/parametric-study.toml):
    /// DIR/plan.json, DIR/sensitivity.csv, DIR/tornado.png. Exit 1 if any run is not completed.
    /// Its plan runs like a sweep's (`hail sweep --run-case` / `--collect`, hail-dask).
    Study {
        /// Study file: base scenario, overrides (applied before --set), [[parameter]] key,
        /// low/high (or low_factor/high_factor).
        study: PathBuf,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        batch: BatchArgs,
        /// Write DIR/plan.json and the FMUs, run nothing.
        #[arg(long)]
        plan_only: bool,
    },
    /// Throughput over a whole impact (rigid wall, 0.8 ms) for 1 and 2
    /// threads and three resolutions: a JSON list of entries (spacing_m,
    /// particles, threads, particle_steps_per_s_per_core,
    /// neighbour_visits_per_s_per_core, neighbours_mean,
    /// element_updates_per_s, master_overhead_fraction, peak_memory_bytes).
    Bench {
        /// One small resolution (4.17 mm), 1 and 2 threads: under a minute.
        #[arg(long)]
        quick: bool,
        /// Write the JSON list here (default: print it).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The scenario to run at each point.
        #[arg(long, default_value = "models/scenarios/rigid-wall.toml")]
        scenario: PathBuf,
        /// Particle spacings (m), comma separated, instead of the defaults.
        #[arg(long, value_delimiter = ',')]
        spacings: Vec<f64>,
        /// Thread counts, comma separated (default 1,2).
        #[arg(long, value_delimiter = ',')]
        threads: Vec<usize>,
        /// Keep the run directories here (default: a temporary directory, removed).
        #[arg(long)]
        keep: Option<PathBuf>,
    },
    /// The scenario's hailstone in explicit FE (hexahedra, the same ice model)
    /// on the rigid wall: DIR/forces.csv, DIR/failure.csv, DIR/energy.csv,
    /// DIR/failure_map.csv, DIR/summary.json (first failure: time, r/R, polar angle).
    SolidFe {
        /// Scenario file (its projectile and [ice] sections are used).
        scenario: PathBuf,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        set: SetArgs,
        /// Core divisions of the cube-sphere mesh (even; about 4 n^3 elements).
        #[arg(long, default_value_t = 16)]
        divisions: usize,
        /// End time (s).
        #[arg(long, default_value_t = 5e-5)]
        end_time: f64,
        /// Output interval (s).
        #[arg(long, default_value_t = 1e-6)]
        dt_out: f64,
        /// FB hourglass stiffness coefficient.
        #[arg(long, default_value_t = 0.1)]
        hourglass: f64,
        /// Hourglass stiffness coefficient of failed elements (default: --hourglass's; docs/solid-phase.md section 13).
        #[arg(long, value_name = "K")]
        hourglass_failed: Option<f64>,
        /// Viscous (Flanagan-Belytschko) hourglass coefficient kappa_v of failed elements, added to their stiffness form (default: none; with --hourglass-failed 0 the viscous form alone; docs/solid-phase.md section 14).
        #[arg(long, value_name = "KV")]
        hourglass_failed_viscous: Option<f64>,
        /// Bulk viscosity b1,b2 (Abaqus form; 0,0 = none, the reference's setting).
        #[arg(long, value_name = "B1,B2", default_value = "0.06,1.2")]
        bulk_viscosity: String,
    },
    /// Write DIR/report.md (and with --html DIR/report.html) for a run directory.
    Report {
        /// Run directory (the --out of `hail run`).
        dir: PathBuf,
        /// Also write report.html.
        #[arg(long)]
        html: bool,
    },
}

#[derive(Subcommand)]
enum FmuCmd {
    /// Write DIR/projectile.fmu, DIR/sensor.fmu and DIR/system.ssd.
    Build {
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        fmi: FmiArg,
        /// Take the structural configuration (bar section mesh, ice model) from a scenario.
        #[arg(long)]
        scenario: Option<PathBuf>,
        // needs --scenario
        #[command(flatten)]
        set: SetArgs,
    },
    /// Package a target unit library (a cdylib built on fmi-export, e.g.
    /// example-target) as FILE.fmu, checked against docs/interface.md; use
    /// it with `target.kind = "fmu"`, `target.fmu = FILE.fmu`.
    Pack {
        /// The unit library (e.g. target/release/libexample_target.so).
        lib: PathBuf,
        /// The FMU to write.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        fmi: FmiArg,
        /// The unit's build-time configuration (TOML), stored as resources/config.toml.
        #[arg(long)]
        config: Option<PathBuf>,
    },
}

/// The 50 us band-limited peak force (the project's "peak force"; the raw
/// contact peak is a few-microsecond particle spike), with the gauge's if
/// `gauge`.
fn band_peak(s: &hail::run::Summary, gauge: bool) -> String {
    let (Some(p), Some(t)) = (s.peak_contact_force_50us_N, s.time_of_peak_50us_s) else {
        return "peak force (50 us) n/a: record shorter than 50 us".to_string();
    };
    let mut line = format!("peak force (50 us) {:.3} kN at {:.1} us", p * 1e-3, t * 1e6);
    if let Some(g) = s.peak_gauge_force_50us_N.filter(|_| gauge) {
        line += &format!(", gauge {:.3} kN", g * 1e-3);
    }
    line
}

/// One line per finished point of a sweep or study, with the counts and the ETA.
fn progress(f: &hail::plan::Finished) {
    let o = &f.outcome;
    let head = format!("[{}] {}", f.progress.line(), o.point.name);
    match &o.summary {
        _ if f.skipped => eprintln!("{head}: already completed, not run again"),
        Some(s) if o.status == "completed" => eprintln!(
            "{head}: {} (raw {:.3} kN), impulse {:.3} m v ({:.0} s)",
            band_peak(s, false),
            s.peak_contact_force_N * 1e-3,
            s.impulse_ratio,
            s.wall_time_s
        ),
        _ => eprintln!(
            "{head}: {}: {}",
            o.status.to_uppercase(),
            o.error.as_deref().unwrap_or("?")
        ),
    }
}

/// The cases of a collected plan that are not completed, and the exit code.
fn report_collected(c: &hail::plan::Collected) -> u8 {
    eprintln!(
        "wrote {} and {} plots from {} of {} cases",
        c.table.display(),
        c.plots.len(),
        c.rows.len() - c.missing.len(),
        c.rows.len()
    );
    for (name, state, why) in &c.missing {
        eprintln!("  {}: {name}: {why}", state.text());
    }
    for n in &c.notes {
        eprintln!("note: {n}");
    }
    u8::from(!c.missing.is_empty())
}

/// Exit code of a library error.
fn code(e: &anyhow::Error) -> u8 {
    e.chain()
        .find_map(|c| c.downcast_ref::<hail::Error>())
        .map(|e| e.kind().exit_code() as u8)
        .unwrap_or(1)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match real_main(cli) {
        Ok(c) => ExitCode::from(c),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(code(&e))
        }
    }
}

fn real_main(cli: Cli) -> anyhow::Result<u8> {
    match cli.cmd {
        Cmd::Run {
            scenario,
            out,
            set,
            quiet,
            fmi,
            checkpoint_every,
            fmus_from,
        } => {
            let sc = Scenario::load(&scenario, &set.overrides()?)?;
            let quiet = quiet.quiet;
            let opts = hail::run::RunOptions {
                out: out.clone(),
                progress: !quiet,
                fmi_version: fmi.fmi.into(),
                fmus_from,
            };
            let ctl = hail::checkpoint::RunControl {
                checkpoint_every_s: checkpoint_every,
                watch_interrupt: install_interrupt(),
                resume: None,
            };
            let report = hail::run::run_with(&sc, &opts, &ctl)
                .with_context(|| format!("hail run {}", scenario.display()))?;
            finish_run(&report, &out, quiet)
        }
        Cmd::Resume {
            dir,
            quiet: QuietArg { quiet },
        } => {
            let report = hail::run::resume(&dir, !quiet, install_interrupt())
                .with_context(|| format!("hail resume {}", dir.display()))?;
            finish_run(&report, &dir, quiet)
        }
        Cmd::Fmu {
            cmd:
                FmuCmd::Build {
                    out,
                    fmi,
                    scenario,
                    set,
                },
        } => {
            let sc = match &scenario {
                Some(p) => Some(Scenario::load(p, &set.overrides()?)?),
                None if !set.set.is_empty() => anyhow::bail!(hail::Error::Scenario {
                    origin: "--set".into(),
                    field: set.set[0].clone(),
                    message: "--set needs --scenario".into(),
                }),
                None => None,
            };
            let b = hail::package::build(&out, fmi.fmi.into(), sc.as_ref(), None)?;
            eprintln!(
                "wrote {}, {}, {} (interface: {} nodes, {} facets)",
                b.projectile.display(),
                b.sensor.display(),
                b.ssd.display(),
                b.surface_nodes,
                b.surface_facets
            );
            Ok(0)
        }
        Cmd::Fmu {
            cmd:
                FmuCmd::Pack {
                    lib,
                    out,
                    fmi,
                    config,
                },
        } => {
            let cfg = match &config {
                Some(p) => std::fs::read_to_string(p)
                    .with_context(|| format!("reading --config {}", p.display()))?,
                None => String::new(),
            };
            let (nn, nf, gauge) = hail::package::pack_target(&lib, &out, fmi.fmi.into(), &cfg)?;
            eprintln!(
                "wrote {} (interface: {nn} nodes, {nf} facets{})",
                out.display(),
                if gauge { ", gauge.force_N" } else { "" }
            );
            Ok(0)
        }
        Cmd::Bench {
            quick,
            out,
            scenario,
            spacings,
            threads,
            keep,
        } => {
            let exe = std::env::current_exe().context("locating the hail executable")?;
            let work = keep.clone().unwrap_or_else(|| {
                std::env::temp_dir().join(format!("hail-bench-{}", std::process::id()))
            });
            let mut opt = hail::bench::BenchOptions::new(exe, quick, work.clone());
            opt.scenario = scenario;
            if !spacings.is_empty() {
                opt.spacings = spacings;
            }
            if !threads.is_empty() {
                opt.threads = threads;
            }
            if let Some(bad) = opt.spacings.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                anyhow::bail!(hail::Error::Scenario {
                    origin: "--spacings".into(),
                    field: "projectile.spacing_m".into(),
                    message: format!("{bad}: must be finite and > 0 (m)"),
                });
            }
            if !opt.scenario.is_file() {
                anyhow::bail!(hail::Error::Scenario {
                    origin: "--scenario".into(),
                    field: "scenario".into(),
                    message: format!(
                        "{}: no such file (run from the repository root, or pass --scenario)",
                        opt.scenario.display()
                    ),
                });
            }
            if let Some(bad) = opt.threads.iter().find(|t| **t == 0 || **t > 1024) {
                anyhow::bail!(hail::Error::Scenario {
                    origin: "--threads".into(),
                    field: "run.threads".into(),
                    message: format!("{bad}: must be in 1..=1024"),
                });
            }
            eprintln!(
                "{:>8} {:>9} {:>7} {:>14} {:>14} {:>6} {:>9} {:>9} {:>9} {:>9} {:>14} {:>5}",
                "dx (mm)",
                "particles",
                "threads",
                "p-steps/s/core",
                "visits/s/core",
                "nbrs",
                "master %",
                "peak MiB",
                "wall (s)",
                "CPU (s)",
                "p-steps/CPU-s",
                "load"
            );
            let res = hail::bench::run_bench(&opt, |e| {
                eprintln!(
                    "{:>8.3} {:>9} {:>7} {:>14.3e} {:>14.3e} {:>6.1} {:>9.2} {:>9.0} {:>9.1} {:>9.1} {:>14.3e} {:>5.1}",
                    e.spacing_m * 1e3,
                    e.particles,
                    e.threads,
                    e.particle_steps_per_s_per_core,
                    e.neighbour_visits_per_s_per_core,
                    e.neighbours_mean,
                    100.0 * e.master_overhead_fraction,
                    e.peak_memory_bytes.unwrap_or(0) as f64 / 1048576.0,
                    e.wall_time_s,
                    e.cpu_time_s.unwrap_or(f64::NAN),
                    e.particle_steps_per_cpu_s.unwrap_or(f64::NAN),
                    e.load_average.unwrap_or(f64::NAN)
                )
            });
            if keep.is_none() {
                let _ = std::fs::remove_dir_all(&work);
            }
            let entries = res?;
            let json = serde_json::to_string_pretty(&entries)?;
            match out {
                Some(p) => {
                    std::fs::write(&p, json + "\n")
                        .with_context(|| format!("writing {}", p.display()))?;
                    eprintln!("wrote {}", p.display());
                }
                None => println!("{json}"),
            }
            Ok(0)
        }
        Cmd::ScenarioDoc => {
            print!("{}", hail::scenario::schema_markdown());
            Ok(0)
        }
        Cmd::Sweep {
            scenario,
            vary,
            out,
            batch,
            plan_only,
            run_case,
            collect,
            status,
            json,
            quiet: QuietArg { quiet },
        } => {
            if let Some(rc) = run_case {
                return run_one_case(&rc, quiet);
            }
            if let Some(dir) = status {
                return print_status(&dir, json);
            }
            if let Some(dir) = collect {
                let c = hail::plan::collect(&dir)?;
                return Ok(report_collected(&c));
            }
            let (Some(scenario), Some(out)) = (scenario, out) else {
                anyhow::bail!("hail sweep needs SCENARIO, --vary and --out (or --run-case / --collect / --status DIR)");
            };
            let varies = vary
                .iter()
                .map(|v| hail::sweep::Vary::parse(v))
                .collect::<Result<Vec<_>, _>>()?;
            let opts = batch.options();
            let w = hail::sweep::plan_sweep(
                &scenario,
                &batch.set.overrides()?,
                &varies,
                opts.fmi_version,
                &out,
            )?;
            if plan_only {
                return Ok(report_plan(&w, &out));
            }
            report_plan(&w, &out);
            hail::plan::run_local(
                &out,
                &hail::plan::LocalOptions {
                    jobs: opts.jobs,
                    threads: opts.threads,
                },
                &progress,
            )?;
            let c = hail::plan::collect(&out)?;
            Ok(report_collected(&c))
        }
        Cmd::Threshold {
            scenario,
            param,
            lo,
            hi,
            tol,
            points,
            criterion,
            out,
            batch,
        } => {
            let spec = hail::threshold::ThresholdSpec {
                param,
                lo,
                hi,
                tol,
                points,
                criterion,
            };
            let r = hail::threshold::threshold(
                &scenario,
                &batch.set.overrides()?,
                &spec,
                &out,
                &batch.options(),
                &progress,
            )?;
            println!(
                "threshold of {}: {} +- {} ({} undamaged at {:.4} J, {} damaged at {:.4} J; {} rounds, {} runs); {}",
                r.param,
                r.threshold,
                r.half_width,
                r.undamaged,
                r.energy_undamaged_J,
                r.damaged,
                r.energy_damaged_J,
                r.rounds,
                r.evaluations.len(),
                out.join("threshold.json").display()
            );
            Ok(0)
        }
        Cmd::Study {
            study,
            out,
            batch,
            plan_only,
        } => {
            let st = hail::study::Study::load(&study, &batch.set.overrides()?)?;
            let opts = batch.options();
            let w = hail::study::plan_study(&st, opts.fmi_version, &out)?;
            report_plan(&w, &out);
            if plan_only {
                return Ok(0);
            }
            hail::plan::run_local(
                &out,
                &hail::plan::LocalOptions {
                    jobs: opts.jobs,
                    threads: opts.threads,
                },
                &progress,
            )?;
            let c = hail::plan::collect(&out)?;
            for row in &c.sensitivities {
                let (l, h) = row.peak_change();
                eprintln!(
                    "{:>12}: peak {:+.1} % (low) / {:+.1} % (high)",
                    row.param.label, l, h
                );
            }
            Ok(report_collected(&c))
        }
        Cmd::SolidFe {
            scenario,
            out,
            set,
            divisions,
            end_time,
            dt_out,
            hourglass,
            hourglass_failed,
            hourglass_failed_viscous,
            bulk_viscosity,
        } => {
            let sc = Scenario::load(&scenario, &set.overrides()?)?;
            let bv: Vec<f64> = bulk_viscosity
                .split(',')
                .map(|x| x.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .ok()
                .filter(|v: &Vec<f64>| v.len() == 2)
                .ok_or_else(|| hail::Error::Scenario {
                    origin: "--bulk-viscosity".into(),
                    field: bulk_viscosity.clone(),
                    message: "expected two numbers B1,B2, e.g. 0.06,1.2".into(),
                })?;
            let opt = hail::solid_fe::SolidFeOptions {
                divisions,
                end_time_s: end_time,
                dt_out_s: dt_out,
                hourglass,
                hourglass_failed,
                hourglass_failed_viscous,
                bulk_viscosity: (bv[0], bv[1]),
            };
            let s = hail::solid_fe::run_solid_fe(&sc, &opt, &out)
                .with_context(|| format!("hail solid-fe {}", scenario.display()))?;
            let ff = s
                .first_failure
                .as_ref()
                .map(|f| {
                    format!(
                        "first failure at {:.2} us ({} elements, r/R {:.2}, polar {:.0} deg)",
                        f.time_s * 1e6,
                        f.elements,
                        f.r_over_radius[0],
                        f.polar_deg[0]
                    )
                })
                .unwrap_or_else(|| "no failure".into());
            eprintln!(
                "{}: t = {:.1} us{}; {} elements, {} steps, {:.1} s; peak force (10 us) {}; impulse {:.4} m v; failed {:.3}; {ff}",
                s.status,
                s.time_reached_s * 1e6,
                s.ended_early.as_ref().map(|e| format!(" ({e})")).unwrap_or_default(),
                s.elements,
                s.steps,
                s.wall_time_s,
                s.peak_force_10us_N
                    .zip(s.time_of_peak_10us_s)
                    .map(|(p, t)| format!("{:.3} kN at {:.1} us", p * 1e-3, t * 1e6))
                    .unwrap_or_else(|| "n/a".into()),
                s.impulse_ratio,
                s.failed_volume_fraction
            );
            eprintln!("outputs in {}", out.display());
            Ok(0)
        }
        Cmd::Report { dir, html } => {
            let r = hail::report::write_report(&dir, html)?;
            eprintln!(
                "wrote {}{}{}",
                r.markdown.display(),
                r.html
                    .as_ref()
                    .map(|h| format!(", {}", h.display()))
                    .unwrap_or_default(),
                if r.incomplete {
                    " (run INCOMPLETE)"
                } else {
                    ""
                }
            );
            Ok(0)
        }
    }
}

/// Say what a plan holds.
fn report_plan(w: &hail::plan::Written, out: &std::path::Path) -> u8 {
    let sets = w
        .plan
        .cases
        .iter()
        .map(|c| c.fmus.as_str())
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    eprintln!(
        "plan: {} cases in {} ({sets} FMU set{}{}){}",
        w.plan.cases.len(),
        out.join(hail::plan::PLAN_FILE).display(),
        if sets == 1 { "" } else { "s" },
        if w.built.is_empty() {
            ", already built".to_string()
        } else {
            format!(", {} built", w.built.len())
        },
        if w.completed > 0 {
            format!(
                "; {} cases already completed (not run again; delete the folder to rerun them)",
                w.completed
            )
        } else {
            String::new()
        }
    );
    0
}

/// `hail sweep --run-case DIR K`.
fn run_one_case(rc: &[String], quiet: bool) -> anyhow::Result<u8> {
    let dir = PathBuf::from(&rc[0]);
    let k: usize = rc[1].parse().map_err(|_| {
        anyhow::anyhow!(hail::Error::Scenario {
            origin: "--run-case".into(),
            field: "K".into(),
            message: format!("\"{}\" is not a case number (0, 1, ...)", rc[1]),
        })
    })?;
    let plan = hail::plan::Plan::read(&dir)?;
    let case = plan.case(&dir, k)?.clone();
    let out = dir.join(&case.dir);
    match hail::plan::run_case(&dir, &plan, k, !quiet, install_interrupt()).with_context(|| {
        format!(
            "hail sweep --run-case {} {k} ({})",
            dir.display(),
            case.name
        )
    })? {
        hail::plan::CaseRun::AlreadyCompleted => {
            eprintln!(
                "case {k} ({}) already completed: not run again (delete {} to rerun it)",
                case.name,
                out.display()
            );
            Ok(0)
        }
        hail::plan::CaseRun::Ran { report, resumed } => {
            if resumed {
                eprintln!(
                    "case {k} ({}) resumed from the checkpoint of its interrupted run",
                    case.name
                );
            }
            finish_run(&report, &out, quiet)
        }
    }
}

/// `hail sweep --status DIR [--json]`.
fn print_status(dir: &std::path::Path, json: bool) -> anyhow::Result<u8> {
    let plan = hail::plan::Plan::read(dir)?;
    let states: Vec<_> = plan
        .cases
        .iter()
        .map(|c| (c, hail::plan::case_state_now(dir, c)))
        .collect();
    if json {
        let cases: Vec<serde_json::Value> = states
            .iter()
            .map(|(c, s)| {
                serde_json::json!({
                    "index": c.index, "name": c.name, "dir": c.dir,
                    "state": s.state.text(), "detail": s.detail,
                })
            })
            .collect();
        println!(
            "{}",
            serde_json::json!({ "total": plan.cases.len(), "cases": cases })
        );
    } else {
        for (c, s) in &states {
            println!(
                "{:>4} {:<12} {}{}",
                c.index,
                s.state.text(),
                c.name,
                s.detail
                    .as_ref()
                    .map(|d| format!(": {d}"))
                    .unwrap_or_default()
            );
        }
    }
    Ok(0)
}

/// Ctrl-C / SIGTERM stop the run cleanly (src/interrupt.rs); `false` if
/// the handler could not be installed.
fn install_interrupt() -> bool {
    match hail::interrupt::install() {
        Ok(()) => true,
        Err(e) => {
            eprintln!("warning: no Ctrl-C handler ({e}): Ctrl-C will not write a checkpoint");
            false
        }
    }
}

/// Report a finished `hail run` / `hail resume` and pick the exit code.
fn finish_run(
    report: &hail::run::RunReport,
    out: &std::path::Path,
    quiet: bool,
) -> anyhow::Result<u8> {
    let s = &report.summary;
    if let Some(e) = &report.failure {
        eprintln!("error: run failed: {e}");
        eprintln!("partial outputs in {} (marked incomplete)", out.display());
    } else if report.interrupted {
        eprintln!(
            "interrupted at t = {:.4e} s after {} steps: partial outputs in {} (marked incomplete); continue with `hail resume {}` (exit code {})",
            s.time_reached_s,
            s.steps,
            out.display(),
            out.display(),
            hail::interrupt::EXIT_CODE
        );
    } else if !quiet {
        let band = band_peak(s, s.target != "rigid-wall");
        eprintln!(
            "completed: {band}; raw contact peak {:.3} kN at {:.1} us; impulse {:.4} N s ({:.3} m v); energy error {:.2e}; {} steps in {:.1} s",
            s.peak_contact_force_N * 1e-3,
            s.time_of_peak_s * 1e6,
            s.impulse_contact_Ns,
            s.impulse_ratio,
            s.energy_balance_error,
            s.steps,
            s.wall_time_s
        );
        eprintln!("outputs in {}", out.display());
    }
    Ok(hail::run::exit_code(report) as u8)
}

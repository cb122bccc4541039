//! The `gaitdecomp` command line: a thin shell over the library.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use gaitdecomp::analysis::groups::Side;
use gaitdecomp::analysis::integration::Integration;
use gaitdecomp::analysis::{ContactModel, SwitchRule};
use gaitdecomp::commands::analyze::{self, AnalyzeArgs};
use gaitdecomp::commands::bench::{self, BenchArgs};
use gaitdecomp::commands::evaluate::{self, EvaluateArgs};
use gaitdecomp::commands::iaa::{self, IaaArgs};
use gaitdecomp::commands::static_optimization::{self, StaticOptimizationArgs};
use gaitdecomp::pipeline::{IaaOptions, Interval, PositionsOptions, Progress};
use gaitdecomp::report::html;
use gaitdecomp::report::json::{self, Layout};
use gaitdecomp::trial::angle_units::AngleUnit;

#[derive(Parser)]
#[command(
    name = "gaitdecomp",
    version,
    about = "Induced acceleration and induced position analysis of gait on OpenSim models"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Write the JSON document indented, one value per line (the default when stdout is a terminal)
    #[arg(long, global = true, conflicts_with = "compact")]
    pretty: bool,
    /// Write the JSON document on one line, without whitespace (the default when stdout is a file or a pipe)
    #[arg(long, global = true)]
    compact: bool,
}

/// A command's JSON document: typed (the analyses' documents, written straight from the
/// results; boxed, they are large and there is one per process) or a `Value` (the small ones).
enum Document {
    Value(serde_json::Value),
    Iaa(Box<iaa::IaaOutput>),
    Evaluate(Box<evaluate::EvaluateOutput>),
    Analyze(Box<gaitdecomp::report::induced_positions::AnalyzeDocument>),
    StaticOptimization(Box<static_optimization::StaticOptimizationRun>),
}

/// Writes a command's document to stdout (buffered, locked once). An analysis' document is
/// ~100 kB a frame: written pretty to a file, most of its bytes and time are indentation.
fn write_document(doc: &Document, layout: Layout) -> Result<(), String> {
    let out = std::io::stdout().lock();
    let written = match doc {
        Document::Value(v) => json::write_document(v, out, layout),
        Document::Iaa(o) => {
            let d = o.document().map_err(|e| format!("error: {e}"))?;
            json::write_document(&d, out, layout)
        }
        Document::Evaluate(e) => json::write_document(e, out, layout),
        Document::Analyze(a) => json::write_document(a, out, layout),
        Document::StaticOptimization(r) => json::write_document(&r.document(), out, layout),
    };
    // A full disk or a closed file: the document is incomplete, so say so; a reader that
    // stopped reading (`| head`) has what it wanted, as before: exit status 1, no message.
    written.map_err(|e| match e.kind() {
        std::io::ErrorKind::BrokenPipe => String::new(),
        _ => format!("error: writing the document to stdout: {e}"),
    })
}

/// A bar of the frames solved, on stderr while an analysis runs, when stderr is a terminal; when
/// it is not (a file, a pipe, the tests), nothing is drawn and nothing counted.
struct FramesBar {
    progress: Progress,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl FramesBar {
    fn start() -> FramesBar {
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        if !std::io::stderr().is_terminal() {
            return FramesBar {
                progress: Progress::default(),
                stop,
                thread: None,
            };
        }
        let progress = Progress::counting();
        let (p, s) = (progress.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            use std::sync::atomic::Ordering;
            // drawn once frames are being solved (not while the files are read)
            let mut bar: Option<indicatif::ProgressBar> = None;
            while !s.load(Ordering::Relaxed) {
                let (done, total) = p.get();
                if total > 0 {
                    let b = bar.get_or_insert_with(|| {
                        let b = indicatif::ProgressBar::new(total as u64);
                        if let Ok(style) = indicatif::ProgressStyle::with_template(
                            "{bar:40} {pos}/{len} frames, {elapsed}",
                        ) {
                            b.set_style(style);
                        }
                        b
                    });
                    b.set_length(total as u64);
                    b.set_position(done as u64);
                }
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            if let Some(b) = bar {
                b.finish_and_clear();
            }
        });
        FramesBar {
            progress,
            stop,
            thread: Some(thread),
        }
    }

    /// Where the analysis counts its frames.
    fn progress(&self) -> Progress {
        self.progress.clone()
    }
}

/// The bar is cleared before anything else is written to stderr.
impl Drop for FramesBar {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Angles {
    Deg,
    Rad,
}

/// The inputs of an induced acceleration analysis.
#[derive(Args)]
struct IaaFlags {
    /// OpenSim model (.osim)
    #[arg(long)]
    model: PathBuf,
    /// CMC/RRA actuator file (ForceSet .xml) added to the model (reserves, residuals)
    #[arg(long)]
    actuators: Option<PathBuf>,
    /// Generalized coordinates (.sto/.mot)
    #[arg(long)]
    kinematics: PathBuf,
    /// Generalized speeds (.sto), same time grid (omit with --accelerations to derive both from q)
    #[arg(long)]
    speeds: Option<PathBuf>,
    /// Generalized accelerations (.sto), same time grid
    #[arg(long)]
    accelerations: Option<PathBuf>,
    /// When speeds and accelerations are derived from q: low-pass cutoff (Hz) of the zero-lag Butterworth filter on q
    #[arg(long, default_value_t = default_filter_hz())]
    filter_hz: f64,
    /// When speeds and accelerations are derived from q: do not filter q
    #[arg(long)]
    no_filter: bool,
    /// Actuator forces by name (N; N·m for torque/coordinate actuators), e.g. CMC Actuation_force.sto; or `static-optimization` to compute them (OpenSim's Static Optimization at the analysed frames; a file of that name: ./static-optimization)
    #[arg(long)]
    forces: Option<PathBuf>,
    /// With --forces static-optimization: include each muscle's elastic passive fiber force (rigid tendon) as a known force, beyond OpenSim (see `static-optimization --passive-fiber-force`)
    #[arg(long)]
    passive_fiber_force: bool,
    /// ExternalLoads .xml (its datafile beside it)
    #[arg(long)]
    external_loads: PathBuf,
    /// Contact model replacing the measured ground reaction
    #[arg(long, value_enum, default_value_t = Contact::of(IaaOptions::default().contact))]
    contact: Contact,
    /// Bodies that can contact the ground (default: the bodies the external loads act on)
    #[arg(long, value_delimiter = ',')]
    contact_bodies: Vec<String>,
    /// A foot is constrained while its measured force exceeds this (N)
    #[arg(long, default_value_t = IaaOptions::default().force_threshold)]
    force_threshold: f64,
    /// Which measured force the threshold applies to
    #[arg(long, value_enum, default_value_t = Rule::of(IaaOptions::default().rule))]
    switching_rule: Rule,
    /// First time (s) of the rows analysed
    #[arg(long)]
    from: Option<f64>,
    /// Last time (s) of the rows analysed
    #[arg(long)]
    to: Option<f64>,
    /// Comma-separated times (s): analyse the rows nearest them
    #[arg(long, value_delimiter = ',')]
    times: Vec<f64>,
    /// Decompose by net joint moment (inverse dynamics with the measured loads) instead of by actuator
    #[arg(long)]
    joint_moments: bool,
    /// Unit of the rotational columns, overriding the files' inDegrees header (checked against the data)
    #[arg(long, value_enum)]
    angles: Option<Angles>,
}

impl IaaFlags {
    fn into_args(self) -> IaaArgs {
        let estimate_forces =
            self.forces.as_deref() == Some(std::path::Path::new("static-optimization"));
        IaaArgs {
            model: self.model,
            actuators: self.actuators,
            kinematics: self.kinematics,
            speeds: self.speeds,
            accelerations: self.accelerations,
            forces: self
                .forces
                .filter(|p| p.as_path() != std::path::Path::new("static-optimization")),
            external_loads: self.external_loads,
            options: IaaOptions {
                filter_hz: (!self.no_filter).then_some(self.filter_hz),
                estimate_forces,
                passive_fiber_force: self.passive_fiber_force,
                contact: match self.contact {
                    Contact::Rolling => ContactModel::Rolling,
                    Contact::Weld => ContactModel::Weld,
                    Contact::Point => ContactModel::Point,
                    Contact::None => ContactModel::None,
                },
                contact_bodies: self.contact_bodies,
                force_threshold: self.force_threshold,
                rule: match self.switching_rule {
                    Rule::Norm => SwitchRule::ForceNorm,
                    Rule::Vertical => SwitchRule::VerticalForce,
                },
                from: self.from,
                to: self.to,
                times: self.times,
                joint_moments: self.joint_moments,
                angles: angle_unit(self.angles),
                progress: Progress::default(),
            },
        }
    }
}

/// The cutoff `--filter-hz` defaults to (the options' default; `--no-filter` turns it off).
fn default_filter_hz() -> f64 {
    gaitdecomp::pipeline::options::DEFAULT_FILTER_HZ
}

#[derive(Clone, Copy, ValueEnum)]
enum SideArg {
    R,
    L,
}

#[derive(Clone, Copy, ValueEnum)]
enum IntegrationArg {
    /// cumulative trapezoid (as the OpenSim-based references)
    Trapezoid,
    /// natural cubic spline, integrated exactly
    Cubic,
}

impl IntegrationArg {
    /// The flag's value of a rule (for the default, which the options own).
    fn of(i: Integration) -> Self {
        match i {
            Integration::Trapezoid => IntegrationArg::Trapezoid,
            Integration::CubicSpline => IntegrationArg::Cubic,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Contact {
    Rolling,
    Weld,
    Point,
    None,
}

impl Contact {
    fn of(m: ContactModel) -> Self {
        match m {
            ContactModel::Rolling => Contact::Rolling,
            ContactModel::Weld => Contact::Weld,
            ContactModel::Point => Contact::Point,
            ContactModel::None => Contact::None,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum Rule {
    /// |F| (OpenSim)
    Norm,
    /// F_y
    Vertical,
}

impl Rule {
    fn of(r: SwitchRule) -> Self {
        match r {
            SwitchRule::ForceNorm => Rule::Norm,
            SwitchRule::VerticalForce => Rule::Vertical,
        }
    }
}

fn angle_unit(a: Option<Angles>) -> Option<AngleUnit> {
    a.map(|a| match a {
        Angles::Deg => AngleUnit::Degrees,
        Angles::Rad => AngleUnit::Radians,
    })
}

/// The HTTP service's configuration.
#[derive(Args)]
struct ServeFlags {
    /// Address to listen on (port 0: any free port)
    #[arg(long, env = "GAITDECOMP_LISTEN", default_value = "127.0.0.1:8080")]
    listen: std::net::SocketAddr,
    /// Analysis worker threads (default: one per core)
    #[arg(long, env = "GAITDECOMP_WORKERS")]
    workers: Option<usize>,
    /// Analyses that may wait for a worker; beyond: 503 with Retry-After
    #[arg(long, env = "GAITDECOMP_QUEUE", default_value_t = 64)]
    queue: usize,
    /// Largest request body in bytes (413 above)
    #[arg(long, env = "GAITDECOMP_BODY_LIMIT", default_value_t = 64 * 1024 * 1024)]
    body_limit: usize,
    /// Largest number of kinematics frames per request
    #[arg(long, env = "GAITDECOMP_MAX_FRAMES", default_value_t = 20_000)]
    max_frames: usize,
    /// Largest number of series (coordinates, actuators, load components) per table
    #[arg(long, env = "GAITDECOMP_MAX_COORDINATES", default_value_t = 400)]
    max_coordinates: usize,
    /// Largest inline model (.osim + actuator file) in bytes
    #[arg(long, env = "GAITDECOMP_MAX_MODEL_BYTES", default_value_t = 8 * 1024 * 1024)]
    max_model_bytes: usize,
    /// Per-request deadline of an analysis (ms; 504 after it)
    #[arg(long, env = "GAITDECOMP_DEADLINE_MS", default_value_t = 60_000)]
    deadline_ms: u64,
    /// Folder of extra read-only models (<id>.osim, optional <id>.actuators.xml)
    #[arg(long, env = "GAITDECOMP_MODELS_DIR")]
    models_dir: Option<PathBuf>,
    /// File of accepted bearer API keys, one per line (no file: no authentication)
    #[arg(long, env = "GAITDECOMP_API_KEYS_FILE")]
    api_keys_file: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Model primitives (poses, mass matrix, gravity/velocity forces, inverse dynamics, muscle
    /// lengths and moment arms) at kinematics rows, as JSON on stdout.
    Evaluate {
        /// OpenSim model (.osim)
        #[arg(long)]
        model: PathBuf,
        /// Generalized coordinates (.sto/.mot)
        #[arg(long)]
        kinematics: PathBuf,
        /// Generalized speeds (.sto), same time grid
        #[arg(long)]
        speeds: Option<PathBuf>,
        /// Generalized accelerations (.sto), same time grid
        #[arg(long)]
        accelerations: Option<PathBuf>,
        /// CMC/RRA actuator file (ForceSet .xml) added to the model
        #[arg(long)]
        actuators: Option<PathBuf>,
        /// Comma-separated times (s): evaluate the rows nearest them (default: every row)
        #[arg(long, value_delimiter = ',')]
        times: Vec<f64>,
        /// Unit of the rotational columns, overriding the files' inDegrees header (checked against the data)
        #[arg(long, value_enum)]
        angles: Option<Angles>,
    },
    /// Induced accelerations per frame and contributor, as JSON on stdout.
    Iaa {
        #[command(flatten)]
        iaa: IaaFlags,
        /// Worker threads for the frame loop
        #[arg(long, default_value_t = 1)]
        threads: usize,
    },
    /// Induced positions over an interval (the 2004 paper's analysis), as JSON on stdout and a
    /// short summary on stderr.
    Analyze {
        #[command(flatten)]
        iaa: IaaFlags,
        /// Swing side for the groups, events and summary (inferred when one foot is off the ground at t0)
        #[arg(long, value_enum)]
        side: Option<SideArg>,
        /// Interval from gait events: start,end (toe-off,peak-knee-flexion or toe-off,heel-strike)
        #[arg(long, value_delimiter = ',')]
        events: Vec<String>,
        /// Use every N-th kinematics row of the interval (the last always included)
        #[arg(long, default_value_t = PositionsOptions::default().stride)]
        stride: usize,
        /// Double-integration rule
        #[arg(long, value_enum, default_value_t = IntegrationArg::of(PositionsOptions::default().integration))]
        integration: IntegrationArg,
        /// Group definitions (JSON: {"anatomical": {group: [base muscle names]}, "custom": {group: [contributors]}})
        #[arg(long)]
        groups: Option<PathBuf>,
        /// Vertical-force threshold for gait events (N)
        #[arg(long, default_value_t = PositionsOptions::default().event_threshold)]
        event_threshold: f64,
        /// Heel strike needs the vertical force to exceed threshold + hysteresis (N)
        #[arg(long, default_value_t = PositionsOptions::default().event_hysteresis)]
        event_hysteresis: f64,
        /// Also report induced velocities
        #[arg(long)]
        velocities: bool,
        /// Leave out the per-frame time series (report the values at t1 only)
        #[arg(long)]
        no_time_series: bool,
        /// Worker threads for the frame loop
        #[arg(long, default_value_t = PositionsOptions::default().threads)]
        threads: usize,
        /// Reconstruction residual at t1 above which a coordinate is flagged (deg; m/100 for translations)
        #[arg(long, default_value_t = PositionsOptions::default().residual_threshold)]
        residual_threshold: f64,
        /// Also write the HTML gait report (one self-contained file: the five figures, the
        /// reconstruction check, the result embedded) to this path; the JSON still goes to stdout
        #[arg(long)]
        report: Option<PathBuf>,
    },
    /// Static optimization as OpenSim 4.6's (muscle activations and forces from the motion and
    /// the ground reaction, per frame), as JSON on stdout.
    StaticOptimization {
        /// OpenSim model (.osim); its muscles must be Thelen2003Muscle, Millard2012EquilibriumMuscle or DeGrooteFregly2016Muscle
        #[arg(long)]
        model: PathBuf,
        /// CMC/RRA actuator file (ForceSet .xml) added to the model (reserves, residuals)
        #[arg(long)]
        actuators: Option<PathBuf>,
        /// Generalized coordinates (.sto/.mot)
        #[arg(long)]
        kinematics: PathBuf,
        /// Generalized speeds (.sto), same time grid; alone, the accelerations are the derivative of their quintic interpolating spline, as OpenSim's StaticOptimization computes them
        #[arg(long)]
        speeds: Option<PathBuf>,
        /// Generalized accelerations (.sto), same time grid, used as given (OpenSim's StaticOptimization differentiates the speeds instead)
        #[arg(long)]
        accelerations: Option<PathBuf>,
        /// When speeds and accelerations are derived from q: low-pass cutoff (Hz) of the zero-lag Butterworth filter on q
        #[arg(long, default_value_t = default_filter_hz())]
        filter_hz: f64,
        /// When speeds and accelerations are derived from q: do not filter q
        #[arg(long)]
        no_filter: bool,
        /// ExternalLoads .xml (its datafile beside it)
        #[arg(long)]
        external_loads: PathBuf,
        /// First time (s) of the rows solved
        #[arg(long)]
        from: Option<f64>,
        /// Last time (s) of the rows solved
        #[arg(long)]
        to: Option<f64>,
        /// Comma-separated times (s): solve the rows nearest them
        #[arg(long, value_delimiter = ',')]
        times: Vec<f64>,
        /// Unit of the rotational columns, overriding the files' inDegrees header (checked against the data)
        #[arg(long, value_enum)]
        angles: Option<Angles>,
        /// Also write <trial>_StaticOptimization_activation.sto and _force.sto into this folder
        #[arg(long)]
        sto: Option<PathBuf>,
        /// Objective exponent p: minimise the sum of |activation|^p (OpenSim's activation_exponent). 2, OpenSim's default, is the exact QP; other values in (1, 10] are solved with power cones and their KKT conditions verified per frame
        #[arg(long, default_value_t = 2.0)]
        activation_exponent: f64,
        /// Beyond OpenSim: include each muscle's elastic passive fiber force (rigid tendon: known from the path) as a known force on the right-hand side; each muscle's force is then activation·Fmax + its passive force, reported separately per frame (passive_force)
        #[arg(long)]
        passive_fiber_force: bool,
    },
    /// Write the built-in model's swing fixture trial (OpenSim files + JSON) into a folder.
    MakeFixture {
        /// Folder to write the trial's files into (created if needed); the repository's own
        /// fixture is fixtures/trials/default_swing
        #[arg(long)]
        out: PathBuf,
        /// Overwrite files that already exist in --out (without it, existing files are refused)
        #[arg(long)]
        force: bool,
    },
    /// Time the induced acceleration analysis per frame (model and files read once).
    BenchIaa {
        #[command(flatten)]
        iaa: IaaFlags,
        /// Worker threads for the frame loop
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Measuring time per repetition (s)
        #[arg(long, default_value_t = 1.0)]
        seconds: f64,
        /// Repetitions of the measurement (the median, min and max time per frame are reported)
        #[arg(long, default_value_t = 5)]
        repetitions: usize,
    },
    /// Run the HTTP service (see openapi/openapi.yaml); every flag also reads an environment variable.
    Serve(ServeFlags),
    /// Time the numeric core per frame on a model and trial (one core).
    Bench {
        /// OpenSim model (.osim)
        #[arg(long)]
        model: PathBuf,
        /// Generalized coordinates (.sto/.mot); every row is a frame of the benchmark
        #[arg(long)]
        kinematics: PathBuf,
        /// Generalized speeds (.sto), same time grid
        #[arg(long)]
        speeds: Option<PathBuf>,
        /// Measuring time per repetition (s)
        #[arg(long, default_value_t = 1.0)]
        seconds: f64,
        /// Repetitions of the measurement (the median, min and max time per frame are reported)
        #[arg(long, default_value_t = 5)]
        repetitions: usize,
    },
}

/// `gaitdecomp make-fixture`: the swing fixture's files into `out`; files that exist there are
/// refused (all named, nothing written) unless `force`.
fn make_fixture(
    out: &std::path::Path,
    force: bool,
) -> Result<(serde_json::Value, Vec<String>), gaitdecomp::Error> {
    use gaitdecomp::fixture::{generate, trial_files, SwingSettings, DEFAULT_MODEL};
    let fail = |m: String| gaitdecomp::Error::from(gaitdecomp::InputError::new("fixture", m));
    let at = |m: String| {
        gaitdecomp::Error::from(
            gaitdecomp::InputError::new("fixture", m).at_field(gaitdecomp::error::Field::Output),
        )
    };
    let trial = generate(DEFAULT_MODEL, &SwingSettings::default()).map_err(fail)?;
    let files = trial_files(&trial);
    let existing: Vec<String> = files
        .iter()
        .map(|(name, _)| out.join(name))
        .filter(|p| p.exists())
        .map(|p| p.display().to_string())
        .collect();
    if !force && !existing.is_empty() {
        return Err(at(format!(
            "{} of the fixture's files already exist and would be overwritten: {}; pass --force \
             to replace them (regenerating the repository's own fixture: make-fixture --out \
             fixtures/trials/default_swing --force), or choose another --out",
            existing.len(),
            existing.join(", ")
        )));
    }
    std::fs::create_dir_all(out)
        .map_err(|e| fail(format!("cannot create {}: {e}", out.display())))?;
    let mut written = Vec::new();
    for (name, text) in files {
        let path = out.join(&name);
        std::fs::write(&path, text)
            .map_err(|e| fail(format!("cannot write {}: {e}", path.display())))?;
        written.push(path.display().to_string());
    }
    Ok((
        serde_json::json!({"written": written, "frames": trial.time.len(), "largest_reserve_Nm": trial.largest_reserve, "largest_equation_residual": trial.largest_equation_residual}),
        vec![],
    ))
}

/// Writes the HTML report of an analysis document.
fn write_report(
    path: &std::path::Path,
    doc: &serde_json::Value,
    model: &gaitdecomp::model::Model,
    model_file: String,
    trial_file: String,
) -> Result<(), gaitdecomp::Error> {
    let ctx = html::Context::for_model(model, model_file, trial_file);
    let text = html::render(doc, &ctx).map_err(|e| {
        gaitdecomp::Error::from(gaitdecomp::InputError::new("report-failed", e.to_string()))
    })?;
    std::fs::write(path, text).map_err(|e| {
        gaitdecomp::Error::from(
            gaitdecomp::InputError::new("file-unwritable", format!("cannot write the report: {e}"))
                .at(path.display().to_string()),
        )
    })
}

fn serve(f: ServeFlags) -> ExitCode {
    let config = gaitdecomp::service::Config {
        listen: f.listen,
        workers: f
            .workers
            .unwrap_or_else(gaitdecomp::service::config::default_workers),
        queue: f.queue,
        body_limit: f.body_limit,
        max_frames: f.max_frames,
        max_coordinates: f.max_coordinates,
        max_model_bytes: f.max_model_bytes,
        deadline: std::time::Duration::from_millis(f.deadline_ms),
        models_dir: f.models_dir,
        api_keys_file: f.api_keys_file,
        enable_test_hooks: false,
    };
    match gaitdecomp::service::run_blocking(config) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let layout = if cli.pretty {
        Layout::Pretty
    } else if cli.compact || !std::io::stdout().is_terminal() {
        Layout::Compact
    } else {
        Layout::Pretty
    };
    let result: Result<(Document, Vec<String>), gaitdecomp::Error> = match cli.command {
        Command::Serve(flags) => return serve(flags),
        Command::Evaluate {
            model,
            kinematics,
            speeds,
            accelerations,
            actuators,
            times,
            angles,
        } => evaluate::run(&EvaluateArgs {
            model,
            kinematics,
            speeds,
            accelerations,
            actuators,
            times,
            angles: angle_unit(angles),
        })
        .map(|(d, w)| (Document::Evaluate(Box::new(d)), w)),
        Command::Iaa { iaa, threads } => {
            let bar = FramesBar::start();
            let mut args = iaa.into_args();
            args.options.progress = bar.progress();
            let out = iaa::run(&args, threads);
            drop(bar);
            out.map(|(o, w)| (Document::Iaa(Box::new(o)), w))
        }
        Command::Analyze {
            iaa,
            side,
            events,
            stride,
            integration,
            groups,
            event_threshold,
            event_hysteresis,
            velocities,
            no_time_series,
            threads,
            residual_threshold,
            report,
        } => {
            let interval = if !events.is_empty() {
                Interval::events(&events.iter().map(String::as_str).collect::<Vec<_>>())
                    .map_err(gaitdecomp::Error::from)
            } else if !iaa.times.is_empty() {
                Ok(Interval::Times(iaa.times.clone()))
            } else {
                Ok(Interval::Explicit {
                    from: iaa.from,
                    to: iaa.to,
                })
            };
            // What the report's header names: the files' names as given.
            let file_name = |p: &std::path::Path| {
                p.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| p.display().to_string())
            };
            let (model_file, trial_file) = (file_name(&iaa.model), file_name(&iaa.kinematics));
            interval.and_then(|interval| {
                let args = AnalyzeArgs {
                    iaa: iaa.into_args(),
                    groups,
                    options: PositionsOptions {
                        interval,
                        side: side.map(|s| match s {
                            SideArg::R => Side::Right,
                            SideArg::L => Side::Left,
                        }),
                        stride,
                        integration: match integration {
                            IntegrationArg::Trapezoid => Integration::Trapezoid,
                            IntegrationArg::Cubic => Integration::CubicSpline,
                        },
                        event_threshold,
                        event_hysteresis,
                        velocities,
                        time_series: !no_time_series,
                        threads,
                        residual_threshold,
                    },
                };
                // the report always has Fig. 1, which draws the reconstruction's series
                let kept = match (no_time_series, report.is_some()) {
                    (false, _) => analyze::SeriesKept::All,
                    (true, true) => analyze::SeriesKept::Reconstruction,
                    (true, false) => analyze::SeriesKept::None,
                };
                let bar = FramesBar::start();
                let mut args = args;
                args.iaa.options.progress = bar.progress();
                let out = analyze::run_keeping_inputs(&args, kept);
                drop(bar);
                let (o, inputs) = out?;
                eprint!("{}", o.summary);
                let mut doc = o.document;
                if let Some(path) = &report {
                    let value = serde_json::to_value(&doc).map_err(|e| {
                        gaitdecomp::Error::from(gaitdecomp::InputError::new(
                            "report-failed",
                            e.to_string(),
                        ))
                    })?;
                    write_report(path, &value, &inputs.model, model_file, trial_file)?;
                }
                if no_time_series {
                    // the reconstruction's series were for the report; stdout asked for none
                    doc.write_series(analyze::SeriesKept::None);
                }
                Ok((Document::Analyze(Box::new(doc)), o.warnings))
            })
        }
        Command::StaticOptimization {
            model,
            actuators,
            kinematics,
            speeds,
            accelerations,
            filter_hz,
            no_filter,
            external_loads,
            from,
            to,
            times,
            angles,
            sto,
            activation_exponent,
            passive_fiber_force,
        } => static_optimization::run(&StaticOptimizationArgs {
            model,
            actuators,
            kinematics,
            speeds,
            accelerations,
            filter_hz: (!no_filter).then_some(filter_hz),
            external_loads,
            from,
            to,
            times,
            angles: angle_unit(angles),
            sto,
            activation_exponent: Some(activation_exponent),
            passive_fiber_force,
        })
        .map(|(r, w)| (Document::StaticOptimization(Box::new(r)), w)),
        Command::MakeFixture { out, force } => {
            make_fixture(&out, force).map(|(d, w)| (Document::Value(d), w))
        }
        Command::BenchIaa {
            iaa,
            threads,
            seconds,
            repetitions,
        } => bench::run_iaa(&iaa.into_args(), threads, seconds, repetitions)
            .map(|v| (Document::Value(v), vec![])),
        Command::Bench {
            model,
            kinematics,
            speeds,
            seconds,
            repetitions,
        } => bench::run(&BenchArgs {
            model,
            kinematics,
            speeds,
            seconds,
            repetitions,
        })
        .map(|v| (Document::Value(v), vec![])),
    };
    match result {
        Ok((doc, warnings)) => {
            for w in warnings {
                eprintln!("warning: {w}");
            }
            match write_document(&doc, layout) {
                Ok(()) => ExitCode::SUCCESS,
                Err(message) => {
                    if !message.is_empty() {
                        eprintln!("{message}");
                    }
                    ExitCode::from(1)
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    /// `gaitdecomp <command> --help` describes every option: none without a help text.
    #[test]
    fn every_option_of_every_command_has_a_help_text() {
        let cli = super::Cli::command();
        let mut missing = Vec::new();
        let mut count = 0;
        for sub in cli.get_subcommands() {
            for arg in sub.get_arguments() {
                count += 1;
                let text = arg
                    .get_help()
                    .or(arg.get_long_help())
                    .map(|h| h.to_string());
                if text.is_none_or(|t| t.trim().is_empty()) {
                    missing.push(format!(
                        "gaitdecomp {} --{}",
                        sub.get_name(),
                        arg.get_long().unwrap_or(arg.get_id().as_str())
                    ));
                }
            }
        }
        assert!(count > 50, "only {count} options seen");
        assert!(
            missing.is_empty(),
            "options without a help text: {missing:#?}"
        );
    }
}

//! The `versor` command line: verify a derivation, emit a kernel, render the docs.
//!
//! With no arguments it runs the main job on the embedded Annex A: replays every equation, prints
//! the verdicts and the errata, then shows the kernel the macro generates from (A.38).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use versor_engine::{Limits, report};

#[derive(Parser)]
#[command(
    name = "versor",
    version,
    about = "Replay a printed derivation exactly, and generate verified kernels from it"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Replay a derivation file and give the verdict of every equation (default: Annex A).
    Verify {
        /// The derivation file; without it, the embedded Annex A.
        file: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Raise or lower a limit, e.g. `--limit max_terms=1000000` (repeatable).
        #[arg(long = "limit", value_name = "NAME=N")]
        limits: Vec<String>,
    },
    /// Print generated kernels exactly as the `#[kernel]` macro emits them, with their op counts.
    ///
    /// Without `--claim`: the kernels of the versor crate itself. With it: one kernel of the
    /// given claim, form and signature.
    Emit {
        /// The label of the claim to build from, e.g. "(A.38)".
        #[arg(long)]
        claim: Option<String>,
        /// The derivation file (default: the embedded Annex A).
        #[arg(long)]
        derivation: Option<PathBuf>,
        /// homogeneous, unit or normalised.
        #[arg(long, default_value = "homogeneous")]
        form: String,
        /// The signature of the function to generate.
        #[arg(long, default_value = "pub fn rotation(q: [f64; 4]) -> [[f64; 3]; 3];")]
        signature: String,
    },
    /// Render a derivation as Markdown with math: every equation, its verdict, the errata.
    ///
    /// Without FILE: `docs/derivation.md` for the embedded annex, with the generated kernels.
    Doc {
        file: Option<PathBuf>,
        /// Write to this file instead of standard output.
        #[arg(long, short)]
        output: Option<PathBuf>,
        /// Labels whose expanded polynomial entries are shown, e.g. `--expand A.5,A.6`.
        #[arg(long, value_delimiter = ',')]
        expand: Vec<String>,
        #[arg(long = "limit", value_name = "NAME=N")]
        limits: Vec<String>,
    },
}

use versor::docgen::KERNELS_RS;

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Json,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let Some(command) = cli.command else { return main_job() };
    match run(command) {
        Ok(code) => code,
        Err(msg) => {
            eprintln!("versor: {msg}");
            ExitCode::from(2)
        }
    }
}

/// The main job: replay the embedded annex, print the verdicts and errata, then the kernel the
/// macro generates from (A.38) and the cost of each form.
fn main_job() -> ExitCode {
    let replay =
        versor_engine::replay(versor_engine::ANNEX_A_NAME, versor_engine::ANNEX_A, &Limits::default());
    out(&report::text::render(&replay, true));
    out("
");
    match versor_engine::kernel::kernels_in(KERNELS_RS, None) {
        Ok(kernels) => {
            let kernels: Vec<_> = kernels.into_iter().flatten().collect();
            out("Kernels generated from (A.38) by #[versor::kernel] (all of them: `versor emit`):\n");
            for k in &kernels {
                out(&format!("  {:<22} {:<12} {}\n", k.name, k.form.name(), k.ops));
            }
            if let Some(k) = kernels.iter().find(|k| k.form == versor_engine::kernel::Form::Unit) {
                out("
");
                match versor_engine::kernel::pretty(&k.item) {
                    Ok(code) => out(&code),
                    Err(e) => eprintln!("versor: {e}"),
                }
            }
        }
        Err(e) => eprintln!("versor: {e}"),
    }
    if replay.verified() { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}

/// Writes to standard output; a closed pipe (`versor | head`) ends the program quietly.
fn out(text: &str) {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("versor: cannot write the output: {e}");
        std::process::exit(2);
    }
}

fn parse_limits(specs: &[String]) -> Result<Limits, String> {
    let mut limits = Limits::default();
    for s in specs {
        let (name, value) = s.split_once('=').ok_or_else(|| format!("`--limit {s}`: expected NAME=N"))?;
        let value: u64 =
            value.trim().parse().map_err(|_| format!("`--limit {s}`: `{value}` is not a whole number"))?;
        limits.set(name.trim(), value)?;
    }
    Ok(limits)
}

/// The file's name and text: a path given, or the embedded annex.
fn source(file: &Option<PathBuf>, limits: &Limits) -> Result<(String, String), String> {
    match file {
        Some(path) => Ok((path.display().to_string(), versor_engine::read_source(path, limits)?)),
        None => Ok((versor_engine::ANNEX_A_NAME.to_string(), versor_engine::ANNEX_A.to_string())),
    }
}

fn run(command: Command) -> Result<ExitCode, String> {
    match command {
        Command::Verify { file, format, limits } => {
            let limits = parse_limits(&limits)?;
            let (name, text) = source(&file, &limits)?;
            let replay = versor_engine::replay(&name, &text, &limits);
            match format {
                Format::Text => out(&report::text::render(&replay, true)),
                Format::Json => out(&format!("{}\n", report::json::render(&replay))),
            }
            Ok(if replay.verified() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
        Command::Emit { claim, derivation, form, signature } => {
            let kernels = match claim {
                None => {
                    let mut all = Vec::new();
                    for (source, base) in versor::docgen::kernel_sources() {
                        all.extend(
                            versor_engine::kernel::kernels_in(source, base).map_err(|e| e.to_string())?,
                        );
                    }
                    all
                }
                Some(claim) => {
                    let mut args = format!("claim = {claim:?}, form = {form:?}");
                    if let Some(d) = derivation {
                        args.push_str(&format!(", derivation = {:?}", d.display().to_string()));
                    }
                    let args: proc_macro2::TokenStream = args.parse().map_err(|e| format!("{e}"))?;
                    let item: proc_macro2::TokenStream =
                        signature.parse().map_err(|e| format!("`--signature`: {e}"))?;
                    let cwd = std::env::current_dir().ok();
                    vec![versor_engine::kernel::generate(args, item, cwd.as_deref())]
                }
            };
            let mut failed = false;
            for k in kernels {
                match k {
                    Ok(k) => {
                        out(&format!(
                            "// {}: {} form of ({}), {}\n",
                            k.derivation,
                            k.form.name(),
                            k.claim,
                            k.ops
                        ));
                        out(&format!(
                            "{}\n",
                            versor_engine::kernel::pretty(&k.item).map_err(|e| e.to_string())?
                        ));
                    }
                    Err(e) => {
                        eprintln!("versor: {}", e.error);
                        failed = true;
                    }
                }
            }
            Ok(if failed { ExitCode::FAILURE } else { ExitCode::SUCCESS })
        }
        Command::Doc { file, output, expand, limits } => {
            let limits = parse_limits(&limits)?;
            let text = match &file {
                None => versor::docgen::annex_document(),
                Some(path) => {
                    let source = versor_engine::read_source(path, &limits)?;
                    versor::docgen::document(&path.display().to_string(), &source, &limits, expand)
                }
            };
            match output {
                Some(out) => std::fs::write(&out, text)
                    .map_err(|e| format!("cannot write `{}`: {e}", out.display()))?,
                None => out(&text),
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

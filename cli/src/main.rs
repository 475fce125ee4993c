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
        /// Parameters to differentiate by, e.g. `--jacobian q,v` or `--jacobian 'q=(JA.2a),v'`
        /// (with the claim whose right side states that Jacobian as written): the kernel returns
        /// the value and one Jacobian per parameter (the macro's `jacobian = [q = "(JA.2a)", v]`).
        #[arg(long, value_delimiter = ',', value_name = "PARAM,...")]
        jacobian: Vec<String>,
    },
    /// Prove a hand-written Rust function against a verified claim, without compiling it: the
    /// same check as `#[versor::verify]`. Exit 0 when proved, 1 when refuted or undecided, 2 on
    /// errors (a construct the checker cannot read, a bad argument).
    Check {
        /// The Rust source file.
        file: PathBuf,
        /// The function: `name`, or `Type::name` for a method in an `impl`.
        #[arg(long = "fn", value_name = "NAME")]
        function: String,
        /// The derivation: a file, or a shipped one as `versor:NAME` (default: the embedded Annex A).
        #[arg(long)]
        derivation: Option<String>,
        /// The label of the claim, e.g. "(A.38)".
        #[arg(long)]
        claim: String,
        /// homogeneous, unit or normalised.
        #[arg(long, default_value = "homogeneous")]
        form: String,
        /// Bind a parameter (or `self`) to the object of the derivation it is, e.g.
        /// `--bind rotation=q` (repeatable).
        #[arg(long = "bind", value_name = "PARAM=OBJECT")]
        binds: Vec<String>,
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        #[arg(long = "limit", value_name = "NAME=N")]
        limits: Vec<String>,
    },
    /// Render a derivation as Markdown with math, or as one standalone HTML page with MathML:
    /// every equation, its verdict, the errata.
    ///
    /// Without FILE: `docs/derivation.md` (or `.html`) for the embedded annex, with the kernels.
    Doc {
        file: Option<PathBuf>,
        /// markdown, html (standalone, MathML, no script), or rustdoc (the annex's HTML fragment
        /// that the crate's rustdoc page includes).
        #[arg(long, value_enum, default_value_t = DocFormat::Markdown)]
        format: DocFormat,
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

use versor_cli::docgen::KERNELS_RS;

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Text,
    Json,
}

#[derive(Clone, Copy, PartialEq, ValueEnum)]
enum DocFormat {
    Markdown,
    Html,
    Rustdoc,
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
            out("Kernels of versor::kernels generated by #[versor::kernel] (all of them: `versor emit`):\n");
            for k in &kernels {
                out(&format!("  {:<24} {:<12} {}\n", k.name, k.form.name(), k.ops));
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

/// Set once standard output is a closed pipe: later output is dropped.
static CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Writes to standard output. A closed pipe (`versor | head`) drops the rest of the output
/// quietly, but the exit status stays the verdict's: a failing run never exits 0 because its
/// reader stopped reading.
fn out(text: &str) {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    if CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut stdout = std::io::stdout().lock();
    if let Err(e) = stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            CLOSED.store(true, Ordering::Relaxed);
            return;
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
            // With `--format json` even a file that cannot be read gets a JSON answer.
            let read = parse_limits(&limits).and_then(|limits| Ok((source(&file, &limits)?, limits)));
            let ((name, text), limits) = match (read, format) {
                (Ok(x), _) => x,
                (Err(msg), Format::Json) => {
                    out(&format!("{}\n", report::json::error_document(&msg)));
                    eprintln!("versor: {msg}");
                    return Ok(ExitCode::from(2));
                }
                (Err(msg), Format::Text) => return Err(msg),
            };
            let replay = versor_engine::replay(&name, &text, &limits);
            match format {
                Format::Text => out(&report::text::render(&replay, true)),
                Format::Json => out(&format!("{}\n", report::json::render(&replay))),
            }
            Ok(if replay.verified() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
        Command::Emit { claim, derivation, form, signature, jacobian } => {
            let kernels = match claim {
                None => {
                    let mut all = Vec::new();
                    for (source, base) in versor_cli::docgen::kernel_sources() {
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
                    if !jacobian.is_empty() {
                        let mut items = Vec::new();
                        for p in &jacobian {
                            let (name, claim) = match p.split_once('=') {
                                Some((n, c)) => (n.trim(), Some(c.trim().trim_matches('"'))),
                                None => (p.trim(), None),
                            };
                            if syn::parse_str::<syn::Ident>(name).is_err() {
                                return Err(format!("`--jacobian`: `{name}` is not a parameter name"));
                            }
                            items.push(match claim {
                                Some(c) => format!("{name} = {c:?}"),
                                None => name.to_string(),
                            });
                        }
                        args.push_str(&format!(", jacobian = [{}]", items.join(", ")));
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
        Command::Check { file, function, derivation, claim, form, binds, format, limits } => {
            let answer = check(&file, &function, derivation, &claim, &form, &binds, &limits);
            match (answer, format) {
                (Ok(p), Format::Text) => {
                    out(&p.text());
                    Ok(if p.proved() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
                }
                (Ok(p), Format::Json) => {
                    out(&format!("{}\n", p.to_json()));
                    Ok(if p.proved() { ExitCode::SUCCESS } else { ExitCode::FAILURE })
                }
                (Err(msg), Format::Json) => {
                    out(&format!("{}\n", serde_json::json!({ "verdict": "error", "error": msg })));
                    eprintln!("versor: {msg}");
                    Ok(ExitCode::from(2))
                }
                (Err(msg), Format::Text) => Err(msg),
            }
        }
        Command::Doc { file, format, output, expand, limits } => {
            use versor_cli::docgen;
            let limits = parse_limits(&limits)?;
            let (text, verified) = match (&file, format) {
                (None, DocFormat::Markdown) => (docgen::annex_document(), true),
                (None, DocFormat::Html) => (docgen::annex_html(), true),
                (None, DocFormat::Rustdoc) => (docgen::annex_rustdoc(), true),
                (Some(_), DocFormat::Rustdoc) => {
                    return Err(
                        "`--format rustdoc` renders the embedded annex only; use `--format html` for a file"
                            .to_string(),
                    );
                }
                (Some(path), format) => {
                    let source = versor_engine::read_source(path, &limits)?;
                    let name = path.display().to_string();
                    let verified = versor_engine::replay(&name, &source, &limits).verified();
                    let doc = if format == DocFormat::Html {
                        docgen::document_html(&name, &source, &limits, expand)
                    } else {
                        docgen::document(&name, &source, &limits, expand)
                    };
                    (doc, verified)
                }
            };
            match output {
                Some(out) => std::fs::write(&out, text)
                    .map_err(|e| format!("cannot write `{}`: {e}", out.display()))?,
                None => out(&text),
            }
            // The document is written either way; the status says whether it verifies.
            Ok(if verified { ExitCode::SUCCESS } else { ExitCode::FAILURE })
        }
    }
}

/// `versor check`: reads the file (within `max_file_bytes`), parses it on a thread with a large
/// stack (syn recurses on nesting), finds the function and runs the check; errors are located
/// `FILE:LINE:COLUMN`.
fn check(
    file: &std::path::Path,
    function: &str,
    derivation: Option<String>,
    claim: &str,
    form: &str,
    binds: &[String],
    limits: &[String],
) -> Result<versor_engine::rustcheck::Proof, String> {
    let parsed = parse_limits(limits)?;
    let text = versor_engine::read_source(file, &parsed)?;
    let mut args = format!("claim = {claim:?}, form = {form:?}");
    if let Some(d) = derivation {
        args.push_str(&format!(", derivation = {d:?}"));
    }
    let given: Vec<String> = limits
        .iter()
        .filter_map(|s| s.split_once('='))
        .map(|(n, v)| format!("{} = {}", n.trim(), v.trim()))
        .collect();
    if !given.is_empty() {
        args.push_str(&format!(", limits({})", given.join(", ")));
    }
    let mut bound = Vec::new();
    for b in binds {
        let (p, o) = b.split_once('=').ok_or_else(|| format!("`--bind {b}`: expected PARAM=OBJECT"))?;
        bound.push((p.trim().to_string(), o.trim().to_string()));
    }
    let shown = file.display().to_string();
    let function = function.to_string();
    let job = move || -> Result<versor_engine::rustcheck::Proof, String> {
        let at = |e: &syn::Error| {
            let s = e.span().start();
            format!("{shown}:{}:{}: {e}", s.line, s.column + 1)
        };
        let parsed = syn::parse_file(&text).map_err(|e| at(&e))?;
        let f = versor_engine::rustcheck::find_function(&parsed, &function)
            .map_err(|m| format!("{shown}: {m}"))?;
        let args: proc_macro2::TokenStream = args.parse().map_err(|e| format!("{e}"))?;
        let cwd = std::env::current_dir().ok();
        versor_engine::rustcheck::check(args, &f, &bound, cwd.as_deref()).map(|(p, _)| p).map_err(|e| {
            // Errors on the arguments have no place in the file.
            let s = e.error.span().start();
            if s.line == 0 { e.error.to_string() } else { at(&e.error) }
        })
    };
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(job)
        .map_err(|e| format!("cannot start the checker: {e}"))?
        .join()
        .map_err(|_| "internal error: the checker panicked".to_string())?
}

//! The `sinar` command. Each subcommand lives in `cmd/<name>.rs` with an `Args` struct and a
//! `run` function; adding one means adding a file and a variant of [`Commands`].

mod cmd;

use clap::{Parser, Subcommand};

/// SINAR: the simulator of Antonelo (2006), and the tools around it.
#[derive(Parser)]
#[command(name = "sinar", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Commands,
}

#[derive(Subcommand)]
enum Commands {
    /// Print what a robot senses at a pose: every ray's angle, range, hit and readings.
    Sense(cmd::sense::Args),
    /// Draw an environment to a PNG in the thesis's colours.
    Render(cmd::render::Args),
    /// Check an environment file; with --json print the resolved world.
    Validate(cmd::validate::Args),
    /// Run an experiment script (or the embedded default) and write every output.
    Run(cmd::run::Args),
    /// Run a sweep: conditions (parameters, readings, environments) x scripts x replicates.
    Sweep(cmd::sweep::Args),
    /// Join the output directories of a sweep's shards (`sinar sweep --shard I/N`).
    Merge(cmd::merge::Args),
    /// Compare two experiments' metrics with Mann-Whitney U tests.
    Compare(cmd::compare::Args),
    /// Networked mode: wait for remote controllers (one per robot) and run in lockstep with them.
    Serve(cmd::serve::Args),
    /// Drive one robot of a `sinar serve` run with a CONAR controller.
    Connect(cmd::connect::Args),
    /// The desktop app: edit environments, watch the robot learn, look inside its controller.
    Gui(cmd::gui::Args),
    /// Draw rooms from the thesis's text (one family per lost figure), checked playable.
    Rooms(cmd::rooms::Args),
    /// Run every experiment of the thesis and write docs/reproduction.md.
    Reproduce(cmd::reproduce::Args),
    /// Measure how fast the world and the controller run on this machine (table and JSON).
    Bench(cmd::bench::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Commands::Sense(args) => cmd::sense::run(args),
        Commands::Render(args) => cmd::render::run(args),
        Commands::Validate(args) => cmd::validate::run(args),
        Commands::Run(args) => cmd::run::run(args),
        Commands::Sweep(args) => cmd::sweep::run(args),
        Commands::Merge(args) => cmd::merge::run(args),
        Commands::Compare(args) => cmd::compare::run(args),
        Commands::Serve(args) => cmd::serve::run(args),
        Commands::Connect(args) => cmd::connect::run(args),
        Commands::Gui(args) => cmd::gui::run(args),
        Commands::Reproduce(args) => cmd::reproduce::run(args),
        Commands::Rooms(args) => cmd::rooms::run(args),
        Commands::Bench(args) => cmd::bench::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // The reader of our output has gone (`sinar sense ... | head`): stop quietly, with the
        // status a shell reports for a tool the closed pipe ended (128 + SIGPIPE).
        Err(e) if is_broken_pipe(&e) => std::process::ExitCode::from(141),
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// An error and its causes, each said once (see [`sinar_lab::error_text::chain`]).
fn error_chain(error: &anyhow::Error) -> String {
    sinar_lab::error_text::chain(error.as_ref())
}

#[cfg(test)]
mod tests {
    use super::*;
    use anyhow::Context;

    #[derive(Debug, thiserror::Error)]
    #[error("cannot write {path}: {source}")]
    struct WriteError {
        path: &'static str,
        #[source]
        source: std::io::Error,
    }

    fn not_found() -> std::io::Error {
        std::io::Error::new(std::io::ErrorKind::NotFound, "no such file")
    }

    #[test]
    fn each_cause_is_said_once() {
        let inner = WriteError {
            path: "x.png",
            source: not_found(),
        };
        let e = Err::<(), _>(inner)
            .context("cannot write x.png")
            .unwrap_err();
        assert_eq!(error_chain(&e), "cannot write x.png: no such file");
        let e = Err::<(), _>(not_found())
            .context("reading a.json")
            .unwrap_err();
        assert_eq!(error_chain(&e), "reading a.json: no such file");
        let e = anyhow::anyhow!("plain");
        assert_eq!(error_chain(&e), "plain");
    }

    #[test]
    fn a_closed_pipe_is_found_behind_contexts() {
        let pipe = std::io::Error::new(std::io::ErrorKind::BrokenPipe, "closed");
        let e = Err::<(), _>(pipe).context("printing").unwrap_err();
        assert!(is_broken_pipe(&e));
        assert!(!is_broken_pipe(&anyhow::Error::new(not_found())));
    }
}

//! `tetherlyap`: Lyapunov stability of tethered quadrotors (and of any system you write).

mod commands;
mod plot;
mod progress;
mod systems;

use clap::{Parser, Subcommand};

/// Simulate tethered quadrotors and measure their stability with Lyapunov exponents.
#[derive(Debug, Parser)]
#[command(name = "tetherlyap", version, about)]
struct Cli {
    /// No progress bar.
    #[arg(long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Lyapunov spectrum of a built-in system or of equations in a TOML file.
    Lyap(commands::lyap::LyapArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Lyap(a) => commands::lyap::run(a, cli.quiet),
    };
    if let Err(e) = result {
        // `{:#}` prints the chain of causes and never a backtrace.
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

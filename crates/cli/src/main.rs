//! `tetherlyap`: Lyapunov stability of tethered quadrotors (and of any system you write).

mod commands;
mod human;
mod json_out;
mod output_path;
mod overrides;
mod plot;
mod progress;
mod report;
mod scenario_arg;
mod table;

use clap::{Parser, Subcommand};

/// Simulate tethered quadrotors and measure their stability with Lyapunov exponents.
#[derive(Debug, Parser)]
#[command(name = "tetherlyap", version, about)]
struct Cli {
    /// No progress bar.
    #[arg(long, global = true)]
    quiet: bool,
    /// Largest number of integration steps (or map iterations) one run may take; runs
    /// that would take more are refused before they start.
    #[arg(long, global = true, value_name = "N", default_value = "2e9")]
    max_steps: f64,
    /// Largest memory (GB, 10⁹ bytes) one run may allocate for its tables and grids;
    /// larger requests are refused before anything is allocated [default: 4.295, i.e. 4 GiB].
    #[arg(long, global = true, value_name = "GB", hide_default_value = true, default_value_t = tetherlyap_numerics::limits::DEFAULT_BYTES / 1e9)]
    max_memory: f64,
    /// Interpret user-written equations instead of compiling them to native code (the
    /// interpreter is the reference; the same as `TETHERLYAP_NO_JIT=1`).
    #[arg(long, global = true)]
    no_jit: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Lyapunov spectrum of a built-in system or of equations in a TOML file.
    #[command(allow_negative_numbers = true)]
    Lyap(commands::lyap::LyapArgs),
    /// Print a built-in scenario (`paper`, `paper-flight`, `paper-flight-winch`), every key commented with unit
    /// and source.
    Preset(commands::preset::PresetArgs),
    /// Simulate a scenario (default: the paper preset) and write its trajectory.
    Simulate(commands::simulate::SimulateArgs),
    /// Hover rotor speed for an altitude, or equilibrium altitude for a rotor speed.
    #[command(allow_negative_numbers = true)]
    Trim(commands::trim::TrimArgs),
    /// Lyapunov spectra of a flight (default: the paper preset), whole and per phase.
    #[command(allow_negative_numbers = true)]
    Analyze(commands::analyze::AnalyzeArgs),
    /// The paper's Δγ (eq. 30) of two exponents or two `analyze --json` results.
    DeltaGamma(commands::delta_gamma::DeltaGammaArgs),
    /// Run every case of the paper in parallel and write a report with figures.
    #[command(allow_negative_numbers = true)]
    Reproduce(commands::reproduce::ReproduceArgs),
    /// Parameter identification: bifilar-pendulum inertia, rotor bench coefficients.
    #[command(allow_negative_numbers = true)]
    Identify(commands::identify::IdentifyArgs),
    /// Maximal Lyapunov exponent of a measured time series (CSV).
    #[command(allow_negative_numbers = true)]
    LyapSeries(commands::lyap_series::LyapSeriesArgs),
    /// Stability of a logged flight (PX4 ULog `.ulg` or CSV), per phase and channel.
    #[command(allow_negative_numbers = true)]
    Flightlog(commands::flightlog::FlightlogArgs),
    /// Stability maps: a grid of parameters on every core, as shards, or on Slurm.
    #[command(allow_negative_numbers = true)]
    Sweep(commands::sweep::SweepArgs),
    /// Stability envelopes: the boundary where λ1 (or any quantity) crosses a level, found
    /// adaptively, on every core or as Slurm job arrays.
    #[command(allow_negative_numbers = true)]
    Envelope(commands::envelope::EnvelopeArgs),
    /// Shell completions (bash, zsh, fish, elvish, powershell) on standard output.
    Completions(commands::shell::CompletionsArgs),
    /// The man page (roff) on standard output, every subcommand included.
    Man,
}

fn main() {
    // Rust ignores SIGPIPE, which turns a closed pipe (`| head`) into a panic on the next
    // print; the default action ends the process quietly, as other command-line tools do.
    #[cfg(unix)]
    // SAFETY: setting a signal disposition at start-up, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    if !(cli.max_steps > 0.0 && cli.max_memory > 0.0) {
        eprintln!("error: --max-steps and --max-memory must be positive");
        std::process::exit(2);
    }
    tetherlyap_numerics::limits::set(cli.max_steps, cli.max_memory * 1e9);
    if cli.no_jit {
        use tetherlyap_numerics::expr::{Backend, set_default_backend};
        set_default_backend(Backend::Interpreted);
    }
    // Messages name settings by this program's flags (`--max-gap`, `--max-steps`).
    tetherlyap_numerics::limits::name_settings_as_flags();
    let result = match &cli.command {
        Command::Lyap(a) => commands::lyap::run(a, cli.quiet),
        Command::Preset(a) => commands::preset::run(a),
        Command::Simulate(a) => commands::simulate::run(a, cli.quiet),
        Command::Trim(a) => commands::trim::run(a),
        Command::Analyze(a) => commands::analyze::run(a, cli.quiet),
        Command::DeltaGamma(a) => commands::delta_gamma::run(a),
        Command::Reproduce(a) => commands::reproduce::run(a, cli.quiet),
        Command::Identify(a) => commands::identify::run(a),
        Command::LyapSeries(a) => commands::lyap_series::run(a),
        Command::Flightlog(a) => commands::flightlog::run(a),
        Command::Sweep(a) => commands::sweep::run(a, cli.quiet),
        Command::Envelope(a) => commands::envelope::run(a, cli.quiet),
        Command::Completions(a) => commands::shell::completions::<Cli>(a),
        Command::Man => commands::shell::man::<Cli>(),
    };
    if let Err(e) = result {
        // `{:#}` prints the chain of causes and never a backtrace.
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::Cli;
    use clap::{CommandFactory, Parser};

    #[test]
    fn the_command_line_is_well_formed_and_its_defaults_are_the_librarys() {
        Cli::command().debug_assert();
        let cli = Cli::parse_from(["tetherlyap", "man"]);
        assert_eq!(cli.max_steps, tetherlyap_numerics::limits::DEFAULT_STEPS);
        assert_eq!(
            cli.max_memory * 1e9,
            tetherlyap_numerics::limits::DEFAULT_BYTES
        );
    }
}

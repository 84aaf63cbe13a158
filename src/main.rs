//! `kfvs`: parse, run, print, exit. Exit codes: 0 ok, 2 bad input (clap's
//! usage errors too), 3 a run that stopped on a non-physical state (its last
//! good step written), 130 and 143 a run stopped by SIGINT and SIGTERM (128 +
//! the signal's number; its last state and checkpoint written, continued by
//! `kfvs run --restart OUT`), 1 anything else.

use clap::Parser;

fn main() {
    let cli = kfvs::cli::Cli::parse();
    let code = match kfvs::cli::execute(cli) {
        Ok(out) => {
            show(&out);
            0
        }
        Err((e, out)) => {
            show(&out);
            // Messages are complete in themselves (sources included).
            eprintln!("error: {e}");
            e.exit_code()
        }
    };
    std::process::exit(code);
}

/// The warnings (stderr) and, unless `--quiet`, the table (stdout).
fn show(out: &kfvs::cli::Outcome) {
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    if kfvs::driver::verbosity() != kfvs::driver::Verbosity::Quiet {
        print!("{}", out.stdout);
    }
}

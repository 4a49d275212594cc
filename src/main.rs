mod cli;

use std::io::Write;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    if let Err(e) = cli::run(cli) {
        // Not `eprintln!`: a closed stderr must not turn the error into a
        // panic.
        let _ = writeln!(std::io::stderr(), "musclelab: {e}");
        std::process::exit(e.exit_code());
    }
}

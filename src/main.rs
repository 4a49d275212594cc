mod cli;

use clap::Parser;

fn main() {
    let cli = cli::Cli::parse();
    if let Err(e) = cli::run(cli) {
        eprintln!("musclelab: {e}");
        std::process::exit(e.exit_code());
    }
}

//! `musclelab presets [show NAME]`.

use clap::{Args, Subcommand};

use musclelab::preset::{self, EMBEDDED};
use musclelab::Result;

#[derive(Args, Debug)]
pub struct PresetsArgs {
    #[command(subcommand)]
    action: Option<PresetsAction>,
}

#[derive(Subcommand, Debug)]
enum PresetsAction {
    /// Print a preset (embedded name or path) as RON, every field included.
    Show { name: String },
}

pub fn run(args: &PresetsArgs) -> Result<()> {
    match &args.action {
        None => {
            let width = EMBEDDED.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
            for (name, _) in EMBEDDED {
                let config = preset::load(name)?;
                let marker = if *name == preset::DEFAULT_PRESET {
                    " (default)"
                } else {
                    ""
                };
                out!("{name:width$}  {}{marker}", config.description);
            }
        }
        Some(PresetsAction::Show { name }) => {
            let config = preset::load(name)?;
            out!(
                "{}",
                preset::without_raw_identifiers(&preset::to_ron(&config))
            );
        }
    }
    Ok(())
}

//! `musclelab sweep slurm`: the sweep as a Slurm array job
//! (`DIR/sweep.sbatch`, one array task per `--runs-per-task` runs) and a
//! gather job that waits for it (`DIR/gather.sbatch`, `afterok`). No Slurm
//! library: the scripts, `sbatch`, and the environment variables Slurm sets.

use std::path::Path;
use std::process::Command;

use super::manifest::Manifest;
pub use super::shell::{quote_path, shell_quote};
use crate::error::{Error, Result};
use crate::files;

/// What the user may set.
#[derive(Clone, Debug, Default)]
pub struct SlurmOptions {
    pub partition: Option<String>,
    /// Time limit per array task (Slurm's `--time`, e.g. `01:00:00`).
    pub time: Option<String>,
    /// At most this many array tasks at once (`%K`).
    pub max_parallel: Option<u64>,
    pub runs_per_task: usize,
}

/// A path that goes into a generated script: UTF-8, and no control
/// character (a line break would end a `#SBATCH` line and start a shell
/// command); `what` names it in the message (exit code 2).
pub fn script_path(what: &str, path: &Path) -> Result<String> {
    let Some(s) = path.to_str() else {
        return Err(Error::input(format!(
            "{what} {}: not valid UTF-8; a Slurm script cannot name it safely (rename or move it)",
            path.to_string_lossy()
        )));
    };
    if let Some(c) = s.chars().find(|c| c.is_control()) {
        return Err(Error::input(format!(
            "{what} {s:?}: holds the control character {c:?}; a Slurm script cannot name it \
             safely (rename or move it)"
        )));
    }
    Ok(s.to_string())
}

/// The sweep directory as the value of a `#SBATCH --output=` line: in
/// double quotes (sbatch's own parser: spaces, `#`, `$`, `'` and `;` are
/// plain there), `%` doubled (Slurm's file-name patterns); a `"` or `\`
/// cannot be written there and is refused (exit code 2).
fn directive_dir(dir: &str) -> Result<String> {
    if let Some(c) = dir.chars().find(|c| matches!(c, '"' | '\\')) {
        return Err(Error::input(format!(
            "sweep directory {dir:?}: holds {c:?}, which a #SBATCH line cannot carry (rename or move it)"
        )));
    }
    Ok(dir.replace('%', "%%"))
}

/// Refuses an option value that is not one plain word of `allowed`
/// characters (it goes into a `#SBATCH` line as it is).
fn plain(flag: &str, v: &str, allowed: impl Fn(char) -> bool, what: &str) -> Result<()> {
    if v.is_empty() || !v.chars().all(allowed) {
        return Err(Error::input(format!("{flag} {v:?}: give {what}")));
    }
    Ok(())
}

/// A partition list: names of letters, digits, `.`, `_`, `-`, separated by `,`.
fn check_partition(v: &str) -> Result<()> {
    plain(
        "--partition",
        v,
        |c| c.is_ascii_alphanumeric() || "._-,".contains(c),
        "partition names of letters, digits, '.', '_' and '-', separated by ','",
    )
}

/// A Slurm time limit: `minutes`, `[days-]hours:minutes[:seconds]`, `UNLIMITED`, ...
fn check_time(v: &str) -> Result<()> {
    plain(
        "--time",
        v,
        |c| c.is_ascii_alphanumeric() || ":-".contains(c),
        "a Slurm time limit such as 90, 01:00:00 or 2-00:00:00",
    )
}

/// Array tasks for `runs` runs at `per_task` runs each.
pub fn tasks(runs: usize, per_task: usize) -> usize {
    runs.div_ceil(per_task.max(1))
}

/// The two scripts, `(sweep.sbatch, gather.sbatch)`, for the sweep in the
/// absolute directory `dir` run by the binary `exe`.
pub fn scripts(
    manifest: &Manifest,
    dir: &Path,
    exe: &Path,
    o: &SlurmOptions,
) -> Result<(String, String)> {
    if let Some(p) = &o.partition {
        check_partition(p)?;
    }
    if let Some(t) = &o.time {
        check_time(t)?;
    }
    let n = tasks(manifest.runs.len(), o.runs_per_task);
    let dir_s = script_path("sweep directory", dir)?;
    let exe_s = script_path("the musclelab binary", exe)?;
    let out_dir = directive_dir(&dir_s)?;
    let opt_line = |name: &str, v: &Option<String>, example: &str| match v {
        Some(v) => format!("#SBATCH --{name}={v}\n"),
        None => format!("##SBATCH --{name}={example}    # remove one '#' to set it\n"),
    };
    let throttle = o.max_parallel.map(|k| format!("%{k}")).unwrap_or_default();
    let mut sweep = String::new();
    sweep.push_str("#!/bin/bash\n");
    sweep.push_str(&format!(
        "# musclelab sweep: {} runs in {n} array tasks of {} run(s). Written by `musclelab sweep slurm`;\n# edit the #SBATCH lines as you need, then `sbatch sweep.sbatch` (or use --submit).\n",
        manifest.runs.len(),
        o.runs_per_task
    ));
    sweep.push_str("#SBATCH --job-name=musclelab-sweep\n");
    sweep.push_str(&format!(
        "#SBATCH --array=0-{}{throttle}\n",
        n.saturating_sub(1)
    ));
    sweep.push_str(&opt_line("partition", &o.partition, "PARTITION"));
    sweep.push_str(&opt_line("time", &o.time, "01:00:00"));
    sweep.push_str("#SBATCH --ntasks=1\n");
    sweep.push_str("#SBATCH --cpus-per-task=1\n");
    sweep.push_str("#SBATCH --mem-per-cpu=1G\n");
    sweep.push_str("#SBATCH --requeue\n");
    sweep.push_str("#SBATCH --open-mode=append\n");
    sweep.push_str(&format!("#SBATCH --output=\"{out_dir}/slurm/%A_%a.out\"\n"));
    sweep.push_str("set -eu\n");
    sweep.push_str(&format!("MUSCLELAB={}\n", shell_quote(&exe_s)));
    sweep.push_str(&format!("SWEEP={}\n", shell_quote(&dir_s)));
    sweep.push_str("# The array task's runs: SLURM_ARRAY_TASK_ID picks them; a killed or requeued task\n# resumes each run from its last autosave.\n");
    sweep.push_str(&format!(
        "exec \"$MUSCLELAB\" sweep run \"$SWEEP\" --runs-per-task {} --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
        o.runs_per_task
    ));
    let mut gather = String::new();
    gather.push_str("#!/bin/bash\n");
    gather.push_str("# musclelab sweep: the gather step, submitted with --dependency=afterok:<the array job>.\n");
    gather.push_str("#SBATCH --job-name=musclelab-gather\n");
    gather.push_str(&opt_line("partition", &o.partition, "PARTITION"));
    gather.push_str("#SBATCH --time=00:30:00\n");
    gather.push_str("#SBATCH --ntasks=1\n");
    gather.push_str("#SBATCH --cpus-per-task=1\n");
    gather.push_str(&format!(
        "#SBATCH --output=\"{out_dir}/slurm/gather_%j.out\"\n"
    ));
    gather.push_str("set -eu\n");
    gather.push_str(&format!("MUSCLELAB={}\n", shell_quote(&exe_s)));
    gather.push_str(&format!("SWEEP={}\n", shell_quote(&dir_s)));
    gather.push_str("exec \"$MUSCLELAB\" sweep gather \"$SWEEP\"\n");
    Ok((sweep, gather))
}

/// Writes the scripts into `dir` (and the `slurm/` directory of their logs).
pub fn write(dir: &Path, sweep: &str, gather: &str) -> Result<()> {
    let root = files::Confined::new(dir)?;
    root.create_dir_all(Path::new("slurm"))?;
    root.write(Path::new("sweep.sbatch"), sweep)?;
    root.write(Path::new("gather.sbatch"), gather)
}

/// `sbatch --parsable ARGS SCRIPT`: the job id.
pub fn sbatch(args: &[&str], script: &Path) -> Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| {
            Error::failure(format!(
                "sbatch: cannot run it ({e}); is Slurm installed and on PATH?"
            ))
        })?;
    if !out.status.success() {
        return Err(Error::failure(format!(
            "sbatch {}: {}",
            script.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(Error::failure(format!(
            "sbatch printed no job id: {text:?}"
        )));
    }
    Ok(id)
}

/// Submits the array job and the gather job after it: `(array, gather)`.
pub fn submit(dir: &Path) -> Result<(String, String)> {
    let array = sbatch(&[], &dir.join("sweep.sbatch"))?;
    let dep = format!("--dependency=afterok:{array}");
    let gather = sbatch(
        &[&dep, "--kill-on-invalid-dep=yes"],
        &dir.join("gather.sbatch"),
    )?;
    Ok((array, gather))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_for_the_shell() {
        assert_eq!(shell_quote("/a/b-c"), "/a/b-c");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), "'it'\\''s'");
        assert_eq!(tasks(10, 3), 4);
        assert_eq!(tasks(9, 3), 3);
        assert!(check_time("1:00:00").is_ok());
        assert!(check_time("2-00:00:00").is_ok());
        assert!(check_time("1:00 #").is_err());
        assert!(check_partition("short,long").is_ok());
        assert!(check_partition("a b").is_err());
        assert!(check_partition("a#b").is_err());
        assert_eq!(shell_quote("$(touch x)"), "'$(touch x)'");
        assert_eq!(shell_quote(""), "''");
        assert!(script_path("d", Path::new("/a\nb")).is_err());
        assert!(script_path("d", Path::new("/a\u{1b}b")).is_err());
        assert_eq!(directive_dir("/a b%c").unwrap(), "/a b%%c");
        assert!(directive_dir("/a\"b").is_err());
    }
}

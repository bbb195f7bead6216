//! `ecoshift slurm <exp>`: a Slurm job array (one [`crate::shard`] per array
//! task) and a dependent gather job, as sbatch scripts.
//!
//! The array task `SLURM_ARRAY_TASK_ID` = K runs `bench <exp> --shard K/N`
//! (1-based, `--array=1-N`); the gather job runs `bench <exp> --gather` once every
//! task has succeeded (`--dependency=afterok:<array job id>`, or `afterany` with
//! `--gather-after any`, so the gather job itself reports the incomplete shards).
//! Both work from the repository root on a shared filesystem with the absolute
//! path of the binary that wrote them (build it with `cargo build --release`).

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// What the scripts run and ask Slurm for.
#[derive(Debug, Clone)]
pub struct SlurmJob {
    pub experiment: String,
    /// Array tasks = shards.
    pub array: usize,
    pub partition: Option<String>,
    /// Per array task, `[D-]HH:MM:SS`.
    pub time: String,
    pub cpus_per_task: usize,
    /// Memory per node (`--mem`), e.g. `4G`.
    pub mem: Option<String>,
    pub binary: PathBuf,
    pub root: PathBuf,
    pub out: PathBuf,
    /// Directory for the scripts and `logs/`.
    pub dir: PathBuf,
}

/// Accepts Slurm's `HH:MM:SS` and `D-HH:MM:SS` (minutes and seconds < 60).
pub fn validate_time(s: &str) -> Result<()> {
    let bad = || anyhow::anyhow!("--time `{s}`: expected HH:MM:SS or D-HH:MM:SS, e.g. 02:00:00");
    let (days, hms) = match s.split_once('-') {
        Some((d, rest)) => (Some(d), rest),
        None => (None, s),
    };
    if let Some(d) = days {
        if d.is_empty() || !d.chars().all(|c| c.is_ascii_digit()) {
            return Err(bad());
        }
    }
    let parts: Vec<&str> = hms.split(':').collect();
    if parts.len() != 3
        || parts
            .iter()
            .any(|p| p.is_empty() || p.len() > 3 || !p.chars().all(|c| c.is_ascii_digit()))
    {
        return Err(bad());
    }
    let m: u32 = parts[1].parse().map_err(|_| bad())?;
    let sec: u32 = parts[2].parse().map_err(|_| bad())?;
    if m >= 60 || sec >= 60 || parts[1].len() != 2 || parts[2].len() != 2 {
        return Err(bad());
    }
    if s.trim_start_matches(['0', ':', '-']).is_empty() {
        bail!("--time `{s}`: must be longer than zero");
    }
    Ok(())
}

/// `seconds` as `HH:MM:SS` (or `D-HH:MM:SS` beyond a day), rounded up to minutes.
pub fn format_time(seconds: f64) -> String {
    let m = (seconds.max(60.0) / 60.0).ceil() as u64;
    let (d, h, m) = (m / 1440, (m / 60) % 24, m % 60);
    if d > 0 {
        format!("{d}-{h:02}:{m:02}:00")
    } else {
        format!("{h:02}:{m:02}:00")
    }
}

/// Array tasks for `runs` runs: `requested` (default min(8, runs)), capped at
/// `runs` (a shard beyond the run count would be empty); the note says so.
pub fn shard_count(requested: Option<usize>, runs: usize) -> Result<(usize, Option<String>)> {
    let n = requested.unwrap_or_else(|| runs.min(8));
    if n == 0 {
        bail!("--array must be at least 1");
    }
    if n > runs {
        return Ok((
            runs.max(1),
            Some(format!(
                "note: --array {n} for {runs} runs: using {} array tasks (one run each)",
                runs.max(1)
            )),
        ));
    }
    Ok((n, None))
}

/// The default time limit per array task [s]: 3x the slowest shard's estimated
/// wall time plus 10 minutes. A shard runs its runs on `cpus` cores, but one run
/// uses one core: its wall time is at least its longest run's estimate, however
/// many CPUs it has. `items` are (key, estimated cost [s]); `shard_of` their
/// 1-based shards, of `n`.
pub fn default_time_s(items: &[(String, f64)], shard_of: &[usize], n: usize, cpus: usize) -> f64 {
    let mut load = vec![0.0f64; n];
    let mut longest = vec![0.0f64; n];
    for ((_, c), &k) in items.iter().zip(shard_of) {
        load[k - 1] += c;
        longest[k - 1] = longest[k - 1].max(*c);
    }
    let wall = load
        .iter()
        .zip(&longest)
        .map(|(l, m)| (l / cpus.max(1) as f64).max(*m))
        .fold(0.0, f64::max);
    3.0 * wall + 600.0
}

/// Single-quotes a word for bash.
pub fn sh_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@%".contains(c))
    {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', r#"'\''"#))
    }
}

fn q(p: &Path) -> String {
    sh_quote(&p.display().to_string())
}

impl SlurmJob {
    pub fn array_script_path(&self) -> PathBuf {
        self.dir.join("array.sbatch")
    }
    pub fn gather_script_path(&self) -> PathBuf {
        self.dir.join("gather.sbatch")
    }
    pub fn logs(&self) -> PathBuf {
        self.dir.join("logs")
    }

    fn common(&self, name: &str, cpus: usize) -> String {
        let mut s = String::from("#!/bin/bash\n");
        s.push_str(&format!("#SBATCH --job-name={}\n", sh_quote(name)));
        s.push_str("#SBATCH --ntasks=1\n");
        s.push_str(&format!("#SBATCH --cpus-per-task={cpus}\n"));
        s.push_str(&format!("#SBATCH --time={}\n", self.time));
        if let Some(p) = &self.partition {
            s.push_str(&format!("#SBATCH --partition={}\n", sh_quote(p)));
        }
        if let Some(m) = &self.mem {
            s.push_str(&format!("#SBATCH --mem={}\n", sh_quote(m)));
        }
        s.push_str(&format!("#SBATCH --chdir={}\n", q(&self.root)));
        s
    }

    fn command(&self) -> String {
        format!(
            "{} --root {} --out {} bench {}",
            q(&self.binary),
            q(&self.root),
            q(&self.out),
            sh_quote(&self.experiment)
        )
    }

    /// One shard per array task: `--shard $((SLURM_ARRAY_TASK_ID))/N`.
    pub fn array_script(&self) -> String {
        let mut s = self.common(&format!("ecoshift-{}", self.experiment), self.cpus_per_task);
        s.push_str(&format!("#SBATCH --array=1-{}\n", self.array));
        s.push_str(&format!(
            "#SBATCH --output={}\n",
            q(&self.logs().join("shard-%A_%a.out"))
        ));
        s.push_str(&format!(
            "# Generated by `ecoshift slurm {}`: shard K of {} per array task (K = SLURM_ARRAY_TASK_ID, 1-based).\n\
             # Resubmitting reruns only the runs without runs/<key>/summary.json (resume by key).\n",
            self.experiment, self.array
        ));
        s.push_str("set -euo pipefail\n");
        s.push_str(&format!("cd {}\n", q(&self.root)));
        s.push_str(&format!(
            "export POLARS_MAX_THREADS=\"${{SLURM_CPUS_PER_TASK:-{}}}\"\n",
            self.cpus_per_task
        ));
        s.push_str(&format!(
            "exec {} --shard \"$((SLURM_ARRAY_TASK_ID))/{}\" --jobs \"${{SLURM_CPUS_PER_TASK:-{}}}\"\n",
            self.command(),
            self.array,
            self.cpus_per_task
        ));
        s
    }

    /// Gathers the shards' runs into runs.*/cycles.* and writes the report; fails
    /// (naming the missing runs and their shards) if any run has no results.
    pub fn gather_script(&self) -> String {
        let mut s = self.common(&format!("ecoshift-{}-gather", self.experiment), 1);
        s.push_str(&format!(
            "#SBATCH --output={}\n",
            q(&self.logs().join("gather-%j.out"))
        ));
        s.push_str(&format!(
            "# Generated by `ecoshift slurm {}`: submitted with --dependency=afterok:<array job id>.\n",
            self.experiment
        ));
        s.push_str("set -euo pipefail\n");
        s.push_str(&format!("cd {}\n", q(&self.root)));
        s.push_str("export POLARS_MAX_THREADS=1\n");
        s.push_str(&format!("exec {} --gather\n", self.command()));
        s
    }

    /// Writes both scripts (and creates `logs/`, which Slurm does not create).
    pub fn write(&self) -> Result<()> {
        std::fs::create_dir_all(self.logs())
            .with_context(|| format!("creating {}", self.logs().display()))?;
        crate::table::write_atomic(&self.array_script_path(), self.array_script().as_bytes())?;
        crate::table::write_atomic(&self.gather_script_path(), self.gather_script().as_bytes())?;
        Ok(())
    }
}

/// The job id in `sbatch --parsable` output (`<id>` or `<id>;<cluster>`).
pub fn parse_job_id(stdout: &str) -> Result<String> {
    let id = stdout
        .lines()
        .map(str::trim)
        .rfind(|l| !l.is_empty())
        .and_then(|l| l.split(';').next())
        .unwrap_or("");
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        bail!(
            "sbatch --parsable printed `{}`, not a job id",
            stdout.trim()
        );
    }
    Ok(id.to_owned())
}

/// Runs `sbatch --parsable <args> <script>` and returns the job id.
pub fn sbatch(args: &[String], script: &Path) -> Result<String> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .map_err(|e| anyhow::anyhow!("cannot run sbatch ({e}); is Slurm installed and on PATH?"))?;
    if !out.status.success() {
        bail!(
            "sbatch {} {} failed ({}): {}",
            args.join(" "),
            script.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    parse_job_id(&String::from_utf8_lossy(&out.stdout))
}

/// Shards as a Slurm `--array` list, ranges compressed: [1,2,3,5] -> "1-3,5".
pub fn array_list(shards: &[usize]) -> String {
    let mut v = shards.to_vec();
    v.sort_unstable();
    v.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        parts.push(if i == j {
            v[i].to_string()
        } else {
            format!("{}-{}", v[i], v[j])
        });
        i = j + 1;
    }
    parts.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job(dir: &Path) -> SlurmJob {
        SlurmJob {
            experiment: "quick".into(),
            array: 4,
            partition: std::env::var("ECOSHIFT_SLURM_PARTITION").ok(),
            time: "00:10:00".into(),
            cpus_per_task: 1,
            mem: None,
            binary: PathBuf::from("/opt/eco shift/target/release/ecoshift"),
            root: PathBuf::from("/shared/ecoshift"),
            out: PathBuf::from("/shared/ecoshift"),
            dir: dir.to_owned(),
        }
    }

    #[test]
    fn array_script_has_the_directives_and_the_shard_command() {
        let j = job(Path::new("/shared/ecoshift/results/quick/slurm"));
        let s = j.array_script();
        assert!(s.starts_with("#!/bin/bash\n"));
        for want in [
            "#SBATCH --job-name=ecoshift-quick\n",
            "#SBATCH --array=1-4\n",
            "#SBATCH --ntasks=1\n",
            "#SBATCH --cpus-per-task=1\n",
            "#SBATCH --time=00:10:00\n",
            "#SBATCH --chdir=/shared/ecoshift\n",
            "#SBATCH --output=/shared/ecoshift/results/quick/slurm/logs/shard-%A_%a.out\n",
            "cd /shared/ecoshift\n",
            "exec '/opt/eco shift/target/release/ecoshift' --root /shared/ecoshift --out /shared/ecoshift bench quick --shard \"$((SLURM_ARRAY_TASK_ID))/4\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n",
        ] {
            assert!(s.contains(want), "missing {want:?} in\n{s}");
        }
        // Directives must precede the first command, or sbatch ignores them.
        let first_cmd = s.find("set -euo").unwrap();
        assert!(s.rfind("#SBATCH").unwrap() < first_cmd);
        let mut p = j.clone();
        p.partition = Some("compute".into());
        p.mem = Some("4G".into());
        let s = p.array_script();
        assert!(s.contains("#SBATCH --partition=compute\n") && s.contains("#SBATCH --mem=4G\n"));
        let g = j.gather_script();
        assert!(g.contains("#SBATCH --job-name=ecoshift-quick-gather\n"));
        assert!(!g.contains("--array"));
        assert!(g.contains("bench quick --gather\n"));
    }

    #[test]
    fn time_limits_and_job_ids_are_validated() {
        for ok in ["00:10:00", "12:00:00", "100:00:00", "2-04:00:00"] {
            validate_time(ok).unwrap();
        }
        for bad in [
            "10",
            "10:00",
            "00:60:00",
            "1:2:3",
            "x-01:00:00",
            "00:00:00",
            "",
        ] {
            assert!(validate_time(bad).is_err(), "{bad}");
        }
        assert_eq!(format_time(30.0), "00:01:00");
        assert_eq!(format_time(3601.0), "01:01:00");
        assert_eq!(format_time(90_000.0), "1-01:00:00");
        assert_eq!(parse_job_id("1234\n").unwrap(), "1234");
        assert_eq!(parse_job_id("77;cluster\n").unwrap(), "77");
        assert!(parse_job_id("sbatch: error").is_err());
        assert_eq!(array_list(&[5, 1, 2, 3]), "1-3,5");
        assert_eq!(array_list(&[4]), "4");
        assert_eq!(sh_quote("a'b"), r#"'a'\''b'"#);
    }

    #[test]
    fn the_array_is_capped_at_the_run_count() {
        assert_eq!(shard_count(Some(300), 213).unwrap().0, 213);
        assert!(shard_count(Some(300), 213)
            .unwrap()
            .1
            .unwrap()
            .contains("213"));
        assert_eq!(shard_count(Some(50), 213).unwrap(), (50, None));
        assert_eq!(shard_count(None, 213).unwrap(), (8, None));
        assert_eq!(shard_count(None, 3).unwrap(), (3, None));
        assert!(shard_count(Some(0), 3).is_err());
        let j = SlurmJob {
            array: shard_count(Some(300), 213).unwrap().0,
            ..job(Path::new("/tmp/x"))
        };
        assert!(j.array_script().contains("--array=1-213\n"));
    }

    #[test]
    fn the_time_limit_covers_the_longest_run_on_one_core() {
        // One 1084 s miqp run and 20 one-second runs in one shard on 64 CPUs:
        // at least 1084 s of wall time, however many CPUs.
        let mut items = vec![("miqp".to_owned(), 1084.0)];
        items.extend((0..20).map(|i| (format!("f{i}"), 1.0)));
        let shard_of = vec![1; items.len()];
        let t = default_time_s(&items, &shard_of, 1, 64);
        assert_eq!(t, 3.0 * 1084.0 + 600.0);
        assert_eq!(format_time(t), "01:05:00");
        // Many equal runs: the load over the CPUs decides.
        let items: Vec<_> = (0..100).map(|i| (format!("r{i}"), 10.0)).collect();
        let shard_of = vec![1; 100];
        assert_eq!(default_time_s(&items, &shard_of, 1, 4), 3.0 * 250.0 + 600.0);
    }

    /// `sbatch --test-only` on the generated scripts, where a Slurm controller
    /// answers (`.ci/checks/slurm.sh` runs this with ECOSHIFT_REQUIRE_SLURM=1
    /// while its one-node cluster is up); otherwise skipped with a note.
    #[test]
    fn generated_scripts_pass_sbatch_test_only() {
        let up = std::process::Command::new("scontrol")
            .arg("ping")
            .output()
            .is_ok_and(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).contains("UP"));
        if !up {
            assert!(
                std::env::var_os("ECOSHIFT_REQUIRE_SLURM").is_none(),
                "ECOSHIFT_REQUIRE_SLURM is set but no Slurm controller answers `scontrol ping`"
            );
            eprintln!("note: no Slurm controller (sbatch/scontrol ping); skipping sbatch --test-only (.ci/checks/slurm.sh covers it)");
            return;
        }
        let tmp = tempfile::Builder::new()
            .prefix("ecoshift-slurm-test-")
            .tempdir()
            .unwrap();
        let dir = tmp.path().to_path_buf();
        let mut j = job(&dir);
        j.root = dir.clone();
        j.out = dir.clone();
        j.binary = PathBuf::from("/bin/true");
        j.write().unwrap();
        for script in [j.array_script_path(), j.gather_script_path()] {
            let out = std::process::Command::new("sbatch")
                .arg("--test-only")
                .arg(&script)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(
                out.status.success() && err.contains("to start at"),
                "sbatch --test-only {}: {}\n{err}",
                script.display(),
                out.status
            );
            eprintln!("sbatch --test-only {}: {}", script.display(), err.trim());
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

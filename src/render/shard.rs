//! `--shard I/N` and `--shard auto`: which part of the frames this process renders, given on
//! the command line or read from the CI or farm job it runs in.
//!
//! | system | index variable (base) | count variable |
//! | --- | --- | --- |
//! | Slurm job arrays | `SLURM_ARRAY_TASK_ID` (from `SLURM_ARRAY_TASK_MIN`, stride `SLURM_ARRAY_TASK_STEP`, default 1) | `SLURM_ARRAY_TASK_COUNT` |
//! | GitLab CI `parallel:` | `CI_NODE_INDEX` (1) | `CI_NODE_TOTAL` |
//! | CircleCI `parallelism` | `CIRCLE_NODE_INDEX` (0) | `CIRCLE_NODE_TOTAL` |
//! | Buildkite `parallelism` | `BUILDKITE_PARALLEL_JOB` (0) | `BUILDKITE_PARALLEL_JOB_COUNT` |
//! | Kubernetes indexed Jobs | `JOB_COMPLETION_INDEX` (0) | `--shard-count N` (the Job's `completions`) |
//!
//! The Slurm index is `(ID − MIN) / STEP`, so `--array=1-7:2` (IDs 1, 3, 5, 7) is 4 shards.

use super::frames::ShardPart;

/// The systems `--shard auto` knows, in the order they are listed in errors.
pub const SHARD_SYSTEMS: &str = "Slurm (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, \
SLURM_ARRAY_TASK_COUNT), GitLab (CI_NODE_INDEX, CI_NODE_TOTAL), CircleCI (CIRCLE_NODE_INDEX, \
CIRCLE_NODE_TOTAL), Buildkite (BUILDKITE_PARALLEL_JOB, BUILDKITE_PARALLEL_JOB_COUNT), \
Kubernetes (JOB_COMPLETION_INDEX with --shard-count N)";

/// A bad `--shard`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not `I/N` nor `auto`.
    #[error("--shard `{0}`: use I/N with 1 ≤ I ≤ N (e.g. 2/4 for the second of four) or auto")]
    Syntax(String),
    /// `I` outside `1..=N`.
    #[error("--shard {index}/{count}: the index is out of range; it goes from 1 to {count}")]
    OutOfRange {
        /// The index given.
        index: u64,
        /// The count given.
        count: u64,
    },
    /// `auto` outside any known job.
    #[error("--shard auto: none of the job environments is set; it reads {SHARD_SYSTEMS}. Outside such a job, give --shard I/N")]
    NoEnvironment,
    /// `auto` with the variables of several systems set (their names).
    #[error("--shard auto: {0} are all set; give --shard I/N to say which to follow")]
    Ambiguous(String),
    /// A variable that is not a whole number.
    #[error("--shard auto ({system}): {var} is {value:?}, not a whole number ≥ 0")]
    BadVar {
        /// The system.
        system: &'static str,
        /// The variable.
        var: &'static str,
        /// Its value.
        value: String,
    },
    /// An index variable without its count.
    #[error("--shard auto ({system}): {var} is set but {missing} is not")]
    Missing {
        /// The system.
        system: &'static str,
        /// The variable that is set.
        var: &'static str,
        /// The one that is not.
        missing: &'static str,
    },
    /// An index from the environment outside `0..count`.
    #[error(
        "--shard auto ({system}): index {index} is out of range for {count} shards ({detail})"
    )]
    EnvOutOfRange {
        /// The system.
        system: &'static str,
        /// The 0-based index computed (−1 when a Slurm ID is off the array's step).
        index: i128,
        /// The count.
        count: u64,
        /// The variables it came from.
        detail: String,
    },
    /// Kubernetes without `--shard-count`.
    #[error("--shard auto (Kubernetes): JOB_COMPLETION_INDEX is set; give the Job's completions as --shard-count N")]
    NeedCount,
    /// `--shard-count` different from the system's count.
    #[error("--shard-count {given} conflicts with {system}'s count {found}: leave --shard-count out or make them agree")]
    CountConflict {
        /// The system.
        system: &'static str,
        /// `--shard-count`.
        given: u64,
        /// The system's count.
        found: u64,
    },
    /// `--shard-count` without `--shard auto`.
    #[error("--shard-count goes with --shard auto only; with --shard I/N the count is N")]
    CountWithoutAuto,
}

/// `--shard` as written: `auto` or `I/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardArg {
    /// `auto`: from the job's environment.
    Auto,
    /// `I/N`.
    Part(ShardPart),
}

impl std::str::FromStr for ShardArg {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Self, ShardError> {
        let s = s.trim();
        if s.eq_ignore_ascii_case("auto") {
            return Ok(ShardArg::Auto);
        }
        let bad = || ShardError::Syntax(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 {
            return Err(bad());
        }
        if index == 0 || index > count {
            return Err(ShardError::OutOfRange { index, count });
        }
        Ok(ShardArg::Part(ShardPart { index, count }))
    }
}

/// Where a shard came from, for the summary and `--json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResolvedShard {
    /// The part.
    pub part: ShardPart,
    /// `"command line"`, `"Slurm"`, `"GitLab"`, …
    pub source: &'static str,
}

/// The shard of `arg` (with `--shard-count`), reading job variables through `env`.
pub fn resolve_shard(
    arg: Option<ShardArg>,
    shard_count: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Option<ResolvedShard>, ShardError> {
    match arg {
        None if shard_count.is_some() => Err(ShardError::CountWithoutAuto),
        None => Ok(None),
        Some(ShardArg::Part(_)) if shard_count.is_some() => Err(ShardError::CountWithoutAuto),
        Some(ShardArg::Part(part)) => Ok(Some(ResolvedShard {
            part,
            source: "command line",
        })),
        Some(ShardArg::Auto) => shard_from_env(shard_count, env).map(Some),
    }
}

/// One system's variables, found set.
struct Found {
    system: &'static str,
    /// 0-based index (may be out of range, checked later) and count.
    index: i128,
    count: u64,
    detail: String,
}

fn var(
    env: &dyn Fn(&str) -> Option<String>,
    system: &'static str,
    name: &'static str,
) -> Result<Option<u64>, ShardError> {
    match env(name) {
        None => Ok(None),
        Some(v) if v.trim().is_empty() => Ok(None),
        Some(v) => v
            .trim()
            .parse::<u64>()
            .map(Some)
            .map_err(|_| ShardError::BadVar {
                system,
                var: name,
                value: v,
            }),
    }
}

fn need(
    v: Option<u64>,
    system: &'static str,
    var: &'static str,
    missing: &'static str,
) -> Result<u64, ShardError> {
    v.ok_or(ShardError::Missing {
        system,
        var,
        missing,
    })
}

/// Reads every system's variables; exactly one system must be set.
fn shard_from_env(
    shard_count: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<ResolvedShard, ShardError> {
    let mut found: Vec<Found> = Vec::new();
    // Slurm.
    if let Some(id) = var(env, "Slurm", "SLURM_ARRAY_TASK_ID")? {
        let min = var(env, "Slurm", "SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = var(env, "Slurm", "SLURM_ARRAY_TASK_STEP")?
            .unwrap_or(1)
            .max(1);
        let count = need(
            var(env, "Slurm", "SLURM_ARRAY_TASK_COUNT")?,
            "Slurm",
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_COUNT",
        )?;
        let off = i128::from(id) - i128::from(min);
        let index = if off % i128::from(step) == 0 {
            off / i128::from(step)
        } else {
            -1
        };
        found.push(Found {
            system: "Slurm",
            index,
            count,
            detail: format!("SLURM_ARRAY_TASK_ID={id}, MIN={min}, STEP={step}"),
        });
    }
    // The three CI systems: (system, index var, its base, count var).
    for (system, ivar, base, nvar) in [
        ("GitLab", "CI_NODE_INDEX", 1, "CI_NODE_TOTAL"),
        ("CircleCI", "CIRCLE_NODE_INDEX", 0, "CIRCLE_NODE_TOTAL"),
        (
            "Buildkite",
            "BUILDKITE_PARALLEL_JOB",
            0,
            "BUILDKITE_PARALLEL_JOB_COUNT",
        ),
    ] {
        if let Some(i) = var(env, system, ivar)? {
            let count = need(var(env, system, nvar)?, system, ivar, nvar)?;
            found.push(Found {
                system,
                index: i128::from(i) - base,
                count,
                detail: format!("{ivar}={i} counts from {base}"),
            });
        }
    }
    // Kubernetes: the count is not in the environment.
    if let Some(i) = var(env, "Kubernetes", "JOB_COMPLETION_INDEX")? {
        let count = shard_count.ok_or(ShardError::NeedCount)?;
        found.push(Found {
            system: "Kubernetes",
            index: i128::from(i),
            count,
            detail: format!("JOB_COMPLETION_INDEX={i} counts from 0"),
        });
    }
    let f = match found.len() {
        0 => return Err(ShardError::NoEnvironment),
        1 => found.remove(0),
        _ => {
            let names: Vec<&str> = found.iter().map(|f| f.system).collect();
            return Err(ShardError::Ambiguous(names.join(", ")));
        }
    };
    if let Some(given) = shard_count {
        if given != f.count {
            return Err(ShardError::CountConflict {
                system: f.system,
                given,
                found: f.count,
            });
        }
    }
    if f.count == 0 || f.index < 0 || f.index >= i128::from(f.count) {
        return Err(ShardError::EnvOutOfRange {
            system: f.system,
            index: f.index,
            count: f.count,
            detail: f.detail,
        });
    }
    Ok(ResolvedShard {
        part: ShardPart {
            index: f.index as u64 + 1,
            count: f.count,
        },
        source: f.system,
    })
}

#[cfg(test)]
#[path = "shard_tests.rs"]
mod tests;

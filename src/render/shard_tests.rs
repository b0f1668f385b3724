use std::collections::HashMap;

use super::*;

fn auto(vars: &[(&str, &str)], count: Option<u64>) -> Result<ShardPart, ShardError> {
    let map: HashMap<String, String> = vars
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    let env = move |k: &str| map.get(k).cloned();
    resolve_shard(Some(ShardArg::Auto), count, &env).map(|r| r.unwrap().part)
}

/// Variables as (name, value).
type Vars = &'static [(&'static str, &'static str)];

fn part(index: u64, count: u64) -> ShardPart {
    ShardPart { index, count }
}

#[test]
fn auto_reads_each_job_system() {
    // (variables, --shard-count, shard I/N)
    let table: &[(Vars, Option<u64>, ShardPart)] = &[
        (
            &[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
            part(1, 4),
        ),
        (
            &[
                ("SLURM_ARRAY_TASK_ID", "12"),
                ("SLURM_ARRAY_TASK_MIN", "10"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
            part(3, 4),
        ),
        (
            // --array=1-7:2 → IDs 1, 3, 5, 7
            &[
                ("SLURM_ARRAY_TASK_ID", "5"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
            part(3, 4),
        ),
        (
            &[("CI_NODE_INDEX", "1"), ("CI_NODE_TOTAL", "3")],
            None,
            part(1, 3),
        ),
        (
            &[("CI_NODE_INDEX", "3"), ("CI_NODE_TOTAL", "3")],
            None,
            part(3, 3),
        ),
        (
            &[("CIRCLE_NODE_INDEX", "0"), ("CIRCLE_NODE_TOTAL", "2")],
            None,
            part(1, 2),
        ),
        (
            &[
                ("BUILDKITE_PARALLEL_JOB", "4"),
                ("BUILDKITE_PARALLEL_JOB_COUNT", "5"),
            ],
            None,
            part(5, 5),
        ),
        (&[("JOB_COMPLETION_INDEX", "2")], Some(8), part(3, 8)),
        // A count that agrees is fine.
        (
            &[("CI_NODE_INDEX", "2"), ("CI_NODE_TOTAL", "3")],
            Some(3),
            part(2, 3),
        ),
        // Unrelated and empty variables are ignored.
        (
            &[
                ("CI_NODE_INDEX", ""),
                ("CIRCLE_NODE_INDEX", "1"),
                ("CIRCLE_NODE_TOTAL", "2"),
            ],
            None,
            part(2, 2),
        ),
    ];
    for (vars, count, want) in table {
        assert_eq!(auto(vars, *count), Ok(*want), "{vars:?}");
    }
}

#[test]
fn auto_refuses_what_it_cannot_read() {
    let no = auto(&[("HOME", "/root")], None).unwrap_err();
    assert_eq!(no, ShardError::NoEnvironment);
    for name in [
        "SLURM_ARRAY_TASK_ID",
        "CI_NODE_INDEX",
        "CIRCLE_NODE_INDEX",
        "BUILDKITE_PARALLEL_JOB",
        "JOB_COMPLETION_INDEX",
    ] {
        assert!(no.to_string().contains(name), "{name}");
    }
    let cases: &[(Vars, Option<u64>)] = &[
        (&[("CI_NODE_INDEX", "0"), ("CI_NODE_TOTAL", "3")], None), // GitLab counts from 1
        (&[("CI_NODE_INDEX", "4"), ("CI_NODE_TOTAL", "3")], None),
        (
            &[("CIRCLE_NODE_INDEX", "2"), ("CIRCLE_NODE_TOTAL", "2")],
            None,
        ),
        (
            &[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_STEP", "2"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ],
            None,
        ),
        (&[("JOB_COMPLETION_INDEX", "8")], Some(8)),
    ];
    for (vars, count) in cases {
        assert!(
            matches!(auto(vars, *count), Err(ShardError::EnvOutOfRange { .. })),
            "{vars:?}"
        );
    }
    assert_eq!(
        auto(&[("JOB_COMPLETION_INDEX", "1")], None),
        Err(ShardError::NeedCount)
    );
    assert!(matches!(
        auto(&[("CI_NODE_INDEX", "1")], None),
        Err(ShardError::Missing { .. })
    ));
    assert!(matches!(
        auto(&[("CI_NODE_INDEX", "x"), ("CI_NODE_TOTAL", "2")], None),
        Err(ShardError::BadVar { .. })
    ));
    assert!(matches!(
        auto(&[("CI_NODE_INDEX", "1"), ("CI_NODE_TOTAL", "2")], Some(3)),
        Err(ShardError::CountConflict { .. })
    ));
    assert!(matches!(
        auto(
            &[
                ("CI_NODE_INDEX", "1"),
                ("CI_NODE_TOTAL", "2"),
                ("BUILDKITE_PARALLEL_JOB", "0"),
                ("BUILDKITE_PARALLEL_JOB_COUNT", "2"),
            ],
            None
        ),
        Err(ShardError::Ambiguous(_))
    ));
}

#[test]
fn explicit_shards_parse_and_conflicting_forms_are_refused() {
    assert_eq!("2/3".parse::<ShardArg>(), Ok(ShardArg::Part(part(2, 3))));
    assert_eq!("auto".parse::<ShardArg>(), Ok(ShardArg::Auto));
    assert_eq!(
        "4/3".parse::<ShardArg>(),
        Err(ShardError::OutOfRange { index: 4, count: 3 })
    );
    assert!(matches!(
        "0/3".parse::<ShardArg>(),
        Err(ShardError::OutOfRange { .. })
    ));
    for bad in ["1/0", "a/b", "3", ""] {
        assert!(
            matches!(bad.parse::<ShardArg>(), Err(ShardError::Syntax(_))),
            "{bad}"
        );
    }
    let env = |_: &str| None;
    assert_eq!(
        resolve_shard(Some(ShardArg::Part(part(1, 2))), Some(2), &env),
        Err(ShardError::CountWithoutAuto)
    );
    assert_eq!(
        resolve_shard(None, Some(2), &env),
        Err(ShardError::CountWithoutAuto)
    );
    assert_eq!(resolve_shard(None, None, &env), Ok(None));
}

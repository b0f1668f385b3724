use std::collections::BTreeSet;

use proptest::prelude::*;

use super::*;

fn frames(list: &str, total: u64) -> Result<Vec<u64>, FrameError> {
    list.parse::<FrameList>()?.resolve(total, false)
}

#[test]
fn every_farm_syntax_names_the_frames_it_documents() {
    // (list, frames of a 30-frame scene)
    let table: &[(&str, Vec<u64>)] = &[
        ("7", vec![7]),
        ("1-4", vec![1, 2, 3, 4]),
        ("1-3,5,7-9", vec![1, 2, 3, 5, 7, 8, 9]),
        ("1-9:2", vec![1, 3, 5, 7, 9]),
        ("1-10:3", vec![1, 4, 7, 10]),
        ("1-10x4", vec![1, 5, 9]),
        ("2..5", vec![2, 3, 4]),
        ("2..=5", vec![2, 3, 4, 5]),
        ("..3", vec![0, 1, 2]),
        ("..=2", vec![0, 1, 2]),
        ("27..", vec![27, 28, 29]),
        ("0..30:10", vec![0, 10, 20]),
        // Overlaps merge, order does not matter, spaces are allowed.
        ("5-8, 1-6", vec![1, 2, 3, 4, 5, 6, 7, 8]),
        ("3,3,3", vec![3]),
        ("0-6:2,0-6:3", vec![0, 2, 3, 4, 6]),
        ("29-29", vec![29]),
    ];
    for (list, want) in table {
        assert_eq!(&frames(list, 30).unwrap(), want, "{list}");
    }
}

#[test]
fn malformed_lists_name_the_bad_token() {
    for (list, token) in [
        ("1-3,a,5", "a"),
        ("1--3", "1--3"),
        ("-3", "-3"),
        ("1-3:", "1-3:"),
        ("1-3x-1", "1-3x-1"),
        ("5:2", "5:2"),
        ("1.5", "1.5"),
        ("1-2-3", "1-2-3"),
    ] {
        let err = frames(list, 30).unwrap_err();
        assert_eq!(
            err,
            FrameError::Token {
                list: list.into(),
                token: token.into()
            },
            "{list}"
        );
        assert!(err.to_string().contains(&format!("`{token}`")));
    }
    assert!(matches!(frames("5-2", 30), Err(FrameError::Empty { .. })));
    assert!(matches!(frames("5..5", 30), Err(FrameError::Empty { .. })));
    assert!(matches!(
        frames("1-5:0", 30),
        Err(FrameError::ZeroStep { .. })
    ));
    assert!(matches!(frames(" , ", 30), Err(FrameError::Nothing { .. })));
}

#[test]
fn past_the_end_is_an_error_unless_clamped() {
    let l: FrameList = "0-9,25-40x5".parse().unwrap();
    match l.resolve(30, false) {
        Err(FrameError::PastEnd {
            token,
            frame,
            total,
            ..
        }) => assert_eq!((token.as_str(), frame, total), ("25-40x5", 40, 30)),
        other => panic!("{other:?}"),
    }
    let c = l.resolve(30, true).unwrap();
    assert_eq!(&c[8..], &[8, 9, 25]);
    // A chunk wholly past the end is dropped; a list of nothing but such chunks is an error.
    let l: FrameList = "0-3,40-50".parse().unwrap();
    assert_eq!(l.resolve(30, true).unwrap(), vec![0, 1, 2, 3]);
    let l: FrameList = "40-50".parse().unwrap();
    assert!(matches!(
        l.resolve(30, true),
        Err(FrameError::NothingLeft { .. })
    ));
    assert!(matches!(
        frames("0-99999999999", 100_000_000_000),
        Err(FrameError::TooMany { .. })
    ));
}

#[test]
fn shards_partition_any_list() {
    let list: Vec<u64> = frames("0-10,20-30:3,50", 60).unwrap();
    for n in 1..=6u64 {
        for layout in [ShardLayout::Interleaved, ShardLayout::Contiguous] {
            let parts: Vec<Vec<u64>> = (1..=n)
                .map(|index| ShardPart { index, count: n }.select(&list, layout))
                .collect();
            let mut all: Vec<u64> = parts.concat();
            if layout == ShardLayout::Contiguous {
                // In order: concatenating the chunks gives the list back.
                assert_eq!(all, list, "{n}");
                let lens: Vec<usize> = parts.iter().map(Vec::len).collect();
                let (lo, hi) = (lens.iter().min().unwrap(), lens.iter().max().unwrap());
                assert!(hi - lo <= 1, "{lens:?}");
                assert!(lens.windows(2).all(|w| w[0] >= w[1]), "{lens:?}");
            } else {
                for (i, p) in parts.iter().enumerate() {
                    assert_eq!(p.first(), list.get(i), "{n}");
                }
            }
            all.sort_unstable();
            assert_eq!(all, list, "{n} {layout:?}");
        }
    }
}

/// An item as text and the set of frames it stands for, below `total`.
fn item() -> impl Strategy<Value = (String, BTreeSet<u64>)> {
    (0u64..40, 0u64..15, 1u64..5, 0u8..5).prop_map(|(a, len, step, form)| {
        let b = a + len;
        let set = |end_incl: u64, step: u64| -> BTreeSet<u64> {
            (a..=end_incl).step_by(step as usize).collect()
        };
        match form {
            0 => (format!("{a}"), BTreeSet::from([a])),
            1 => (format!("{a}-{b}"), set(b, 1)),
            2 => (format!("{a}-{b}:{step}"), set(b, step)),
            3 => (format!("{a}-{b}x{step}"), set(b, step)),
            _ => (format!("{a}..={b}"), set(b, 1)),
        }
    })
}

proptest! {
    /// A list, merged, is the union of the sets of its parts; sorted, without repeats.
    #[test]
    fn a_merged_list_is_the_union_of_its_parts(items in prop::collection::vec(item(), 1..6)) {
        let text: Vec<&str> = items.iter().map(|(t, _)| t.as_str()).collect();
        let text = text.join(",");
        let want: BTreeSet<u64> = items.iter().flat_map(|(_, s)| s.iter().copied()).collect();
        let got = frames(&text, 100).unwrap();
        prop_assert!(got.windows(2).all(|w| w[0] < w[1]));
        prop_assert_eq!(got.into_iter().collect::<BTreeSet<u64>>(), want);
    }
}

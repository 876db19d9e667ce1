//! Masks of the points at rest in a pass over a block: which to skip, and the
//! smallest range that holds the others.

use std::ops::Range;

/// The first k of `from..end` whose mask is not `value` (`end` if none),
/// comparing eight points at a time while it can.
#[inline(always)]
fn skip(rest: &[u8], from: usize, end: usize, value: u8) -> usize {
    let eight = u64::from_ne_bytes([value; 8]);
    let mut k = from;
    while k + 8 <= end {
        let chunk: [u8; 8] = rest[k..k + 8].try_into().expect("eight");
        if u64::from_ne_bytes(chunk) != eight {
            break;
        }
        k += 8;
    }
    while k < end && rest[k] == value {
        k += 1;
    }
    k
}

/// The runs of consecutive points of `range` with `rest[k] == 0`, in order;
/// where `whole`, `range` itself, points at rest included, as one run. A
/// model's pass over a run is a plain loop over a dense range, which the
/// compiler vectorises, whichever of the two gives the runs.
#[inline(always)]
pub(super) fn moving_runs(
    rest: &[u8],
    range: Range<usize>,
    whole: bool,
) -> impl Iterator<Item = Range<usize>> + '_ {
    let (mut next, end) = (range.start, range.end);
    std::iter::from_fn(move || {
        if whole {
            let run = next..end;
            next = end;
            return Some(run).filter(|run| !run.is_empty());
        }
        let start = skip(rest, next, end, 1);
        if start == end {
            return None;
        }
        next = skip(rest, start, end, 0);
        Some(start..next)
    })
}

/// Mask bytes compared at once where [`moving_range`] skips points at rest.
const WIDE: usize = 64;

/// The smallest range that holds every k with `rest[k] == 0` (empty at 0 if
/// none). From each end it skips [`WIDE`] points at rest at a time (a block
/// is mostly at rest), then looks point by point.
pub(super) fn moving_range(rest: &[u8]) -> Range<usize> {
    let wide_at_rest = |c: &&[u8; WIDE]| **c == [1; WIDE];
    let is_moving = |&r: &u8| r == 0;
    let ahead = WIDE * rest.as_chunks().0.iter().take_while(wide_at_rest).count();
    let Some(first) = rest[ahead..].iter().position(is_moving) else {
        return 0..0;
    };
    let behind = WIDE
        * rest
            .as_rchunks()
            .1
            .iter()
            .rev()
            .take_while(wide_at_rest)
            .count();
    // The first moving point lies before the chunks at rest at the end.
    let last = rest[..rest.len() - behind]
        .iter()
        .rposition(is_moving)
        .unwrap_or(ahead + first);
    ahead + first..last + 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Masks of up to six 64-point chunks, with up to four moving points
        /// anywhere: in whole chunks, in the remainder at either end, none.
        #[test]
        fn the_moving_range_spans_the_first_to_the_last_moving_point(
            len in 0usize..400,
            moving in proptest::collection::vec(0usize..400, 0..5),
        ) {
            let mut rest = vec![1u8; len];
            for &k in moving.iter().filter(|&&k| k < len) {
                rest[k] = 0;
            }
            let first = rest.iter().position(|&r| r == 0);
            let last = rest.iter().rposition(|&r| r == 0);
            let want = match (first, last) {
                (Some(a), Some(b)) => a..b + 1,
                _ => 0..0,
            };
            prop_assert_eq!(moving_range(&rest), want);
        }

        /// The runs are the maximal runs of moving points, in order, and
        /// together every moving point of the range; whole, the range. Masks
        /// of runs of up to 20 points, moving or at rest, cut anywhere.
        #[test]
        fn the_moving_runs_are_the_maximal_runs_of_moving_points(
            segments in proptest::collection::vec((any::<bool>(), 1usize..20), 0..12),
            from in 0usize..240,
            to in 0usize..240,
        ) {
            let rest: Vec<u8> = segments
                .iter()
                .flat_map(|&(moving, len)| std::iter::repeat_n(u8::from(!moving), len))
                .collect();
            let (from, to) = (from.min(rest.len()), to.min(rest.len()));
            let range = from.min(to)..from.max(to);
            let mut want: Vec<std::ops::Range<usize>> = Vec::new();
            for k in range.clone().filter(|&k| rest[k] == 0) {
                match want.last_mut() {
                    Some(run) if run.end == k => run.end = k + 1,
                    _ => want.push(k..k + 1),
                }
            }
            let runs: Vec<_> = moving_runs(&rest, range.clone(), false).collect();
            prop_assert_eq!(runs, want);
            let whole: Vec<_> = moving_runs(&rest, range.clone(), true).collect();
            let expected = if range.is_empty() { vec![] } else { vec![range] };
            prop_assert_eq!(whole, expected);
        }
    }
}

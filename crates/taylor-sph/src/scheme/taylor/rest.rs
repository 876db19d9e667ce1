//! Masks of the points at rest in a pass over a block: which to skip, and the
//! smallest range that holds the others.

use std::ops::Range;

/// Whether a chunk of up to eight points of a mask of `Scratch::rest` is
/// all at rest; eight at a time for a whole chunk.
#[inline(always)]
fn all_at_rest(chunk: &[u8]) -> bool {
    match <[u8; 8]>::try_from(chunk) {
        Ok(eight) => u64::from_ne_bytes(eight) == u64::from_ne_bytes([1; 8]),
        Err(_) => chunk.iter().all(|&r| r == 1),
    }
}

/// Every k of `range` with `rest[k] == 0`, in order, skipping eight points at
/// rest at a time: a loop over them is a plain loop, its body inlined.
#[inline(always)]
pub(super) fn moving_points(rest: &[u8], range: Range<usize>) -> impl Iterator<Item = usize> + '_ {
    let start = range.start;
    rest[range]
        .chunks(8)
        .enumerate()
        .filter(|(_, chunk)| !all_at_rest(chunk))
        .flat_map(move |(c, chunk)| {
            chunk
                .iter()
                .enumerate()
                .filter(|(_, &r)| r == 0)
                .map(move |(j, _)| start + 8 * c + j)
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
    }
}

//! e^x - 1 on the half-line x <= 0, for the damage law (eq. 9), in straight
//! arithmetic that a loop over points vectorises.
//!
//! The algorithm is fdlibm's `expm1` (Sun Microsystems, 1993) as the GNU C
//! library builds it for processors with FMA (`__expm1_fma`, glibc 2.36): the
//! same constants, the same argument reduction x = k ln2 + r, the same
//! rational approximation on [-ln2/2, ln2/2], and the same fused
//! multiply-adds where that build has them. `f64::mul_add` rounds once, as the
//! FMA instruction does, on every processor (without FMA it is the C
//! library's correctly rounded `fma`), so the result is the bits of that
//! build on every machine: `exp_m1_is_the_bits_of_the_c_library` checks them
//! on this machine's library, and every 1D result pinned by the golden test
//! was recorded with it.
//!
//! Each branch of the C code becomes a value computed at every point and a
//! select, so that the compiler can take four points in one register; the
//! branches for x > 0 are left out.

/// The high word of ln 2, with 21 trailing zero bits (k ln2_hi is exact).
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// ln 2 - ln2_hi.
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
/// 1 / ln 2.
const INV_LN2: f64 = f64::from_bits(0x3ff7_1547_652b_82fe);
/// The coefficients of the rational approximation R1(r²/2) (fdlibm's Q1-Q5).
const Q: [f64; 5] = [
    f64::from_bits(0xbfa1_1111_1111_10f4),
    f64::from_bits(0x3f5a_01a0_19fe_5585),
    f64::from_bits(0xbf14_ce19_9eaa_dbb7),
    f64::from_bits(0x3ed0_cfca_86e6_5239),
    f64::from_bits(0xbe8a_fdb7_6e09_c32d),
];
/// 1.5 2^52: t + this has the integer t in its low mantissa bits.
const INTEGER_BITS: f64 = 6_755_399_441_055_744.0;

/// The smallest double whose high word exceeds `high`: |x| < this is the C
/// code's test `(high word of |x|) <= high`.
const fn above(high: u64) -> f64 {
    f64::from_bits((high + 1) << 32)
}

/// e^x - 1 for x <= 0 (and NaN for NaN), to the bit of the C library's
/// `expm1` built with FMA: -1 below -56 ln2, x itself for |x| < 2^-54. For
/// x > 0 the value is not e^x - 1: callers select it away.
#[inline(always)]
pub(crate) fn exp_m1_nonpositive(x: f64) -> f64 {
    exp_m1_of::<false>(x)
}

/// [`exp_m1_nonpositive`] of an x in the C code's first range, |x| < ln2 / 2
/// ([`is_short`]), or NaN: the same operations, but those of the other
/// ranges.
#[inline(always)]
pub(crate) fn exp_m1_short(x: f64) -> f64 {
    exp_m1_of::<true>(x)
}

/// Whether x is in the first range of the C code, |x| < ln2 / 2, where
/// k = 0 and [`exp_m1_short`] gives the bits of [`exp_m1_nonpositive`].
/// False for NaN.
#[inline(always)]
pub(crate) fn is_short(x: f64) -> bool {
    x.abs() < above(0x3fd6_2e42)
}

/// e^x - 1 as [`exp_m1_nonpositive`] says; where `SHORT`, for x in the first
/// range only ([`is_short`]): k = 0, and the other ranges are left out.
#[inline(always)]
fn exp_m1_of<const SHORT: bool>(x: f64) -> f64 {
    let magnitude = x.abs();
    // x = k ln2 + r with |r| <= ln2 / 2: k = 0, -1, or x / ln2 - 1/2 rounded
    // towards zero (the C code converts to an integer), as the float t.
    let t = if SHORT || is_short(x) {
        0.0
    } else if magnitude < above(0x3ff0_a2b1) {
        -1.0
    } else {
        (x * INV_LN2 + -0.5).trunc()
    };
    let hi = (-t).mul_add(LN2_HI, x);
    let lo = t * LN2_LO;
    let r = hi - lo;
    // The rounding error of r, which the result corrects for.
    let c = (hi - r) - lo;
    // R1 = 1 + Q1 z + ... + Q5 z^5 with z = r²/2, in Estrin's form as glibc.
    let half_r = r * 0.5;
    let z = r * half_r;
    let (z2, low) = (z * z, z.mul_add(Q[0], 1.0));
    let (middle, high) = (z.mul_add(Q[2], Q[1]), z.mul_add(Q[4], Q[3]));
    let r1 = (z2 * z2).mul_add(high, z2.mul_add(middle, low));
    let s = (-r1).mul_add(half_r, 3.0);
    let e = (r1 - s) / (-r).mul_add(s, 6.0) * z;
    // k = 0: r - (r e - z).
    let reduced = r - e.mul_add(r, -z);
    let e = (e - c).mul_add(r, -c) - z;
    // k = -1: (r - e - 1) / 2.
    let minus_one = 0.5f64.mul_add(r - e, -0.5);
    // k <= -2: 2^k (1 - (e - r)) - 1, the scaling an addition to the exponent.
    let y = 1.0 - (e - r);
    let k = (t + INTEGER_BITS).to_bits() << 52;
    let scaled = f64::from_bits(y.to_bits().wrapping_add(k)) - 1.0;
    let value = if SHORT || t == 0.0 {
        reduced
    } else if t == -1.0 {
        minus_one
    } else {
        scaled
    };
    if magnitude < above(0x3c8f_ffff) {
        x
    } else if magnitude < above(0x4043_6879) || (SHORT && !x.is_nan()) {
        value
    } else if x.is_nan() {
        x + x
    } else {
        -1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The next state of a xorshift generator, and a number in [0, 1) from
    /// its top 53 bits.
    fn xorshift(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The result's bits, NaNs as one.
    fn bits(x: f64) -> u64 {
        if x.is_nan() {
            f64::NAN.to_bits()
        } else {
            x.to_bits()
        }
    }

    /// Every branch's edges, and 4e6 points spread over the exponents of
    /// the negative doubles, over [-45, 0] and over [-2, 0] (where k is 0,
    /// -1 and beyond): the bits of `f64::exp_m1`, the C library's function
    /// (glibc's FMA build on an x86-64 processor with FMA, as here).
    #[test]
    fn exp_m1_is_the_bits_of_the_c_library() {
        let edges = [
            0x3c8f_ffff,
            0x3c90_0000,
            0x3fd6_2e42,
            0x3fd6_2e43,
            0x3ff0_a2b1,
            0x3ff0_a2b2,
            0x4043_6879,
            0x4043_687a,
        ];
        let mut xs: Vec<f64> = vec![0.0, -0.0, -5e-324, -f64::MIN_POSITIVE, -709.0, -710.0];
        xs.extend([f64::MIN, f64::NEG_INFINITY, f64::NAN, -f64::NAN]);
        for high in edges {
            for low in [0, 1, 0x8000_0000, 0xffff_ffff] {
                xs.push(-f64::from_bits((high << 32) | low));
            }
        }
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        for i in 0..4_000_000u64 {
            let unit = xorshift(&mut state);
            xs.push(match i % 3 {
                0 => -f64::from_bits((state >> 12) | (((state % 1100) + 0x3a0) << 52)),
                1 => -45.0 * unit,
                _ => -2.0 * unit,
            });
        }
        for x in xs {
            let (ours, library) = (exp_m1_nonpositive(x), x.exp_m1());
            assert_eq!(
                bits(ours),
                bits(library),
                "x = {x:e}: {ours:e} against {library:e}"
            );
        }
    }

    /// The first range's edges and 1e6 points over it, both signs (x > 0
    /// is selected away by the callers, but must give the same value too).
    #[test]
    fn the_short_path_gives_the_bits_of_every_range_in_the_first() {
        let edge = -f64::from_bits(0x3fd6_2e42_ffff_ffff);
        assert!(is_short(edge) && !is_short(edge.next_down()) && !is_short(f64::NAN));
        let mut xs = vec![0.0, -0.0, -5e-324, edge, -1e-17, -6e-17];
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        for _ in 0..1_000_000u64 {
            let unit = xorshift(&mut state);
            xs.push(edge * unit);
            xs.push(-edge * unit);
            xs.push(-f64::from_bits(
                (state >> 12) | (((state % 0x3fd) + 1) << 52),
            ));
        }
        xs.extend([f64::NAN, -f64::NAN]);
        for x in xs.into_iter().filter(|&x| is_short(x) || x.is_nan()) {
            assert_eq!(
                exp_m1_short(x).to_bits(),
                exp_m1_nonpositive(x).to_bits(),
                "x = {x:e}"
            );
        }
    }

    #[test]
    fn exp_m1_keeps_the_sign_of_zero_and_saturates_at_minus_one() {
        assert_eq!(exp_m1_nonpositive(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(exp_m1_nonpositive(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(exp_m1_nonpositive(-40.0), -1.0);
        assert_eq!(exp_m1_nonpositive(f64::NEG_INFINITY), -1.0);
        assert!(exp_m1_nonpositive(f64::NAN).is_nan());
        // e^-1 - 1 to within an ulp of the value in the C99 tables.
        let value = exp_m1_nonpositive(-1.0);
        assert!((value - -0.632_120_558_828_557_7).abs() <= f64::EPSILON * 0.64);
    }
}

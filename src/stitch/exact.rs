//! Stand-ins for `f64::rem_euclid` and `f64::round` that give the same bits on every input
//! and are cheap on the ones the stitching meets. Both are library calls on this target (no
//! SSE4.1 rounding): `rem_euclid` is an `fmod` of some 50 instructions, called for every
//! resampled point and every nearest-point refinement, where the number is nearly always
//! already in `0..n` or in `n..2n`.

/// `x.rem_euclid(n)`, bit for bit, for `n > 0`. On `0 <= x < n` it is `x`; on `n <= x < 2n`
/// it is `x − n`, which is exact there (Sterbenz: `n ≤ x ≤ 2n`), as the remainder `fmod`
/// computes is; anything else goes to `rem_euclid` itself.
#[inline]
pub(crate) fn rem_euclid(x: f64, n: f64) -> f64 {
    if x >= 0.0 && x < n {
        x
    } else if x >= n && x < n + n {
        x - n
    } else {
        x.rem_euclid(n)
    }
}

/// `x.round()` (half away from zero), bit for bit. Below 2⁵² in magnitude: the truncation
/// `x as i64` is exact, so is the fraction `x − t`, and the result keeps `x`'s sign (a
/// rounded zero included); larger numbers are whole already, and are left to `round`
/// with NaN.
#[inline]
pub(crate) fn round(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        let f = x - t;
        let r = if f >= 0.5 {
            t + 1.0
        } else if f <= -0.5 {
            t - 1.0
        } else {
            t
        };
        r.copysign(x)
    } else {
        x.round()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Numbers round the edges the shortcuts turn on, and a reproducible spread.
    fn samples(n: f64) -> Vec<f64> {
        let mut out = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.5,
            -1.5,
            2.5,
            0.49999999999999994,
            -0.49999999999999994,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            9e15,
            1e300,
            -1e300,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
        ];
        for base in [0.0, n, 2.0 * n, -n, 3.0 * n] {
            let mut v = base;
            for _ in 0..4 {
                v = v.next_down();
            }
            for _ in 0..9 {
                out.push(v);
                v = v.next_up();
            }
        }
        let mut z = 12345u64;
        for _ in 0..20_000 {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (z >> 11) as f64 / (1u64 << 53) as f64;
            out.push((u * 4.0 - 1.5) * n);
            out.push((u - 0.5) * 40.0);
            out.push(f64::from_bits(z));
        }
        out
    }

    #[test]
    fn rem_euclid_is_the_library_s() {
        for n in [
            1.0,
            3.0,
            7.25,
            96.0,
            0.1,
            1e-300,
            123_456.789,
            1e308,
            f64::MAX,
        ] {
            for x in samples(n) {
                assert_eq!(
                    rem_euclid(x, n).to_bits(),
                    x.rem_euclid(n).to_bits(),
                    "{x} mod {n}"
                );
            }
        }
    }

    #[test]
    fn round_is_the_library_s() {
        for x in samples(10.0) {
            assert_eq!(round(x).to_bits(), x.round().to_bits(), "{x}");
        }
    }
}

//! The periodic forcing of the gear model (model §9) — the mesh stiffness k̄(θ), the
//! friction excitation ḡ(θ) and the transmission-error phase cos θ, sin θ, all at θ = Ωτ — as
//! a table over one mesh period, made once per model: each of `intervals` equal pieces of
//! [0, 2π) holds the degree-11 Taylor polynomial of the four functions about its midpoint,
//! computed from the Fourier series exactly. An evaluation is an argument reduction and one
//! polynomial (Estrin's scheme, four functions side by side) whatever the number of harmonics,
//! where the series costs a `sin_cos` and a recurrence step per harmonic; this is what every
//! right-hand-side evaluation of [`super::model`] reads.
//!
//! The pieces are narrow enough that the truncated Taylor remainder of harmonic n,
//! (n w)¹²/12! with half-width w = π/intervals, stays below 1e-17 for the highest n
//! (n w ≤ 0.2): the table agrees with the series to round-off (test: 2e-15).

use std::f64::consts::{PI, TAU};

/// Degree of each piece's polynomial.
pub const DEGREE: usize = 11;
const COEFFS: usize = DEGREE + 1;
/// Half-width of a piece times the highest harmonic: (0.2)¹²/12! ≈ 9e-18.
const HARMONIC_HALF_WIDTH: f64 = 0.2;
/// 2π split for an exact argument reduction over many periods: the high part has 33
/// significant bits, so `turns · TAU_HI` is exact for up to 2²⁰ turns.
const TAU_HI: f64 = 6.2831853069365025;
const TAU_LO: f64 = 2.430840202602477e-10;

/// The forcing at one phase.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Excitation {
    /// k̄(θ).
    pub k: f64,
    /// ḡ(θ).
    pub g: f64,
    /// cos θ.
    pub cos: f64,
    /// sin θ.
    pub sin: f64,
}

impl Excitation {
    /// As [k̄, ḡ, cos θ, sin θ] (the [`super::system::Forcing`] of the gear model).
    #[inline(always)]
    pub fn to_array(&self) -> [f64; 4] {
        [self.k, self.g, self.cos, self.sin]
    }

    /// From [k̄, ḡ, cos θ, sin θ].
    #[inline(always)]
    pub fn from_array(a: &[f64; 4]) -> Excitation {
        Excitation {
            k: a[0],
            g: a[1],
            cos: a[2],
            sin: a[3],
        }
    }
}

/// Two f64 lanes: an SSE2 register on x86-64, an array elsewhere. The table's polynomials run
/// on pairs [k̄, ḡ] and [cos, sin] (written as arrays, the compiler splits them into scalars
/// and spills: twice the instructions of an evaluation; the four as one array of four lanes
/// [k̄, ḡ, cos, sin] took as many instructions as the two pairs, 63 per evaluation in the
/// step's AVX2 build and 107–108 in the portable one, callgrind).
///
/// SAFETY of the `unsafe` blocks: these intrinsics only need SSE2, which every x86-64 target
/// has (it is part of the architecture's baseline); they touch no memory.
#[cfg(target_arch = "x86_64")]
mod lanes {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_cvtsd_f64, _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_unpackhi_pd,
    };
    pub type Pair = __m128d;
    #[inline(always)]
    pub fn pair(lo: f64, hi: f64) -> Pair {
        unsafe { _mm_set_pd(hi, lo) }
    }
    #[inline(always)]
    pub fn splat(v: f64) -> Pair {
        unsafe { _mm_set1_pd(v) }
    }
    /// a + b·s.
    #[inline(always)]
    pub fn lin(a: Pair, b: Pair, s: Pair) -> Pair {
        unsafe { _mm_add_pd(a, _mm_mul_pd(b, s)) }
    }
    #[inline(always)]
    pub fn get(v: Pair) -> [f64; 2] {
        unsafe { [_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))] }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod lanes {
    pub type Pair = [f64; 2];
    #[inline(always)]
    pub fn pair(lo: f64, hi: f64) -> Pair {
        [lo, hi]
    }
    #[inline(always)]
    pub fn splat(v: f64) -> Pair {
        [v, v]
    }
    /// a + b·s.
    #[inline(always)]
    pub fn lin(a: Pair, b: Pair, s: Pair) -> Pair {
        [a[0] + b[0] * s[0], a[1] + b[1] * s[1]]
    }
    #[inline(always)]
    pub fn get(v: Pair) -> [f64; 2] {
        v
    }
}

use lanes::{get, lin, pair, splat, Pair};

/// k̄, ḡ, cos θ and sin θ over one period as piecewise polynomials in θ.
#[derive(Debug, Clone)]
pub struct ForcingTable {
    /// Pieces per radian.
    per_radian: f64,
    /// Index of the last piece.
    last: usize,
    /// Pieces over one period, as a float.
    span: f64,
    /// Per piece, per power of the local variable s ∈ [−1, 1]: the pairs [k̄, ḡ] and
    /// [cos, sin].
    coef: Vec<[[Pair; 2]; COEFFS]>,
}

impl PartialEq for ForcingTable {
    fn eq(&self, other: &ForcingTable) -> bool {
        let flat = |t: &ForcingTable| -> Vec<[f64; 2]> {
            t.coef.iter().flatten().flatten().map(|&v| get(v)).collect()
        };
        self.per_radian == other.per_radian && self.last == other.last && flat(self) == flat(other)
    }
}

impl ForcingTable {
    /// The table of k̄ = k0 + Σ aₙ cos nθ + bₙ sin nθ and ḡ = g0 + Σ …, from harmonic n ≥ 1 as
    /// `[aₙ of k̄, bₙ of k̄, aₙ of ḡ, bₙ of ḡ]` at index n − 1.
    pub fn new(k0: f64, g0: f64, harmonics: &[[f64; 4]]) -> ForcingTable {
        let top = harmonics.len().max(1);
        let intervals = ((PI * top as f64 / HARMONIC_HALF_WIDTH).ceil() as usize).max(8);
        let w = PI / intervals as f64;
        let coef = (0..intervals)
            .map(|i| {
                let mid = (2 * i + 1) as f64 * w;
                let mut c = [[[0.0; 2]; 2]; COEFFS];
                c[0][0][0] = k0;
                c[0][0][1] = g0;
                for n in 1..=top {
                    let h = harmonics.get(n - 1).copied().unwrap_or([0.0; 4]);
                    let (s, co) = (n as f64 * mid).sin_cos();
                    // The j-th derivative of cos nθ and sin nθ over nʲ, times (n w)ʲ / j!.
                    let mut scale = 1.0;
                    for (j, cj) in c.iter_mut().enumerate() {
                        let (dc, ds) = match j % 4 {
                            0 => (co, s),
                            1 => (-s, co),
                            2 => (-co, -s),
                            _ => (s, -co),
                        };
                        cj[0][0] += scale * (h[0] * dc + h[1] * ds);
                        cj[0][1] += scale * (h[2] * dc + h[3] * ds);
                        if n == 1 {
                            cj[1][0] += scale * dc;
                            cj[1][1] += scale * ds;
                        }
                        scale *= n as f64 * w / (j + 1) as f64;
                    }
                }
                c.map(|cj| [pair(cj[0][0], cj[0][1]), pair(cj[1][0], cj[1][1])])
            })
            .collect();
        ForcingTable {
            per_radian: intervals as f64 / TAU,
            last: intervals - 1,
            span: intervals as f64,
            coef,
        }
    }

    /// Pieces over one period.
    pub fn intervals(&self) -> usize {
        self.last + 1
    }

    /// The forcing at phase θ (any real θ of magnitude below 2⁶³ radians; reduced to one
    /// period).
    #[inline(always)]
    pub fn at(&self, theta: f64) -> Excitation {
        self.at_coordinate(self.coordinate(theta))
    }

    /// Pieces per radian: a phase step dθ moves the [`Self::coordinate`] by dθ times this.
    pub fn per_radian(&self) -> f64 {
        self.per_radian
    }

    /// Phase θ reduced to one period and measured in pieces: in [0, intervals) (to a
    /// rounding either side), what [`Self::at_coordinate`] reads.
    #[inline(always)]
    pub fn coordinate(&self, theta: f64) -> f64 {
        // floor(θ/2π) by a cast (baseline x86-64 has no rounding instruction, and `floor` is
        // a library call).
        let u = theta * (1.0 / TAU);
        let mut turns = truncate(u) as f64;
        if turns > u {
            turns -= 1.0;
        }
        let r = (theta - turns * TAU_HI) - turns * TAU_LO;
        r * self.per_radian
    }

    /// The forcing at coordinate x ∈ [0, 2·intervals) ([`Self::coordinate`] plus less than a
    /// period: the second period is wrapped onto the first), so that the stage phases of a
    /// step are its start's coordinate plus multiples of the step's, without a reduction
    /// each.
    #[inline(always)]
    pub fn at_coordinate(&self, x: f64) -> Excitation {
        let x = if x >= self.span { x - self.span } else { x };
        // a reduced phase a rounding below 0 takes the first piece
        let i = truncate(x).clamp(0, self.last as i64) as usize;
        let s = 2.0 * (x - i as f64) - 1.0;
        let c = &self.coef[i];
        let s1 = splat(s);
        let s2 = splat(s * s);
        let s4 = splat(s * s * (s * s));
        let s8 = splat(s * s * (s * s) * (s * s * (s * s)));
        let [k, g] = get(estrin(c, 0, s1, s2, s4, s8));
        let [cos, sin] = get(estrin(c, 1, s1, s2, s4, s8));
        Excitation { k, g, cos, sin }
    }
}

/// x rounded towards zero to an integer, for |x| < 2⁶³ (beyond, or NaN, some integer: the
/// caller clamps it). On x86-64 the one conversion instruction: the language's saturating
/// `as` cast adds a range test and a NaN test to each of the two of an evaluation (77 → 63
/// instructions per evaluation in the step's AVX2 build, callgrind).
#[inline(always)]
fn truncate(x: f64) -> i64 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_cvttsd_si64, _mm_set_sd};
        // SAFETY: SSE2 is part of the x86-64 baseline; the intrinsics touch no memory.
        unsafe { _mm_cvttsd_si64(_mm_set_sd(x)) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        x as i64
    }
}

/// Σ c_j sʲ for pair `q` of the coefficients by Estrin's scheme (depth 4 instead of Horner's
/// 11), with the powers s, s², s⁴, s⁸ given.
#[inline(always)]
fn estrin(c: &[[Pair; 2]; COEFFS], q: usize, s1: Pair, s2: Pair, s4: Pair, s8: Pair) -> Pair {
    let p0 = lin(c[0][q], c[1][q], s1);
    let p1 = lin(c[2][q], c[3][q], s1);
    let p2 = lin(c[4][q], c[5][q], s1);
    let p3 = lin(c[6][q], c[7][q], s1);
    let p4 = lin(c[8][q], c[9][q], s1);
    let p5 = lin(c[10][q], c[11][q], s1);
    let q0 = lin(p0, p1, s2);
    let q1 = lin(p2, p3, s2);
    let q2 = lin(p4, p5, s2);
    let r0 = lin(q0, q1, s4);
    lin(r0, q2, s8)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(k0: f64, g0: f64, h: &[[f64; 4]], th: f64) -> [f64; 4] {
        let (mut k, mut g) = (k0, g0);
        for (n, c) in h.iter().enumerate() {
            let (s, co) = ((n + 1) as f64 * th).sin_cos();
            k += c[0] * co + c[1] * s;
            g += c[2] * co + c[3] * s;
        }
        [k, g, th.cos(), th.sin()]
    }

    /// The table agrees with the series (each harmonic by its own `sin_cos`) over a period
    /// and a little beyond either end, for 0, 1, 8 and 40 harmonics of sizes 1/n (far above
    /// the seed's 1e-2), to within what rounding nθ to a double costs either way:
    /// 4 ε Σ n θ_max (|aₙ| + |bₙ|), plus 1e-15.
    #[test]
    fn table_matches_the_series() {
        for top in [0usize, 1, 8, 40] {
            let h: Vec<[f64; 4]> = (0..top)
                .map(|n| {
                    let x = (n as f64 + 1.0).recip();
                    [x, -0.5 * x, 0.3 * x, 0.7 * x]
                })
                .collect();
            let t = ForcingTable::new(1.0, 0.01, &h);
            let mut worst: f64 = 0.0;
            for i in 0..20_000 {
                let th = -1e-12 + 0.000_317 * i as f64;
                let e = t.at(th);
                let want = series(1.0, 0.01, &h, th);
                for (a, b) in [e.k, e.g, e.cos, e.sin].iter().zip(want) {
                    worst = worst.max((a - b).abs());
                }
            }
            let bound = 1e-15
                + 4.0
                    * f64::EPSILON
                    * h.iter()
                        .enumerate()
                        .map(|(n, c)| (n + 1) as f64 * 6.3 * (c[0].abs() + c[1].abs()))
                        .sum::<f64>();
            assert!(
                worst < bound,
                "{top} harmonics: {worst:e} (bound {bound:e})"
            );
        }
    }

    /// Thousands of periods out the reduction is exact: cos θ and sin θ agree with libm's
    /// (whose reduction is exact) at the same θ to 2e-15.
    #[test]
    fn reduction_is_exact_far_out() {
        let t = ForcingTable::new(1.0, 0.0, &[[0.1, 0.0, 0.0, 0.0]]);
        let mut worst: f64 = 0.0;
        for i in 0..20_000 {
            let th = 0.001_37 * i as f64 + 3256.0 * TAU;
            let e = t.at(th);
            worst = worst
                .max((e.cos - th.cos()).abs())
                .max((e.sin - th.sin()).abs());
        }
        assert!(worst < 2e-15, "{worst:e}");
    }
}

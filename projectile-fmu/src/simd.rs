//! Four `f64` lanes for the pair loops, behind one trait ([`Lanes`]) with
//! two implementations: [`F4`], portable Rust (`[f64; 4]`, lane-wise
//! operators), and on x86-64 an AVX one (`__m256d`, used only inside
//! functions compiled for AVX2 after the CPU was detected to have it).
//! Every operation is the IEEE operation of each lane (no fused
//! multiply-add, no reassociation), so both give the same results bit for
//! bit. GPU-friendly in form: flat lanes, no pointer chasing.

use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// Four `f64` lanes with the IEEE operations of each lane.
pub trait Lanes:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Mul<f64, Output = Self>
    + Div<Output = Self>
    + AddAssign
    + SubAssign
    + Neg<Output = Self>
{
    /// All lanes `v`.
    fn splat(v: f64) -> Self;
    /// Lanes `s[0..4]`.
    fn load(s: &[f64]) -> Self;
    /// Write the lanes to `s[0..4]`.
    fn store(self, s: &mut [f64]);
    /// Lane-wise square root.
    fn sqrt(self) -> Self;
    /// Lane-wise `if self > b { self } else { b }`.
    fn max(self, b: Self) -> Self;
    /// Lane-wise `if self > t { a } else { b }`.
    fn select_gt(self, t: f64, a: Self, b: Self) -> Self;
    /// Sum of the lanes in the fixed order `(0 + 1) + (2 + 3)`.
    fn sum(self) -> f64;
    /// The lanes as an array.
    fn to_array(self) -> [f64; 4];
    /// Lanes from an array.
    fn from_array(a: [f64; 4]) -> Self;
    /// Four records' fields into lanes (a 4 x 4 transpose): lane `l` of
    /// output `c` is `rows[l][c]`. The gather of the pair loops: four
    /// neighbours' packed records, one load each, in registers.
    fn transpose4(rows: [&[f64; 4]; 4]) -> [Self; 4];
    /// The lanes below `t` as a bit mask: bit `l` is set when `lane l < t`
    /// (the ordered comparison of IEEE: a NaN lane gives 0, as scalar `<`
    /// does). The support test of the pair loops, four candidates at a time.
    fn lt_mask(self, t: f64) -> u32;
}

impl Lanes for F4 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F4::splat(v)
    }
    #[inline(always)]
    fn load(s: &[f64]) -> Self {
        F4::load(s)
    }
    #[inline(always)]
    fn store(self, s: &mut [f64]) {
        F4::store(self, s)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F4::sqrt(self)
    }
    #[inline(always)]
    fn max(self, b: Self) -> Self {
        F4::max(self, b)
    }
    #[inline(always)]
    fn select_gt(self, t: f64, a: Self, b: Self) -> Self {
        F4::select_gt(self, t, a, b)
    }
    #[inline(always)]
    fn sum(self) -> f64 {
        F4::sum(self)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        self.0
    }
    #[inline(always)]
    fn from_array(a: [f64; 4]) -> Self {
        F4(a)
    }
    #[inline(always)]
    fn transpose4(rows: [&[f64; 4]; 4]) -> [Self; 4] {
        std::array::from_fn(|c| F4(std::array::from_fn(|l| rows[l][c])))
    }
    #[inline(always)]
    fn lt_mask(self, t: f64) -> u32 {
        let mut m = 0;
        for l in 0..4 {
            m |= ((self.0[l] < t) as u32) << l;
        }
        m
    }
}

/// Ask the CPU to bring the cache lines of `s` towards the core (a hint:
/// no effect on any result). The pair loops call it on the rows they will
/// read a few rows later (the neighbour and pair-cache rows are far apart
/// in memory, so the hardware prefetchers start each one with misses).
#[inline(always)]
pub fn prefetch<T>(s: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = s.as_ptr() as *const i8;
        let bytes = std::mem::size_of_val(s);
        let mut o = 0;
        while o < bytes {
            // SAFETY: the address lies inside `s`; a prefetch never faults
            // and changes no memory (SSE, in the x86-64 baseline)
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.add(o)) };
            o += 64;
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = s;
}

/// Four `f64` lanes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F4(pub [f64; 4]);

impl F4 {
    /// All lanes `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        F4([v; 4])
    }
    /// Lanes `s[0..4]`.
    #[inline(always)]
    pub fn load(s: &[f64]) -> Self {
        F4([s[0], s[1], s[2], s[3]])
    }
    /// Write the lanes to `s[0..4]`.
    #[inline(always)]
    pub fn store(self, s: &mut [f64]) {
        s[..4].copy_from_slice(&self.0);
    }
    /// Lane-wise square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        F4(self.0.map(f64::sqrt))
    }
    /// Lane-wise maximum with `b` (`b` where `self` is NaN).
    #[inline(always)]
    pub fn max(self, b: Self) -> Self {
        let mut o = [0.0; 4];
        for l in 0..4 {
            o[l] = if self.0[l] > b.0[l] {
                self.0[l]
            } else {
                b.0[l]
            };
        }
        F4(o)
    }
    /// Lane-wise `if self > t { a } else { b }`.
    #[inline(always)]
    pub fn select_gt(self, t: f64, a: Self, b: Self) -> Self {
        let mut o = [0.0; 4];
        for l in 0..4 {
            o[l] = if self.0[l] > t { a.0[l] } else { b.0[l] };
        }
        F4(o)
    }
    /// Lane-wise `if self < t { a } else { 0 }`.
    #[inline(always)]
    pub fn below_or_zero(self, t: f64, a: Self) -> Self {
        let mut o = [0.0; 4];
        for l in 0..4 {
            o[l] = if self.0[l] < t { a.0[l] } else { 0.0 };
        }
        F4(o)
    }
    /// Sum of the lanes in the fixed order `(0 + 1) + (2 + 3)`.
    #[inline(always)]
    pub fn sum(self) -> f64 {
        (self.0[0] + self.0[1]) + (self.0[2] + self.0[3])
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt, $tra:ident, $fa:ident) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, b: F4) -> F4 {
                let mut o = [0.0; 4];
                for l in 0..4 {
                    o[l] = self.0[l] $op b.0[l];
                }
                F4(o)
            }
        }
        impl $tr<f64> for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, b: f64) -> F4 {
                let mut o = [0.0; 4];
                for l in 0..4 {
                    o[l] = self.0[l] $op b;
                }
                F4(o)
            }
        }
        impl $tra for F4 {
            #[inline(always)]
            fn $fa(&mut self, b: F4) {
                for l in 0..4 {
                    self.0[l] = self.0[l] $op b.0[l];
                }
            }
        }
    };
}
lanewise!(Add, add, +, AddAssign, add_assign);
lanewise!(Sub, sub, -, SubAssign, sub_assign);
lanewise!(Mul, mul, *, MulAssign, mul_assign);
lanewise!(Div, div, /, DivAssign, div_assign);

impl Mul<F4> for f64 {
    type Output = F4;
    #[inline(always)]
    fn mul(self, b: F4) -> F4 {
        b * self
    }
}

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(self.0.map(|v| -v))
    }
}

/// The AVX implementation of [`Lanes`] (x86-64). Crate-private: an `A4`
/// may only be made inside code compiled for AVX2 on a CPU that has it.
#[cfg(target_arch = "x86_64")]
pub(crate) mod avx {
    use super::Lanes;
    use std::arch::x86_64::*;
    use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

    /// Four `f64` lanes in an AVX register.
    ///
    /// Only for code compiled with `#[target_feature(enable = "avx2")]`
    /// (or `avx`) that runs after the feature was detected: the methods
    /// are the AVX intrinsics, inlined into that code.
    #[derive(Clone, Copy)]
    pub struct A4(__m256d);

    // SAFETY (every `unsafe` block below): an `A4` exists only inside
    // functions compiled for AVX2 and called after `is_x86_feature_detected!`
    // confirmed the CPU has it (see `forces::simd_level`).
    impl Add for A4 {
        type Output = A4;
        #[inline(always)]
        fn add(self, b: A4) -> A4 {
            A4(unsafe { _mm256_add_pd(self.0, b.0) })
        }
    }
    impl Sub for A4 {
        type Output = A4;
        #[inline(always)]
        fn sub(self, b: A4) -> A4 {
            A4(unsafe { _mm256_sub_pd(self.0, b.0) })
        }
    }
    impl Mul for A4 {
        type Output = A4;
        #[inline(always)]
        fn mul(self, b: A4) -> A4 {
            A4(unsafe { _mm256_mul_pd(self.0, b.0) })
        }
    }
    impl Mul<f64> for A4 {
        type Output = A4;
        #[inline(always)]
        fn mul(self, b: f64) -> A4 {
            A4(unsafe { _mm256_mul_pd(self.0, _mm256_set1_pd(b)) })
        }
    }
    impl Div for A4 {
        type Output = A4;
        #[inline(always)]
        fn div(self, b: A4) -> A4 {
            A4(unsafe { _mm256_div_pd(self.0, b.0) })
        }
    }
    impl AddAssign for A4 {
        #[inline(always)]
        fn add_assign(&mut self, b: A4) {
            *self = *self + b;
        }
    }
    impl SubAssign for A4 {
        #[inline(always)]
        fn sub_assign(&mut self, b: A4) {
            *self = *self - b;
        }
    }
    impl Neg for A4 {
        type Output = A4;
        #[inline(always)]
        fn neg(self) -> A4 {
            // flip the sign bit, as scalar negation does
            A4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }
    impl Lanes for A4 {
        #[inline(always)]
        fn splat(v: f64) -> Self {
            A4(unsafe { _mm256_set1_pd(v) })
        }
        #[inline(always)]
        fn load(s: &[f64]) -> Self {
            assert!(s.len() >= 4);
            A4(unsafe { _mm256_loadu_pd(s.as_ptr()) })
        }
        #[inline(always)]
        fn store(self, s: &mut [f64]) {
            assert!(s.len() >= 4);
            unsafe { _mm256_storeu_pd(s.as_mut_ptr(), self.0) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            A4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn max(self, b: Self) -> Self {
            // `if a > b { a } else { b }`: vmaxpd returns the second
            // operand unless the first is greater
            A4(unsafe { _mm256_max_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn select_gt(self, t: f64, a: Self, b: Self) -> Self {
            unsafe {
                let m = _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, _mm256_set1_pd(t));
                A4(_mm256_blendv_pd(b.0, a.0, m))
            }
        }
        #[inline(always)]
        fn sum(self) -> f64 {
            let a = self.to_array();
            (a[0] + a[1]) + (a[2] + a[3])
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut a = [0.0; 4];
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn from_array(a: [f64; 4]) -> Self {
            A4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn transpose4(r: [&[f64; 4]; 4]) -> [Self; 4] {
            // rows a, b, c, d: two 128-bit loads per register, [a0 a1 c0
            // c1], [b0 b1 d0 d1] (and the upper halves), then the in-lane
            // unpacks give [a0 b0 c0 d0], [a1 b1 c1 d1], ...
            unsafe {
                let half = |p: &[f64; 4], q: &[f64; 4], o: usize| {
                    _mm256_insertf128_pd::<1>(
                        _mm256_castpd128_pd256(_mm_loadu_pd(p.as_ptr().add(o))),
                        _mm_loadu_pd(q.as_ptr().add(o)),
                    )
                };
                let lo02 = half(r[0], r[2], 0);
                let lo13 = half(r[1], r[3], 0);
                let hi02 = half(r[0], r[2], 2);
                let hi13 = half(r[1], r[3], 2);
                [
                    A4(_mm256_unpacklo_pd(lo02, lo13)),
                    A4(_mm256_unpackhi_pd(lo02, lo13)),
                    A4(_mm256_unpacklo_pd(hi02, hi13)),
                    A4(_mm256_unpackhi_pd(hi02, hi13)),
                ]
            }
        }
        #[inline(always)]
        fn lt_mask(self, t: f64) -> u32 {
            // ordered, non-signalling `<` per lane, its sign bits gathered
            unsafe {
                let m = _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, _mm256_set1_pd(t));
                _mm256_movemask_pd(m) as u32
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::F4;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F4([1.5, -2.0, 3.25, 0.1]);
        let b = F4([0.3, 7.0, -1.0, 0.2]);
        for l in 0..4 {
            assert_eq!((a + b).0[l], a.0[l] + b.0[l]);
            assert_eq!((a - b).0[l], a.0[l] - b.0[l]);
            assert_eq!((a * b).0[l], a.0[l] * b.0[l]);
            assert_eq!((a / b).0[l], a.0[l] / b.0[l]);
            assert_eq!(a.max(b).0[l], a.0[l].max(b.0[l]));
        }
        assert_eq!(a.sum(), (1.5 + -2.0) + (3.25 + 0.1));
        assert_eq!(
            F4([4.0, 9.0, 0.0, 2.0]).sqrt().0,
            [2.0, 3.0, 0.0, 2f64.sqrt()]
        );
        assert_eq!(a.select_gt(0.2, a, b).0, [1.5, 7.0, 3.25, 0.2]);
        assert_eq!(a.below_or_zero(1.0, b).0, [0.0, 7.0, 0.0, 0.2]);
        // bit l = lane l below the threshold; NaN never is; -0 < 0 is false
        use super::Lanes;
        assert_eq!(a.lt_mask(1.0), 0b1010);
        assert_eq!(F4([f64::NAN, -0.0, -1.0, 0.0]).lt_mask(0.0), 0b0100);
        assert_eq!(F4([f64::NAN, 1.0, 2.0, 3.0]).lt_mask(f64::INFINITY), 0b1110);
    }

    /// `transpose4` puts field `c` of record `l` in lane `l` of output `c`,
    /// in both implementations, bit for bit (signed zeros and a NaN
    /// payload included).
    #[test]
    fn transpose4_gathers_record_fields_into_lanes() {
        let recs: Vec<[f64; 4]> = (0..4)
            .map(|l| std::array::from_fn(|c| (10 * l + c) as f64 + 0.25))
            .collect();
        let mut recs = recs;
        recs[1][2] = -0.0;
        recs[3][0] = f64::from_bits(0x7ff8_0000_dead_beef);
        let rows: [&[f64; 4]; 4] = std::array::from_fn(|l| &recs[l]);
        fn check<V: super::Lanes>(rows: [&[f64; 4]; 4]) {
            let t = V::transpose4(rows);
            for c in 0..4 {
                let lanes = t[c].to_array();
                for l in 0..4 {
                    assert_eq!(
                        lanes[l].to_bits(),
                        rows[l][c].to_bits(),
                        "field {c} lane {l}"
                    );
                }
            }
        }
        check::<F4>(rows);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            #[target_feature(enable = "avx2")]
            unsafe fn check_avx(rows: [&[f64; 4]; 4]) {
                check::<super::avx::A4>(rows)
            }
            // SAFETY: AVX2 detected above
            unsafe { check_avx(rows) };
        }
    }

    /// The AVX lanes give the portable lanes' results bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_lanes_equal_portable_lanes() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        #[target_feature(enable = "avx2")]
        unsafe fn ops<V: super::Lanes>(a: [f64; 4], b: [f64; 4]) -> Vec<[f64; 4]> {
            let (a, b) = (V::from_array(a), V::from_array(b));
            vec![
                (a + b).to_array(),
                (a - b).to_array(),
                (a * b).to_array(),
                (a * 0.37).to_array(),
                (-a).to_array(),
                (a / b).to_array(),
                a.sqrt().to_array(),
                a.max(b).to_array(),
                a.select_gt(0.2, a, b).to_array(),
                [a.sum(), 0.0, 0.0, 0.0],
                [
                    a.lt_mask(0.2) as f64,
                    b.lt_mask(0.2) as f64,
                    b.lt_mask(-0.0) as f64,
                    V::from_array([f64::NAN, -1.0, 0.0, -0.0]).lt_mask(0.0) as f64,
                ],
            ]
        }
        let a = [1.5, -2.0, 3.25, 0.1];
        let b = [0.3, 7.0, -0.0, 0.2];
        // SAFETY: AVX2 detected above
        let (p, v) = unsafe { (ops::<F4>(a, b), ops::<super::avx::A4>(a, b)) };
        for (x, y) in p.iter().zip(&v) {
            for l in 0..4 {
                assert_eq!(x[l].to_bits(), y[l].to_bits());
            }
        }
    }
}

//! The arithmetic of the element kernels, written once for one element
//! (`f64`) and for four elements at a time ([`F4`], one element per lane).
//! Every operation is the IEEE operation of each lane (no fused
//! multiply-add, no reassociation), so an element gets the same bits
//! whether it is computed alone or in a lane of four; compiled for AVX2
//! (`crate::hex8::internal_forces4_avx2`) the lanes become one 256-bit
//! register.

use std::ops::{Add, Mul, Sub};

/// A number or a set of lanes with lane-wise `+`, `-`, `*`.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// `v` in every lane.
    fn splat(v: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
}

/// Four `f64` lanes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F4(pub [f64; 4]);

impl Real for F4 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F4([v; 4])
    }
}

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, b: F4) -> F4 {
                let a = self.0;
                let b = b.0;
                F4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_are_the_scalar_operations() {
        let a = F4([1.5, -2.0, 3.25, 1e-300]);
        let b = F4([0.1, 7.0, -0.3, 1e10]);
        for l in 0..4 {
            assert_eq!((a + b).0[l], a.0[l] + b.0[l]);
            assert_eq!((a - b).0[l], a.0[l] - b.0[l]);
            assert_eq!((a * b).0[l], a.0[l] * b.0[l]);
        }
        assert_eq!(F4::splat(2.5).0, [2.5; 4]);
    }
}

//! Delamination onset at a ply interface: the quadratic interlaminar
//! stress criterion of J.C. Brewer & P.A. Lagace, "Quadratic stress
//! criterion for initiation of delamination", J. Composite Materials 22
//! (1988) 1141-1155:
//!
//! `(<s_zz>/ZT)^2 + (s_xz/ZS)^2 + (s_yz/ZS)^2 = 1` at onset, `<x> =
//! max(x, 0)` (a compressive normal stress does not open the interface).
//!
//! Brewer & Lagace average the stresses over a characteristic distance;
//! here the interface stress is the mean of the two elements that share
//! the interface (the through-thickness stresses are continuous across a
//! perfect interface, so both estimate the same value).

use materials::Sym;

/// Delamination onset index of an interface with laminate-frame stress
/// `s` (tensor, `[xx, yy, zz, xy, yz, zx]`): 1 at onset.
#[inline]
pub fn onset_index(s: &Sym, zt: f64, zs: f64) -> f64 {
    let n = s[2].max(0.0) / zt;
    let t1 = s[5] / zs;
    let t2 = s[4] / zs;
    (n * n + t1 * t1 + t2 * t2).sqrt()
}

/// The interface stress: mean of the stresses of the element above and
/// the element below.
#[inline]
pub fn interface_stress(above: &Sym, below: &Sym) -> Sym {
    let mut s = [0.0; 6];
    for k in 0..6 {
        s[k] = 0.5 * (above[k] + below[k]);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn onset_at_the_strengths_and_no_opening_in_compression() {
        let (zt, zs) = (62.3e6, 92.3e6);
        assert!((onset_index(&[0.0, 0.0, zt, 0.0, 0.0, 0.0], zt, zs) - 1.0).abs() < 1e-12);
        assert!((onset_index(&[0.0, 0.0, 0.0, 0.0, zs, 0.0], zt, zs) - 1.0).abs() < 1e-12);
        assert!((onset_index(&[0.0, 0.0, 0.0, 0.0, 0.0, -zs], zt, zs) - 1.0).abs() < 1e-12);
        assert_eq!(
            onset_index(&[0.0, 0.0, -5.0 * zt, 9e9, 0.0, 0.0], zt, zs),
            0.0
        );
        // combined: (0.6)^2 + (0.8)^2 = 1
        let s = [0.0, 0.0, 0.6 * zt, 0.0, 0.8 * zs * 0.6, 0.8 * zs * 0.8];
        assert!((onset_index(&s, zt, zs) - 1.0).abs() < 1e-12);
    }
}

//! Symmetric tensors in the one storage order the project uses,
//! `[xx, yy, zz, xy, yz, zx]` (tensor shear components, not engineering
//! shear), and the kinematic helpers of the rate form.

/// Symmetric tensor: `[xx, yy, zz, xy, yz, zx]`.
pub type Sym = [f64; 6];

/// `A:B` of two symmetric tensors in Voigt-like storage.
#[inline]
pub fn ddot(a: &Sym, b: &Sym) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])
}

/// von Mises equivalent stress `q = sqrt(3/2 S:S)` (reference eq. 7).
#[inline]
pub fn von_mises(s: &Sym) -> f64 {
    (1.5 * ddot(s, s)).sqrt()
}

/// Deviatoric part of the rate of deformation `D' = sym(L) - tr(L)/3 I`.
#[inline]
pub fn dev_rate(l: &[f64; 9]) -> Sym {
    let tr = (l[0] + l[4] + l[8]) / 3.0;
    [
        l[0] - tr,
        l[4] - tr,
        l[8] - tr,
        0.5 * (l[1] + l[3]),
        0.5 * (l[5] + l[7]),
        0.5 * (l[6] + l[2]),
    ]
}

/// Elastic trial deviatoric stress: `S + dt (2G D' + Omega S - S Omega)`
/// (Jaumann rate; `D`, `Omega` the symmetric and skew parts of `L`).
#[inline]
pub fn jaumann_trial(g: f64, s: &Sym, l: &[f64; 9], dt: f64) -> Sym {
    let d = [
        l[0],
        l[4],
        l[8],
        0.5 * (l[1] + l[3]),
        0.5 * (l[5] + l[7]),
        0.5 * (l[6] + l[2]),
    ];
    let tr = (d[0] + d[1] + d[2]) / 3.0;
    // Omega_ab = (L_ab - L_ba)/2: w01 = Omega_xy, w12 = Omega_yz, w20 = Omega_zx
    let w01 = 0.5 * (l[1] - l[3]);
    let w12 = 0.5 * (l[5] - l[7]);
    let w20 = 0.5 * (l[6] - l[2]);
    // full matrices
    let sm = [[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]];
    let om = [[0.0, w01, -w20], [-w01, 0.0, w12], [w20, -w12, 0.0]];
    // R = Omega S - S Omega (symmetric)
    let mut r = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            let mut acc = 0.0;
            for c in 0..3 {
                acc += om[a][c] * sm[c][b] - sm[a][c] * om[c][b];
            }
            r[a][b] = acc;
        }
    }
    [
        s[0] + dt * (2.0 * g * (d[0] - tr) + r[0][0]),
        s[1] + dt * (2.0 * g * (d[1] - tr) + r[1][1]),
        s[2] + dt * (2.0 * g * (d[2] - tr) + r[2][2]),
        s[3] + dt * (2.0 * g * d[3] + r[0][1]),
        s[4] + dt * (2.0 * g * d[4] + r[1][2]),
        s[5] + dt * (2.0 * g * d[5] + r[2][0]),
    ]
}

//! The updated-Lagrangian explicit solid and the hailstone-on-a-rigid-wall
//! run: an independent (finite-element) solution of the continuum model the
//! SPH hailstone solves, for the solid phase of the impact (issue 14).
//!
//! - Elements: [`crate::ul`] (one-point hexahedron in the current
//!   configuration, FB81 hourglass stiffness, optional bulk viscosity), the
//!   material any [`materials::ConstitutiveModel`] (the Tippmann ice of
//!   `models/ice/tippmann.toml`, the same code the SPH calls).
//! - Mass: row-sum lumped, `m_I = rho0 int N_I dV` of the reference mesh.
//! - Time integration: central differences in kick-drift-kick form (BLM box
//!   6.1): `v^{n+1/2} = v^n + dt/2 a^n`, `x^{n+1} = x^n + dt v^{n+1/2}`,
//!   element update, `v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}`; the step is
//!   `safety * min_e dt_e` of the previous step's elements, never above the
//!   initial one (the contact penalty below is scaled with it).
//! - Rigid wall `z = 0`, frictionless, node to plane. Default
//!   ([`WallContact::Kinematic`]): the kinematic constraint of the rigid
//!   walls of explicit codes (Hallquist, LS-DYNA Theory Manual, "Rigid
//!   walls": a node that would penetrate is put back on the wall and its
//!   normal velocity set to the wall's): after the drift, a node with
//!   `z < 0` gets the impulse `m_I (-z_I / dt)` that puts it on `z = 0`; the
//!   wall reaction is the sum of those impulses per unit time, so
//!   `impulse = change of momentum` to round-off, and the kinetic energy of
//!   the normal approach of an arriving node is lost (recorded as the
//!   contact loss; it vanishes with the node mass as the mesh is refined).
//!   Alternative ([`WallContact::Penalty`]): `F_z = k_I (-z_I)` with
//!   `k_I = s m_I / dt0^2` (the "soft constraint" penalty of LS-DYNA,
//!   `k = SOFSCL m / dt^2`), elastic, the reaction the sum of the spring
//!   forces integrated with the velocities' trapezoid.
//! - The run ends at the end time or when an element inverts (a Gauss-point
//!   Jacobian `<= 0`), "until distortion ends it"; the end is reported, never
//!   hidden.

use crate::ball::{ball, element_nodes, retain};
use crate::error::{FeError, Result};
use crate::mesh::Mesh;
use crate::ul::{element_step, node_volumes, BulkViscosity, Nodes, UlElement, UlState};
use materials::ConstitutiveModel;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Numerical settings of the updated-Lagrangian solid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UlConfig {
    /// FB81 hourglass stiffness coefficient `kappa` (dimensionless, > 0).
    pub hourglass: f64,
    /// `kappa` of the elements whose material point has failed (opt-in;
    /// `None`, the default: the same `kappa` as the intact ones). The
    /// stiffness scales with the intact `K + 4G/3` in every element, so a
    /// failed, pressure-only element keeps a resistance to its
    /// non-uniform (hourglass) deformation that its material does not
    /// have (docs/solid-phase.md section 13); `Some(0.0)` removes it (and
    /// the quarter stone's mesh inverts at 22 us: a pressure-only element
    /// has no other resistance to its hourglass modes). When
    /// `kappa_failed < kappa` an element's stored hourglass stress is
    /// scaled by `kappa_failed / kappa` when it fails.
    #[serde(default)]
    pub hourglass_failed: Option<f64>,
    /// Coefficient `kappa_v` of the Flanagan-Belytschko *viscous* hourglass
    /// form in failed elements (opt-in; `None`, the default: none), added to
    /// their stiffness form (`hourglass_failed`; `Some(0.0)` there for the
    /// viscous form alone, the usual choice for fluids): `Q_ia = kappa_v rho
    /// c V sqrt(B:B) qdot_ia`, [`crate::ul::viscous_hourglass_coefficient`];
    /// its work is dissipated and booked in the hourglass energy
    /// (docs/solid-phase.md section 14).
    #[serde(default)]
    pub hourglass_failed_viscous: Option<f64>,
    /// Bulk viscosity.
    pub bulk_viscosity: BulkViscosity,
    /// Time-step safety factor on the element stable step, in (0, 1].
    pub dt_safety: f64,
    /// Contact law of the rigid wall.
    pub wall: WallContact,
}

/// Contact law of the rigid wall `z = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WallContact {
    /// Kinematic constraint (nodes put back on the wall, normal velocity
    /// zeroed).
    Kinematic,
    /// Penalty `k_I = s m_I / dt0^2` with the scale `s` in (0, 1].
    Penalty(f64),
}

impl Default for UlConfig {
    fn default() -> Self {
        UlConfig {
            hourglass: 0.1,
            hourglass_failed: None,
            hourglass_failed_viscous: None,
            bulk_viscosity: BulkViscosity::ABAQUS,
            dt_safety: 0.6,
            wall: WallContact::Kinematic,
        }
    }
}

impl UlConfig {
    fn validate(&self) -> Result<()> {
        let bad =
            |field: &str, value: f64, allowed: &str| Err(FeError::range(field, value, allowed));
        if !(self.hourglass.is_finite() && self.hourglass >= 0.0 && self.hourglass <= 1.0) {
            return bad("hourglass", self.hourglass, "0 <= kappa <= 1");
        }
        if let Some(kf) = self.hourglass_failed {
            if !(kf.is_finite() && (0.0..=1.0).contains(&kf)) {
                return bad("hourglass_failed", kf, "0 <= kappa_failed <= 1");
            }
        }
        if let Some(kv) = self.hourglass_failed_viscous {
            if !(kv.is_finite() && (0.0..=4.0).contains(&kv)) {
                return bad("hourglass_failed_viscous", kv, "0 <= kappa_v <= 4");
            }
        }
        let bv = self.bulk_viscosity;
        if !(bv.linear.is_finite() && (0.0..=1.0).contains(&bv.linear)) {
            return bad("bulk_viscosity.linear", bv.linear, "0 <= b1 <= 1");
        }
        if !(bv.quadratic.is_finite() && (0.0..=5.0).contains(&bv.quadratic)) {
            return bad("bulk_viscosity.quadratic", bv.quadratic, "0 <= b2 <= 5");
        }
        if !(self.dt_safety > 0.0 && self.dt_safety <= 1.0) {
            return bad("dt_safety", self.dt_safety, "0 < safety <= 1");
        }
        if let WallContact::Penalty(sc) = self.wall {
            if !(sc > 0.0 && sc <= 1.0) {
                return bad("wall penalty scale", sc, "0 < s <= 1");
            }
        }
        Ok(())
    }
}

/// Energies of the solid (J).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Energies {
    pub kinetic: f64,
    /// Recoverable elastic energy of the material points.
    pub elastic: f64,
    /// Plastic work and elastic energy released at failure.
    pub dissipated: f64,
    pub hourglass: f64,
    /// Bulk-viscosity work.
    pub viscous: f64,
    /// Energy stored in the wall penalty springs, or lost in the kinematic
    /// constraint.
    pub contact: f64,
    /// Kinetic energy at the start.
    pub initial: f64,
}

impl Energies {
    /// Sum of all terms.
    pub fn total(&self) -> f64 {
        self.kinetic + self.elastic + self.dissipated + self.hourglass + self.viscous + self.contact
    }
    /// `(total - initial) / initial`.
    pub fn balance_error(&self) -> f64 {
        (self.total() - self.initial) / self.initial
    }
}

/// An element that failed, located relative to the stone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FailurePoint {
    /// Element index.
    pub element: usize,
    /// Element centroid (m).
    pub centroid: [f64; 3],
    /// Distance of the centroid from the stone's centre of mass / the
    /// stone's initial radius.
    pub r_over_radius: f64,
    /// Polar angle of the centroid from the impact axis (degrees): 0 at the
    /// contact pole (-z), 180 at the rear.
    pub polar_deg: f64,
}

/// Where and when failure started.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FirstFailure {
    /// Time of the step in which the first elements failed (s).
    pub time: f64,
    /// The elements that failed in that step.
    pub points: Vec<FailurePoint>,
}

/// How [`UlSolid::advance_to`] ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Advance {
    /// The target time was reached.
    Reached,
    /// An element inverted at the given time (the state is that of the last
    /// completed step); the solid cannot continue.
    Distorted { time: f64, element: usize },
}

#[derive(Debug, Clone, Copy, Default)]
struct ElemOut {
    dt: f64,
    inverted: bool,
    newly_failed: bool,
}

/// The updated-Lagrangian explicit solid on the rigid wall `z = 0`.
#[derive(Debug)]
pub struct UlSolid<M: ConstitutiveModel> {
    model: M,
    cfg: UlConfig,
    /// Node positions, velocities, accelerations (full step).
    pub x: Vec<[f64; 3]>,
    pub v: Vec<[f64; 3]>,
    a: Vec<[f64; 3]>,
    free: Vec<[f64; 3]>,
    /// Mirror planes `x = 0`, `y = 0` ([`UlSolid::mirror`]).
    mirror: [bool; 2],
    /// Lumped nodal masses (kg).
    pub mass: Vec<f64>,
    /// Elements and their states.
    pub elements: Vec<UlElement>,
    pub states: Vec<UlState>,
    node_off: Vec<u32>,
    node_ref: Vec<(u32, u8)>,
    fbuf: Vec<Nodes>,
    eout: Vec<ElemOut>,
    xh: Vec<[f64; 3]>,
    xm: Vec<[f64; 3]>,
    k_wall: Vec<f64>,
    j_wall: Vec<f64>,
    contact_loss: f64,
    /// Current time (s), steps taken, next step (s), initial step (s).
    pub time: f64,
    pub steps: u64,
    dt_next: f64,
    pub dt0: f64,
    /// Wall reaction now (N, +z) and its time integral (N s).
    pub wall_force: f64,
    pub wall_impulse: f64,
    total_volume0: f64,
    failed_volume0: f64,
    radius: f64,
    first_failure: Option<FirstFailure>,
    fail_time: Vec<f64>,
    initial_kinetic: f64,
    ended: Option<(f64, String)>,
}

impl<M: ConstitutiveModel> UlSolid<M> {
    /// The solid of `mesh`, every node moving at `velocity`, unstressed.
    /// `radius` scales the reported failure radius (`r / radius`).
    pub fn new(
        mesh: &Mesh,
        model: M,
        cfg: UlConfig,
        velocity: [f64; 3],
        radius: f64,
    ) -> Result<Self> {
        cfg.validate()?;
        for (c, field) in velocity
            .iter()
            .zip(["velocity.x", "velocity.y", "velocity.z"])
        {
            if !c.is_finite() {
                return Err(FeError::range(field, c, "a finite velocity"));
            }
        }
        let nn = mesh.nodes.len();
        let rho0 = model.rho0();
        let c0 = model.wave_speed();
        let mut mass = vec![0.0; nn];
        let mut elements = Vec::with_capacity(mesh.elements.len());
        let mut dt0 = f64::INFINITY;
        for (e, conn) in mesh.elements.iter().enumerate() {
            if conn.iter().any(|&n| n as usize >= nn) {
                return Err(FeError::Mesh(format!(
                    "element {e}: node index out of range"
                )));
            }
            let xe = element_nodes(mesh, e);
            let (nv, vol) =
                node_volumes(&xe).map_err(|m| FeError::Mesh(format!("element {e}: {m}")))?;
            for k in 0..8 {
                mass[conn[k] as usize] += rho0 * nv[k];
            }
            elements.push(UlElement {
                nodes: *conn,
                v0: vol,
            });
            dt0 = dt0.min(crate::ul::char_length(&xe, vol) / c0);
        }
        if let Some(n) = mass.iter().position(|&m| m <= 0.0) {
            return Err(FeError::Mesh(format!("node {n} belongs to no element")));
        }
        dt0 *= cfg.dt_safety;
        // node -> (element, local) in element order: a fixed-order gather
        let mut count = vec![0u32; nn + 1];
        for el in &elements {
            for &n in &el.nodes {
                count[n as usize + 1] += 1;
            }
        }
        for i in 0..nn {
            count[i + 1] += count[i];
        }
        let mut fill = count.clone();
        let mut node_ref = vec![(0u32, 0u8); count[nn] as usize];
        for (e, el) in elements.iter().enumerate() {
            for (k, &n) in el.nodes.iter().enumerate() {
                node_ref[fill[n as usize] as usize] = (e as u32, k as u8);
                fill[n as usize] += 1;
            }
        }
        let k_wall = match cfg.wall {
            WallContact::Penalty(sc) => mass.iter().map(|m| sc * m / (dt0 * dt0)).collect(),
            WallContact::Kinematic => vec![0.0; nn],
        };
        let total_volume0 = elements.iter().map(|e| e.v0).sum();
        let initial_kinetic = 0.5
            * mass.iter().sum::<f64>()
            * (velocity[0] * velocity[0] + velocity[1] * velocity[1] + velocity[2] * velocity[2]);
        let ne = elements.len();
        let mut s = UlSolid {
            model,
            cfg,
            x: mesh.nodes.clone(),
            v: vec![velocity; nn],
            a: vec![[0.0; 3]; nn],
            free: vec![[1.0; 3]; nn],
            mirror: [false; 2],
            mass,
            states: vec![UlState::default(); ne],
            elements,
            node_off: count,
            node_ref,
            fbuf: vec![[[0.0; 3]; 8]; ne],
            eout: vec![ElemOut::default(); ne],
            xh: vec![[0.0; 3]; nn],
            xm: vec![[0.0; 3]; nn],
            k_wall,
            j_wall: vec![0.0; nn],
            contact_loss: 0.0,
            time: 0.0,
            steps: 0,
            dt_next: dt0,
            dt0,
            wall_force: 0.0,
            wall_impulse: 0.0,
            total_volume0,
            failed_volume0: 0.0,
            radius,
            first_failure: None,
            fail_time: vec![f64::NAN; ne],
            initial_kinetic,
            ended: None,
        };
        // initial accelerations: unstressed, only the wall can act
        s.wall_force = Self::wall_forces(&s.x, &s.k_wall, &s.mass, &mut s.a);
        Ok(s)
    }

    /// Fix the velocity component `dir` (0, 1, 2) of `node` at zero (a
    /// symmetry plane or a support). Out-of-range arguments are an error.
    pub fn fix(&mut self, node: usize, dir: usize) -> Result<()> {
        if node >= self.x.len() || dir > 2 {
            return Err(FeError::range(
                "fix(node, dir)",
                format!("({node}, {dir})"),
                "a node of the mesh and a direction 0, 1 or 2",
            ));
        }
        if self.steps > 0 {
            return Err(FeError::Input(
                "fix(node, dir): constraints are set before the first step".into(),
            ));
        }
        self.free[node][dir] = 0.0;
        self.v[node][dir] = 0.0;
        self.a[node][dir] = 0.0;
        self.initial_kinetic = 0.5
            * self
                .v
                .iter()
                .zip(&self.mass)
                .map(|(v, m)| m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
                .sum::<f64>();
        Ok(())
    }

    /// Make the plane `x = 0` (`dir = 0`) or `y = 0` (`dir = 1`) a mirror
    /// plane: the normal velocity of every node on it (coordinate exactly
    /// 0, as [`crate::ball::ball`] makes them) held at zero; the solid is
    /// then the part `x >= 0` (`y >= 0`) of a body symmetric about the
    /// plane, and [`UlSolid::centre_of_mass`] is the whole body's (on the
    /// plane). Returns how many nodes lie on it; none is an error.
    pub fn mirror(&mut self, dir: usize) -> Result<usize> {
        if dir > 1 {
            return Err(FeError::range(
                "mirror(dir)",
                dir,
                "0 (the plane x = 0) or 1 (y = 0)",
            ));
        }
        let on: Vec<usize> = (0..self.x.len())
            .filter(|&i| self.x[i][dir] == 0.0)
            .collect();
        if on.is_empty() {
            return Err(FeError::Mesh(format!(
                "mirror({dir}): no node of the mesh lies on the plane {} = 0",
                ["x", "y"][dir]
            )));
        }
        for &i in &on {
            self.fix(i, dir)?;
        }
        self.mirror[dir] = true;
        Ok(on.len())
    }

    /// The material model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Contact accelerations of the wall into `a` (overwriting it) and the
    /// total reaction.
    fn wall_forces(x: &[[f64; 3]], k: &[f64], m: &[f64], a: &mut [[f64; 3]]) -> f64 {
        let mut total = 0.0;
        for i in 0..x.len() {
            let fz = if x[i][2] < 0.0 { -k[i] * x[i][2] } else { 0.0 };
            a[i] = [0.0, 0.0, fz / m[i]];
            total += fz;
        }
        total
    }

    /// One step of at most `dt_max`. Returns `Some(element)` when an element
    /// inverted (the step is not taken and the solid ends).
    pub fn step(&mut self, dt_max: f64) -> Result<Option<usize>> {
        if let Some((time, reason)) = &self.ended {
            return Err(FeError::Input(format!(
                "the solid ended at t = {time:.4e} s ({reason}); it cannot be advanced further"
            )));
        }
        let dt = self.dt_next.min(self.dt0).min(dt_max);
        let h = 0.5 * dt;
        // kick and drift (positions at mid-step and end)
        {
            let (v, a) = (&mut self.v, &self.a);
            let (xh, xm, x) = (&mut self.xh, &mut self.xm, &self.x);
            v.par_iter_mut()
                .zip(a.par_iter())
                .zip(xh.par_iter_mut().zip(xm.par_iter_mut()))
                .zip(x.par_iter())
                .for_each(|(((vi, ai), (xhi, xmi)), xi)| {
                    for c in 0..3 {
                        vi[c] += h * ai[c];
                        xmi[c] = xi[c] + h * vi[c];
                        xhi[c] = xi[c] + dt * vi[c];
                    }
                });
        }
        // kinematic wall: put penetrating nodes back on z = 0
        let mut j_kin = 0.0;
        if self.cfg.wall == WallContact::Kinematic {
            let (v, xh, xm, x, m, jw) = (
                &mut self.v,
                &mut self.xh,
                &mut self.xm,
                &self.x,
                &self.mass,
                &mut self.j_wall,
            );
            v.par_iter_mut()
                .zip(xh.par_iter_mut().zip(xm.par_iter_mut()))
                .zip(x.par_iter().zip(m.par_iter()))
                .zip(jw.par_iter_mut())
                .for_each(|(((vi, (xhi, xmi)), (xi, mi)), ji)| {
                    if xhi[2] < 0.0 {
                        let vb = vi[2];
                        let va = -xi[2].max(0.0) / dt;
                        vi[2] = va;
                        xhi[2] = xi[2].max(0.0) + dt * va;
                        xmi[2] = xi[2].max(0.0) + h * va;
                        *ji = mi * (va - vb);
                    } else {
                        *ji = 0.0;
                    }
                });
            // Energy the constraint takes, consistent with the full-step
            // kinetic energy of kick-drift-kick: with v^n the start-of-step
            // velocity, the impulse J changes KE + stored work by
            // J (v^n + J / 2m) (zero for a node resting on the wall, m v^2/2
            // lost for a node arriving at v).
            let mut loss = 0.0;
            for ((ji, vi), (mi, ai)) in self
                .j_wall
                .iter()
                .zip(self.v.iter())
                .zip(self.mass.iter().zip(self.a.iter()))
            {
                if *ji != 0.0 {
                    j_kin += ji;
                    let vb = vi[2] - ji / mi;
                    let vn = vb - h * ai[2];
                    loss -= ji * (vn + 0.5 * ji / mi);
                }
            }
            self.contact_loss += loss;
        }
        // elements
        {
            let model = &self.model;
            let (khg, bulk) = (self.cfg.hourglass, self.cfg.bulk_viscosity);
            let khg_f = self.cfg.hourglass_failed.unwrap_or(khg);
            let khg_v = self.cfg.hourglass_failed_viscous.unwrap_or(0.0);
            let (xh, xm, v) = (&self.xh, &self.xm, &self.v);
            self.elements
                .par_iter()
                .zip(self.states.par_iter_mut())
                .zip(self.fbuf.par_iter_mut().zip(self.eout.par_iter_mut()))
                .for_each(|((el, st), (fb, out))| {
                    let mut xn = [[0.0; 3]; 8];
                    let mut xmid = [[0.0; 3]; 8];
                    let mut ve = [[0.0; 3]; 8];
                    for k in 0..8 {
                        let n = el.nodes[k] as usize;
                        xn[k] = xh[n];
                        xmid[k] = xm[n];
                        ve[k] = v[n];
                    }
                    let was = st.mat.failed;
                    let ev = element_step(
                        model,
                        el,
                        (khg, khg_f),
                        khg_v,
                        bulk,
                        &xmid,
                        &xn,
                        &ve,
                        dt,
                        st,
                    );
                    *fb = ev.f;
                    *out = ElemOut {
                        dt: ev.dt_crit,
                        inverted: ev.min_jacobian <= 0.0 || ev.volume.is_nan() || ev.volume <= 0.0,
                        newly_failed: st.mat.failed && !was,
                    };
                });
        }
        if let Some(e) = self.eout.iter().position(|o| o.inverted) {
            // undo the kick so the state is that of the last completed step
            let (v, a) = (&mut self.v, &self.a);
            v.par_iter_mut().zip(a.par_iter()).for_each(|(vi, ai)| {
                for c in 0..3 {
                    vi[c] -= h * ai[c];
                }
            });
            self.ended = Some((self.time, format!("element {e} inverted")));
            return Ok(Some(e));
        }
        // gather internal forces, wall, second kick
        let f_old = self.wall_force;
        let f_new = Self::wall_forces(&self.xh, &self.k_wall, &self.mass, &mut self.a);
        {
            let (off, refs, fb, m, fr) = (
                &self.node_off,
                &self.node_ref,
                &self.fbuf,
                &self.mass,
                &self.free,
            );
            self.a
                .par_iter_mut()
                .zip(self.v.par_iter_mut())
                .enumerate()
                .for_each(|(n, (ai, vi))| {
                    let mut f = [0.0; 3];
                    for &(e, k) in &refs[off[n] as usize..off[n + 1] as usize] {
                        let fe = fb[e as usize][k as usize];
                        f[0] += fe[0];
                        f[1] += fe[1];
                        f[2] += fe[2];
                    }
                    let im = 1.0 / m[n];
                    for c in 0..3 {
                        ai[c] = (ai[c] - f[c] * im) * fr[n][c];
                        vi[c] += h * ai[c];
                    }
                });
        }
        std::mem::swap(&mut self.x, &mut self.xh);
        if self.cfg.wall == WallContact::Kinematic {
            self.wall_force = j_kin / dt;
            self.wall_impulse += j_kin;
        } else {
            self.wall_force = f_new;
            self.wall_impulse += h * (f_old + f_new);
        }
        self.time += dt;
        self.steps += 1;
        if !f_new.is_finite() {
            return Err(FeError::Unstable {
                time: self.time,
                message: "the wall force is not finite".into(),
            });
        }
        let dtc = self.eout.iter().fold(f64::INFINITY, |m, o| m.min(o.dt));
        if !(dtc.is_finite() && dtc > 0.0) {
            return Err(FeError::Unstable {
                time: self.time,
                message: "the element stable step is not finite".into(),
            });
        }
        self.dt_next = self.cfg.dt_safety * dtc;
        // failure bookkeeping (sequential: reproducible sums)
        let mut any_new = false;
        for ((o, el), tf) in self
            .eout
            .iter()
            .zip(&self.elements)
            .zip(&mut self.fail_time)
        {
            if o.newly_failed {
                self.failed_volume0 += el.v0;
                *tf = self.time;
                any_new = true;
            }
        }
        if any_new && self.first_failure.is_none() {
            let com = self.centre_of_mass();
            let points = self
                .eout
                .iter()
                .enumerate()
                .filter(|(_, o)| o.newly_failed)
                .map(|(e, _)| self.failure_point(e, com))
                .collect();
            self.first_failure = Some(FirstFailure {
                time: self.time,
                points,
            });
        }
        Ok(None)
    }

    /// Advance to `t_end` (steps shortened to land on it).
    pub fn advance_to(&mut self, t_end: f64) -> Result<Advance> {
        while self.time < t_end * (1.0 - 1e-14) {
            if let Some(e) = self.step(t_end - self.time)? {
                return Ok(Advance::Distorted {
                    time: self.time,
                    element: e,
                });
            }
        }
        Ok(Advance::Reached)
    }

    /// Centre of mass (m), of the whole body when mirror planes are set
    /// (its coordinate normal to a mirror plane is 0).
    pub fn centre_of_mass(&self) -> [f64; 3] {
        let mut c = [0.0; 3];
        let mut mt = 0.0;
        for (x, m) in self.x.iter().zip(&self.mass) {
            for k in 0..3 {
                c[k] += m * x[k];
            }
            mt += m;
        }
        for k in 0..2 {
            if self.mirror[k] {
                c[k] = 0.0;
            }
        }
        [c[0] / mt, c[1] / mt, c[2] / mt]
    }

    /// Centroid of element `e` (m).
    pub fn centroid(&self, e: usize) -> [f64; 3] {
        let mut c = [0.0; 3];
        for &n in &self.elements[e].nodes {
            for k in 0..3 {
                c[k] += 0.125 * self.x[n as usize][k];
            }
        }
        c
    }

    /// Element `e` located relative to the centre of mass `com`.
    pub fn failure_point(&self, e: usize, com: [f64; 3]) -> FailurePoint {
        let c = self.centroid(e);
        let d = [c[0] - com[0], c[1] - com[1], c[2] - com[2]];
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let polar = if r > 0.0 {
            (-d[2] / r).clamp(-1.0, 1.0).acos().to_degrees()
        } else {
            0.0
        };
        FailurePoint {
            element: e,
            centroid: c,
            r_over_radius: r / self.radius,
            polar_deg: polar,
        }
    }

    /// Failed share of the stone's volume (reference volumes, i.e. of its mass).
    pub fn failed_fraction(&self) -> f64 {
        self.failed_volume0 / self.total_volume0
    }

    /// Time at which each element failed (s), NaN if it has not.
    pub fn failure_times(&self) -> &[f64] {
        &self.fail_time
    }

    /// The first failure, if any element has failed.
    pub fn first_failure(&self) -> Option<&FirstFailure> {
        self.first_failure.as_ref()
    }

    /// Total momentum (N s).
    pub fn momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (v, m) in self.v.iter().zip(&self.mass) {
            for k in 0..3 {
                p[k] += m * v[k];
            }
        }
        p
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// The energies now.
    pub fn energies(&self) -> Energies {
        let mut e = Energies {
            initial: self.initial_kinetic,
            ..Energies::default()
        };
        for (v, m) in self.v.iter().zip(&self.mass) {
            e.kinetic += 0.5 * m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
        let rho0 = self.model.rho0();
        for (el, st) in self.elements.iter().zip(&self.states) {
            let xe: Nodes = std::array::from_fn(|k| self.x[el.nodes[k] as usize]);
            let vol = crate::ul::Gradient::new(&xe).volume;
            let m = rho0 * el.v0;
            e.elastic += self.model.elastic_energy(m, m / vol, &st.mat);
            e.dissipated += st.dissipated;
            e.hourglass += st.hourglass_work;
            e.viscous += st.viscous_work;
        }
        e.contact = self.contact_loss;
        for (x, k) in self.x.iter().zip(&self.k_wall) {
            if x[2] < 0.0 {
                e.contact += 0.5 * k * x[2] * x[2];
            }
        }
        e
    }
}

/// The hailstone-on-a-rigid-wall run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactConfig {
    /// Stone diameter (m).
    pub diameter: f64,
    /// Impact speed (m/s), along -z.
    pub velocity: f64,
    /// Core divisions of the cube-sphere mesh ([`crate::ball::ball`]).
    pub divisions: usize,
    /// End time (s).
    pub t_end: f64,
    /// Output interval (s): each sample is the mean wall force over it.
    pub dt_out: f64,
    /// Solver settings.
    pub solver: UlConfig,
    /// The whole stone or its quarter with two mirror planes.
    #[serde(default)]
    pub symmetry: Symmetry,
}

/// What part of the stone is modelled. The impact is normal (along `-z`
/// through the stone's centre), so the planes `x = 0` and `y = 0` through
/// the axis are mirror planes of the solution.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Symmetry {
    /// The whole ball.
    #[default]
    Full,
    /// The quarter `x >= 0, y >= 0` of the same cube-sphere mesh (its
    /// elements have faces on both planes: [`crate::ball::ball`] puts node
    /// planes at `x = 0` and `y = 0` for even `n`), with the mirror
    /// condition on the planes: the normal velocity component of every node
    /// on `x = 0` (`v_x`) and on `y = 0` (`v_y`) held at zero (both on the
    /// axis). A quarter of the elements and a quarter of the mass of the
    /// nodes on the planes (their elements on the other side are the mirror
    /// images): the quarter's motion is the whole ball's restricted to
    /// `x, y >= 0`. [`run_impact`] reports the whole stone: force, impulse,
    /// mass, energies and momentum are 4 x the quarter's; the failed
    /// fraction is a ratio of volumes and needs no factor.
    Quarter,
}

impl Symmetry {
    /// Whole-stone totals over modelled totals.
    pub fn factor(self) -> f64 {
        match self {
            Symmetry::Full => 1.0,
            Symmetry::Quarter => 4.0,
        }
    }
}

impl Default for ImpactConfig {
    fn default() -> Self {
        ImpactConfig {
            diameter: 0.05,
            velocity: 70.0,
            divisions: 16,
            t_end: 5e-5,
            dt_out: 1e-6,
            solver: UlConfig::default(),
            symmetry: Symmetry::Full,
        }
    }
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// End of the interval (s).
    pub time: f64,
    /// Mean wall force over the interval (N).
    pub force: f64,
    /// Failed volume fraction at the end of the interval.
    pub failed_fraction: f64,
    /// Energies at the end of the interval.
    pub energies: Energies,
    /// Momentum along z (N s).
    pub momentum_z: f64,
}

/// What an impact run produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImpactRun {
    pub config: ImpactConfig,
    pub samples: Vec<Sample>,
    pub first_failure: Option<FirstFailure>,
    /// `None` when the end time was reached; otherwise why and when the run
    /// stopped early.
    pub ended_early: Option<(f64, String)>,
    /// Nodes and elements of the modelled part (a quarter of the whole
    /// ball's elements with [`Symmetry::Quarter`]).
    pub nodes: usize,
    pub elements: usize,
    pub steps: u64,
    pub dt0: f64,
    /// Whole stone's mass (kg) and wall impulse (N s).
    pub mass: f64,
    pub wall_impulse: f64,
    /// Per modelled element: initial centroid relative to the stone's
    /// centre (m), reference volume (m^3) and failure time (s, `None` if
    /// intact). With [`Symmetry::Quarter`] the elements of the quarter
    /// (each stands for its four mirror images); so are the points of
    /// [`ImpactRun::first_failure`].
    pub element_map: Vec<ElementRecord>,
}

/// One element of [`ImpactRun::element_map`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElementRecord {
    pub centroid0: [f64; 3],
    pub volume0: f64,
    pub failed_at: Option<f64>,
    /// Most tensile and most compressive pressure of the element's density
    /// over the run (Pa, compression positive; `K ln(rho / rho0)`, before
    /// any failure cut-off).
    pub p_low: f64,
    pub p_high: f64,
}

/// Run the stone of `cfg` with `model` onto the wall: the ball's lowest
/// node starts on `z = 0`, so contact begins at `t = 0`.
pub fn run_impact<M: ConstitutiveModel>(cfg: &ImpactConfig, model: M) -> Result<ImpactRun> {
    if !(cfg.velocity.is_finite() && cfg.velocity >= 0.0) {
        return Err(FeError::range(
            "velocity",
            cfg.velocity,
            "a finite speed >= 0",
        ));
    }
    if !(cfg.t_end.is_finite() && cfg.t_end > 0.0) {
        return Err(FeError::range("t_end", cfg.t_end, "a finite time > 0"));
    }
    if !(cfg.dt_out.is_finite() && cfg.dt_out > 0.0 && cfg.dt_out <= cfg.t_end) {
        return Err(FeError::range("dt_out", cfg.dt_out, "0 < dt_out <= t_end"));
    }
    let r = 0.5 * cfg.diameter;
    let full = ball(cfg.diameter, cfg.divisions, [0.0, 0.0, r])?;
    let mesh = match cfg.symmetry {
        Symmetry::Full => full,
        Symmetry::Quarter => retain(&full, |c| c[0] > 0.0 && c[1] > 0.0),
    };
    let mut s = UlSolid::new(&mesh, model, cfg.solver, [0.0, 0.0, -cfg.velocity], r)?;
    if cfg.symmetry == Symmetry::Quarter {
        // the ball's node planes are exactly x = 0 and y = 0 (ball())
        s.mirror(0)?;
        s.mirror(1)?;
    }
    let w = cfg.symmetry.factor();
    let whole = |e: Energies| Energies {
        kinetic: w * e.kinetic,
        elastic: w * e.elastic,
        dissipated: w * e.dissipated,
        hourglass: w * e.hourglass,
        viscous: w * e.viscous,
        contact: w * e.contact,
        initial: w * e.initial,
    };
    let n_out = (cfg.t_end / cfg.dt_out).round().max(1.0) as usize;
    let mut samples = Vec::with_capacity(n_out);
    let mut ended_early = None;
    for k in 1..=n_out {
        let t = k as f64 * cfg.dt_out;
        let j0 = s.wall_impulse;
        let t0 = s.time;
        match s.advance_to(t)? {
            Advance::Reached => {}
            Advance::Distorted { time, element } => {
                ended_early = Some((time, format!("element {element} inverted")));
                break;
            }
        }
        samples.push(Sample {
            time: s.time,
            force: w * (s.wall_impulse - j0) / (s.time - t0),
            failed_fraction: s.failed_fraction(),
            energies: whole(s.energies()),
            momentum_z: w * s.momentum()[2],
        });
    }
    let element_map = (0..mesh.elements.len())
        .map(|e| {
            let x = element_nodes(&mesh, e);
            let mut c = [0.0; 3];
            for p in &x {
                for k in 0..3 {
                    c[k] += 0.125 * p[k];
                }
            }
            c[2] -= r;
            let tf = s.failure_times()[e];
            ElementRecord {
                centroid0: c,
                volume0: s.elements[e].v0,
                failed_at: if tf.is_nan() { None } else { Some(tf) },
                p_low: s.states[e].p_low,
                p_high: s.states[e].p_high,
            }
        })
        .collect();
    Ok(ImpactRun {
        element_map,
        config: cfg.clone(),
        samples,
        first_failure: s.first_failure().cloned(),
        ended_early,
        nodes: mesh.nodes.len(),
        elements: mesh.elements.len(),
        steps: s.steps,
        dt0: s.dt0,
        mass: w * s.total_mass(),
        wall_impulse: w * s.wall_impulse,
    })
}

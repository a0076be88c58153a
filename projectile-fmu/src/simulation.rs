//! One [`Simulation::step`] sequencing the modules: integrator kick/drift,
//! neighbour list, continuity + velocity gradient, constitutive update,
//! momentum, contact, second kick, diagnostics.

use crate::contact::{self, ContactEval, ContactParams, FacetSurface, Target};
use crate::diagnostics::{Diagnostics, Energies};
use crate::error::SphError;
use crate::forces::{self, PairCache, PairParams};
use crate::ice::IceModel;
use crate::integrator::{drift, kick};
use crate::kernel::{CubicSpline, KernelKind, QuinticSpline, WendlandC2};
use crate::material::{ConstitutiveModel, MatState, Material, Tippmann};
use crate::neighbours::NeighbourList;
use crate::particles::{self, LatticeOrientation, Particles, Sym, V3};
use crate::symmetry::{Ghosts, Symmetry};
use crate::timestep::{cfl_step, DEFAULT_CFL};
use materials::BulkViscosity;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Default particle spacing (m): 18 particles across the 50 mm reference
/// hailstone, 3,112 particles. The 0.8 ms rigid-wall reference case runs in
/// 14 s on the 2-core machine when it is otherwise idle and 26-42 s when it
/// is shared with other builds, which leaves room for the bar in the coupled
/// case (~1 min). 2.2 mm (6,152 particles) measured 38 s idle (estimated)
/// to 97 s shared; see the crate documentation.
pub const DEFAULT_SPACING: f64 = 2.78e-3;

/// Default normal contact damping, fraction of critical: 1 = critically
/// damped penalty, the penalty analogue of Abaqus/Explicit's kinematic
/// (perfectly inelastic normal) contact. Without it the fragments of the
/// failed stone bounce elastically off the wall one by one and the impulse
/// exceeds `m v` (measured 1.14 m v at the default spacing, 1.10 at 2 mm).
/// Set 0 for elastic verification (Hertz).
pub const DEFAULT_CONTACT_DAMPING: f64 = 1.0;

/// Default backstop distance of the mirror wall over the spacing
/// ([`SimConfig::mirror_backstop`]): half the mirror's natural layer height
/// `dx / 2`, where the pair of a particle and its image is `dx / 2` apart
/// and its repulsion has fallen to about half its peak.
pub const DEFAULT_MIRROR_BACKSTOP: f64 = 0.25;

fn default_mirror_backstop() -> f64 {
    DEFAULT_MIRROR_BACKSTOP
}

/// Owned particles from which the Morton re-sort is on by default
/// ([`SimConfig::reorder_min_particles`]).
pub const REORDER_MIN_PARTICLES: usize = 50_000;

fn default_reorder_min_particles() -> usize {
    REORDER_MIN_PARTICLES
}

/// Evaluates `$body` with `$k` bound to the kernel of `$kind`: one
/// monomorphised copy of the hot loop per kernel (static dispatch), written
/// once.
macro_rules! with_kernel {
    ($kind:expr, |$k:ident| $body:expr) => {
        match $kind {
            KernelKind::Quintic => {
                let $k = QuinticSpline;
                $body
            }
            KernelKind::Cubic => {
                let $k = CubicSpline;
                $body
            }
            KernelKind::Wendland => {
                let $k = WendlandC2;
                $body
            }
        }
    };
}

/// `a_i += f_i / m_i` for every particle: the contact forces `fc` (N) of
/// [`contact::evaluate`] applied to the accelerations, in parallel (each
/// particle its own, so the same for any thread count). Used by the
/// penalty contact and by the mirror wall's backstop (a rigid-wall
/// evaluation: its `x`, `y` components are `+0` and add nothing).
fn add_contact_accelerations(a: &mut [V3], fc: &[V3], mass: &[f64]) {
    a.par_iter_mut()
        .zip(fc.par_iter())
        .zip(mass.par_iter())
        .for_each(|((a, f), m)| {
            a[0] += f[0] / m;
            a[1] += f[1] / m;
            a[2] += f[2] / m;
        });
}

/// The failed particle's density floor over `rho0`. A failed fragment
/// of the granular phase flying apart carries no stress below `rho0` (the
/// failed Tippmann phase takes compressive pressure only, reference eq. 9,
/// and with the Drucker-Prager phase shear only up to `M p = 0`), so
/// flooring its SPH density changes no energy, and it keeps `m / rho`, the
/// particle's volume in the pair sums, finite. Any value below 1 is
/// stress-free; 0.5 is a round one well above the collapse limit 0.05 of
/// the stability check (`Simulation::check`), which a failed particle
/// would otherwise reach merely by flying apart.
pub const FAILED_DENSITY_FLOOR: f64 = 0.5;

/// The density a failed particle is floored at (kg/m^3):
/// [`FAILED_DENSITY_FLOOR`] `* rho0`. Applied in the material update and
/// by the density diffusion's energy booking, which evaluates the same
/// floored density.
pub fn failed_density_floor(rho0: f64) -> f64 {
    FAILED_DENSITY_FLOOR * rho0
}

/// Everything that defines a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimConfig {
    /// Hailstone diameter (m).
    pub diameter: f64,
    /// Impact speed (m/s), along `-z` tilted by `impact_angle_deg`.
    pub velocity: f64,
    /// Angle of the impact velocity from the target normal `-z` (deg),
    /// tilted in the x-z plane: `v = speed (sin a, 0, -cos a)`; in `[0,
    /// 80)`.
    #[serde(default)]
    pub impact_angle_deg: f64,
    /// Lattice spacing (m).
    pub spacing: f64,
    /// Initial gap between the target and the lowest particle's contact
    /// skin (`d0` below its centre) (m). For the lattices the surface of the
    /// filled sphere then starts 0.26-0.47 dx higher (a particle near the
    /// pole and its skin protrude from it); for the relaxed packing within
    /// 0.02 dx of the gap ([`Simulation::sphere_centre`]; docs/solid-phase.md
    /// section 12).
    pub gap: f64,
    /// Kernel.
    pub kernel: KernelKind,
    /// How the lattice sits relative to the impact axis (see
    /// [`particles::LatticeOrientation`]; default oblique).
    pub lattice: LatticeOrientation,
    /// Seed of the relaxed packing (`lattice = Relaxed`; see [`crate::packing`]).
    #[serde(default)]
    pub packing_seed: u64,
    /// Smoothing length over spacing, `h = h_factor dx` (1.0 for the quintic
    /// spline = support 3 dx, about 92 neighbours; 1.2-1.3 is usual for the
    /// 2h-support kernels).
    pub h_factor: f64,
    /// CFL factor of the time step (see [`crate::timestep`]).
    pub cfl: f64,
    /// Monaghan viscosity alpha (0 = off, as in the reference runs).
    pub av_alpha: f64,
    /// Monaghan viscosity beta (0 = off).
    pub av_beta: f64,
    /// Bulk viscosity, linear coefficient `b1` (0 = off, the reference;
    /// 0.06 is Abaqus/Explicit's and the FE stone's default): per particle
    /// `q = rho l b1 c (-div v) + rho (b2 l div v)^2` in compression, `l` the
    /// particle spacing, added to the pressure of the momentum equation only
    /// (Wilkins 1980; Abaqus Theory Manual 3.4.5; the form of
    /// `fe::ul::BulkViscosity`). Its work is booked in
    /// [`crate::diagnostics::Energies::viscous`].
    #[serde(default)]
    pub bulk_viscosity_linear: f64,
    /// Bulk viscosity, quadratic coefficient `b2` (0 = off; Abaqus 1.2).
    #[serde(default)]
    pub bulk_viscosity_quadratic: f64,
    /// Density-diffusion coefficient `delta` of the continuity equation
    /// (delta-SPH, Molteni & Colagrossi 2009; 0 = off, the reference, and
    /// the term is skipped entirely; 0.1 is the literature's value):
    /// `drho_i/dt += delta h c0 sum_j psi_ij . grad_i W_ij V_j`,
    /// [`crate::forces`]. In `[0, 1]`.
    #[serde(default)]
    pub density_diffusion: f64,
    /// Artificial stress epsilon (0 = off; 0.3 typical).
    pub artificial_stress: f64,
    /// Kernel-gradient correction of the velocity gradient.
    pub corrected_gradient: bool,
    /// The ice model.
    pub ice: IceModel,
    /// Contact with the built-in rigid plane `z = 0`.
    pub rigid_wall: bool,
    /// Scale of the penalty stiffness (1 = natural frequency `c / dx`).
    pub penalty_scale: f64,
    /// Normal contact damping, fraction of critical (0 = elastic contact).
    pub contact_damping: f64,
    /// Contact distance over spacing (0.5: the particle's half-width).
    pub contact_distance_factor: f64,
    /// Where a particle's reaction goes on a facet target: its centre's
    /// projection point (the reference) or its `dx x dx` footprint
    /// ([`contact::Footprint`]).
    #[serde(default)]
    pub contact_footprint: contact::Footprint,
    /// How the rigid wall acts ([`contact::Wall`]): the penalty spring (the
    /// default, the reference) or mirror ghost particles across `z = 0`
    /// (rigid wall only).
    #[serde(default)]
    pub contact_wall: contact::Wall,
    /// The mirror wall's backstop ([`contact::Wall::Mirror`]): the penalty
    /// spring of the rigid wall (same stiffness and damping) at the
    /// distance `mirror_backstop * spacing`, on the particles that come
    /// that close to the wall (0 = none: the pure mirror, where such a
    /// particle and its image may pass through each other, an error). The
    /// pair force of a particle and its image `2 z` away falls to zero as
    /// `z -> 0` (the kernel gradient vanishes at `r = 0`; the quintic's
    /// `|W'|` peaks near `r = 0.85 h` and falls linearly below `0.5 h`), so
    /// below about `dx / 4` the image alone no longer holds a particle
    /// that its neighbours drive at the wall (docs/solid-phase.md section
    /// 8). Default [`DEFAULT_MIRROR_BACKSTOP`].
    #[serde(default = "default_mirror_backstop")]
    pub mirror_backstop: f64,
    /// Neighbour-list skin over the kernel support.
    pub skin_factor: f64,
    /// Energy growth that counts as instability, relative to the input energy.
    pub energy_growth_limit: f64,
    /// Keep the particles in Morton (cell) order, re-sorted at every
    /// neighbour-list build (see [`NeighbourList::sort_order`]): a pure
    /// memory-layout optimisation (results change only by the round-off of
    /// the pair-sum order, and stay bit-identical for any thread count).
    /// `true` forces it at any size; with `false` it is still on from
    /// [`Self::reorder_min_particles`] owned particles.
    pub reorder: bool,
    /// Owned-particle count from which the Morton re-sort is on whatever
    /// `reorder` says ([`REORDER_MIN_PARTICLES`] by default: measured
    /// 17 % faster per CPU-second at 82k and 134k particles, equal at 3k
    /// and 24k, docs/performance.md); `usize::MAX` never.
    #[serde(default = "default_reorder_min_particles")]
    pub reorder_min_particles: usize,
    /// The modelled part: the whole stone, or the quarter `x >= 0, y >= 0`
    /// with mirror planes `x = 0`, `y = 0` ([`crate::symmetry`]; normal
    /// impacts only). With the quarter every scalar output (contact force,
    /// impulses, energies, momentum, mass) is that of the whole stone, the
    /// nodal forces on the target those of the quarter.
    #[serde(default)]
    pub symmetry: Symmetry,
    /// Generate the whole stone's particles mirror-symmetric about `x = 0`
    /// and `y = 0` ([`particles::symmetric_quarter`] and its images): the
    /// packing of the quarter model, for the full model it is compared
    /// with. Implied by `symmetry = Quarter`.
    #[serde(default)]
    pub mirror_packing: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            diameter: 0.05,
            velocity: 70.0,
            impact_angle_deg: 0.0,
            spacing: DEFAULT_SPACING,
            gap: 1.0e-4,
            kernel: KernelKind::Quintic,
            lattice: LatticeOrientation::Oblique,
            packing_seed: 0,
            h_factor: 1.0,
            cfl: DEFAULT_CFL,
            av_alpha: 0.0,
            av_beta: 0.0,
            bulk_viscosity_linear: 0.0,
            bulk_viscosity_quadratic: 0.0,
            density_diffusion: 0.0,
            artificial_stress: 0.0,
            corrected_gradient: false,
            ice: IceModel::default(),
            rigid_wall: true,
            penalty_scale: 1.0,
            contact_damping: DEFAULT_CONTACT_DAMPING,
            contact_distance_factor: 0.5,
            contact_footprint: contact::Footprint::Point,
            contact_wall: contact::Wall::Penalty,
            mirror_backstop: DEFAULT_MIRROR_BACKSTOP,
            skin_factor: 0.1,
            energy_growth_limit: 0.05,
            reorder: false,
            reorder_min_particles: REORDER_MIN_PARTICLES,
            symmetry: Symmetry::None,
            mirror_packing: false,
        }
    }
}

impl SimConfig {
    /// Whether the particles are kept in Morton order with `n_owned`
    /// owned particles: `reorder`, or from `reorder_min_particles` on.
    pub fn reorders(&self, n_owned: usize) -> bool {
        self.reorder || n_owned >= self.reorder_min_particles
    }

    /// The initial velocity of the stone: `speed (sin a, 0, -cos a)`.
    pub fn velocity_vector(&self) -> [f64; 3] {
        let a = self.impact_angle_deg.to_radians();
        [self.velocity * a.sin(), 0.0, -self.velocity * a.cos()]
    }

    /// Check the numerical parameters (the ice model checks itself).
    pub fn validate(&self) -> Result<(), SphError> {
        let pos = |n: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SphError::invalid(n, v, "must be finite and > 0"))
            }
        };
        pos("projectile.diameter_m", self.diameter)?;
        pos("projectile.spacing_m", self.spacing)?;
        if !(self.velocity.is_finite() && self.velocity >= 0.0) {
            return Err(SphError::invalid(
                "projectile.velocity_mps",
                self.velocity,
                "must be finite and >= 0",
            ));
        }
        if !(self.impact_angle_deg.is_finite()
            && self.impact_angle_deg >= 0.0
            && self.impact_angle_deg < 80.0)
        {
            return Err(SphError::invalid(
                "projectile.impact_angle_deg",
                self.impact_angle_deg,
                "must be in [0, 80) deg (0 = normal impact)",
            ));
        }
        if self.symmetry == Symmetry::Quarter && self.impact_angle_deg != 0.0 {
            return Err(SphError::invalid(
                "model.symmetry",
                format!("quarter, with projectile.impact_angle_deg = {}", self.impact_angle_deg),
                "the quarter model is for normal impacts only (impact_angle_deg = 0); use model.symmetry = \"none\"",
            ));
        }
        if self.diameter / self.spacing < 5.0 {
            return Err(SphError::invalid(
                "projectile.spacing_m",
                self.spacing,
                &format!(
                    "must give at least 5 particles across the diameter (spacing <= {:e} m)",
                    self.diameter / 5.0
                ),
            ));
        }
        if self.diameter / self.spacing > 400.0 {
            return Err(SphError::invalid(
                "projectile.spacing_m",
                self.spacing,
                &format!(
                    "more than 400 particles across the diameter (spacing >= {:e} m) would need > 33 M particles",
                    self.diameter / 400.0
                ),
            ));
        }
        if !(self.gap.is_finite() && self.gap >= 0.0) {
            return Err(SphError::invalid(
                "projectile.gap_m",
                self.gap,
                "must be >= 0",
            ));
        }
        if !(self.h_factor >= 0.8 && self.h_factor <= 2.0) {
            return Err(SphError::invalid(
                "sph.h_factor",
                self.h_factor,
                "must be in [0.8, 2]",
            ));
        }
        if !(self.cfl > 0.0 && self.cfl <= 2.0) {
            return Err(SphError::invalid("sph.cfl", self.cfl, "must be in (0, 2]"));
        }
        for (n, v) in [
            ("sph.av_alpha", self.av_alpha),
            ("sph.av_beta", self.av_beta),
            ("sph.artificial_stress", self.artificial_stress),
        ] {
            if !(v.is_finite() && (0.0..=10.0).contains(&v)) {
                return Err(SphError::invalid(n, v, "must be in [0, 10]"));
            }
        }
        for (n, v, hi) in [
            ("sph.bulk_viscosity_linear", self.bulk_viscosity_linear, 1.0),
            (
                "sph.bulk_viscosity_quadratic",
                self.bulk_viscosity_quadratic,
                10.0,
            ),
        ] {
            if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                return Err(SphError::invalid(
                    n,
                    v,
                    &format!("must be in [0, {hi}] (0 = off, the reference; Abaqus's defaults are b1 = 0.06, b2 = 1.2)"),
                ));
            }
        }
        if self.contact_wall == contact::Wall::Mirror && !self.rigid_wall {
            return Err(SphError::invalid(
                "contact.wall",
                "mirror, without the rigid wall (contact.rigid_wall = false: a facet target)",
                "the mirror wall is the built-in rigid plane z = 0 only; a facet target takes contact.wall = penalty",
            ));
        }
        if !(self.mirror_backstop.is_finite() && (0.0..0.5).contains(&self.mirror_backstop)) {
            return Err(SphError::invalid(
                "contact.mirror_backstop",
                self.mirror_backstop,
                "must be in [0, 0.5) (times the spacing; 0 = no backstop)",
            ));
        }
        if !(self.density_diffusion.is_finite() && (0.0..=1.0).contains(&self.density_diffusion)) {
            return Err(SphError::invalid(
                "sph.density_diffusion",
                self.density_diffusion,
                "must be in [0, 1] (0 = off, the reference; 0.1 is the delta-SPH literature's value)",
            ));
        }
        if !(self.penalty_scale > 0.0 && self.penalty_scale <= 100.0) {
            return Err(SphError::invalid(
                "contact.penalty_scale",
                self.penalty_scale,
                "must be in (0, 100]",
            ));
        }
        Ok(self.ice.validate()?)
    }

    /// Smoothing length (m).
    pub fn h(&self) -> f64 {
        self.h_factor * self.spacing
    }

    /// Whether the rigid wall is the mirror wall ([`contact::Wall::Mirror`]).
    pub fn mirror_wall(&self) -> bool {
        self.rigid_wall && self.contact_wall == contact::Wall::Mirror
    }

    /// The mirror planes that carry ghosts ([`crate::symmetry`] bits): the
    /// quarter's `x = 0`, `y = 0`, and the mirror wall's `z = 0`.
    pub fn ghost_planes(&self) -> u8 {
        use crate::symmetry::{MIRROR_X, MIRROR_Y, MIRROR_Z};
        let mut planes = 0;
        if self.symmetry == Symmetry::Quarter {
            planes |= MIRROR_X | MIRROR_Y;
        }
        if self.mirror_wall() {
            planes |= MIRROR_Z;
        }
        planes
    }

    /// Whether the bulk viscosity is on.
    pub fn bulk_viscosity(&self) -> bool {
        BulkViscosity {
            linear: self.bulk_viscosity_linear,
            quadratic: self.bulk_viscosity_quadratic,
        }
        .is_on()
    }
}

/// The bulk-viscosity pressure of a material point (Pa, compression
/// positive): `q = rho l b1 c (-div v) + rho (b2 l div v)^2` when `div v =
/// tr L < 0`, else 0 (Abaqus Theory Manual 3.4.5; Wilkins 1980): the one
/// formula of the FE stone's `fe::ul::element_step` too,
/// [`materials::BulkViscosity::pressure`].
pub fn bulk_viscosity_pressure(
    b1: f64,
    b2: f64,
    l: f64,
    c: f64,
    rho: f64,
    vel_grad: &[f64; 9],
) -> f64 {
    let div = vel_grad[0] + vel_grad[4] + vel_grad[8];
    BulkViscosity {
        linear: b1,
        quadratic: b2,
    }
    .pressure(rho, c, l, div)
}

/// The SPH hailstone.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Simulation {
    pub cfg: SimConfig,
    pub particles: Particles,
    pub material: Material,
    pub target: Option<Target>,
    pub nl: NeighbourList,
    /// Pairs within the support of the current step.
    pub pairs: PairCache,
    pub pair: PairParams,
    pub contact_params: ContactParams,
    /// Current time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Pairs within the kernel support summed over the steps taken (each
    /// pair counted from both sides, once per step): the step's pair loops
    /// visit each of them twice (rates, momentum).
    pub pair_visits: u64,
    /// Last time step (s).
    pub dt: f64,
    initial_kinetic: f64,
    plastic: f64,
    /// Energy dissipated by the bulk viscosity and the Monaghan viscosity
    /// (cumulative, the modelled part's).
    viscous: f64,
    work_target: f64,
    contact_out: f64,
    contact: ContactEval,
    min_gap: f64,
    /// Contact impulse on the particles since the start (N s).
    pub impulse_total: V3,
    /// The mirror wall's backstop: its force on the whole stone at the last
    /// evaluation (N, included in the contact force) and the particles it
    /// held ([`SimConfig::mirror_backstop`]; 0 otherwise).
    #[serde(default)]
    pub backstop_force: f64,
    #[serde(default)]
    pub backstop_contacts: usize,
    /// Contact impulse on the particles over the current window (N s).
    pub window_impulse: V3,
    /// Impulse on each surface node over the current window (N s).
    pub window_nodal_impulse: Vec<V3>,
    window_t0: f64,
    diag: Diagnostics,
    /// Failure diagnostics, when enabled ([`Self::enable_failure_log`]).
    #[serde(default)]
    pub failure_log: Option<Box<crate::failure::FailureLog>>,
    /// Wall-clock seconds spent in: neighbour list, pass A (continuity and
    /// velocity gradient), material update, pass B (momentum + contact),
    /// diagnostics.
    #[serde(skip)]
    pub phase_seconds: [f64; 5],
    // scratch (sized once)
    sr2: Vec<Sym>,
    binv: Vec<[f64; 9]>,
    mfull: Vec<[f64; 9]>,
    diss: Vec<f64>,
    /// The density diffusion's part of `drho` per owned particle, and the
    /// elastic energy it removed in the step (J), booked in `viscous` (both
    /// empty when it is off: [`forces::rates`] then records nothing).
    #[serde(default)]
    dif: Vec<f64>,
    #[serde(default)]
    dif_e: Vec<f64>,
    /// Bulk-viscosity pressure `q` per particle (owned + ghosts; empty
    /// when off).
    q_bulk: Vec<f64>,
    /// Acceleration of the viscous terms (bulk + Monaghan) per owned
    /// particle, for their energy booking (empty when both are off).
    a_visc: Vec<V3>,
    e_contact: Vec<f64>,
    f_nodes_prev: Vec<V3>,
    /// Buffer of [`Particles::permute`] (not part of the state).
    #[serde(skip)]
    spare: Particles,
    /// Mirror images of the owned particles near the symmetry planes
    /// (empty without symmetry).
    ghosts: Ghosts,
    /// Centre of the sphere the particles were generated in
    /// ([`Self::sphere_centre`]).
    sphere_centre: Option<V3>,
}

impl Simulation {
    /// The hailstone of `cfg`: a sphere of diameter `D` resting `gap` above
    /// the plane `z = 0`, moving at `-velocity` along `z`, made of the
    /// Tippmann ice of `cfg.ice`, in contact with the rigid wall if
    /// `cfg.rigid_wall` (otherwise with nothing until [`Self::set_surface`]).
    pub fn new(cfg: SimConfig) -> Result<Self, SphError> {
        cfg.validate()?;
        let d0 = cfg.contact_distance_factor * cfg.spacing;
        // lowest particle centre at gap + d0 (its contact "skin" touches at gap)
        let symmetric = cfg.symmetry == Symmetry::Quarter || cfg.mirror_packing;
        let mut pts = if symmetric {
            let q = if cfg.lattice == LatticeOrientation::Relaxed {
                crate::packing::relaxed_quarter(
                    cfg.diameter,
                    cfg.spacing,
                    cfg.packing_seed,
                    cfg.kernel,
                    cfg.h_factor,
                )?
                .0
            } else {
                particles::symmetric_quarter(cfg.diameter, cfg.spacing, cfg.lattice)
            };
            if cfg.symmetry == Symmetry::Quarter {
                q
            } else {
                crate::symmetry::mirror_points(&q)
            }
        } else if cfg.lattice == LatticeOrientation::Relaxed {
            crate::packing::relaxed_sphere(
                cfg.diameter,
                cfg.spacing,
                cfg.packing_seed,
                cfg.kernel,
                cfg.h_factor,
            )?
            .0
        } else {
            let mut pts = particles::lattice_sphere(cfg.diameter, cfg.spacing, [0.0; 3]);
            particles::orient(&mut pts, [0.0; 3], cfg.lattice);
            pts
        };
        let zmin = pts.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
        let cz = cfg.gap + d0 - zmin;
        for p in pts.iter_mut() {
            p[2] += cz;
        }
        let mut p =
            particles::sphere_from_points(pts, cfg.diameter, cfg.ice.rho, cfg.velocity_vector());
        // the quarter carries a quarter of the stone's mass
        let c = cfg.symmetry.copies();
        for m in p.mass.iter_mut() {
            *m /= c;
        }
        let mat = Material::Tippmann(Tippmann::new(&cfg.ice));
        let target = if cfg.rigid_wall {
            Some(Target::RigidWall)
        } else {
            None
        };
        let mut sim = Self::with_particles(cfg, p, mat, target)?;
        sim.sphere_centre = Some([0.0, 0.0, cz]);
        Ok(sim)
    }

    /// A simulation of any particle set and material (verification cases).
    pub fn with_particles(
        cfg: SimConfig,
        particles: Particles,
        material: Material,
        target: Option<Target>,
    ) -> Result<Self, SphError> {
        cfg.validate()?;
        let n = particles.len();
        let cfg_corr = cfg.corrected_gradient;
        if n == 0 {
            return Err(SphError::invalid("particles.count", 0, "must be > 0"));
        }
        if particles.owned() != n {
            return Err(SphError::invalid(
                "particles.n_owned",
                particles.n_owned,
                "a new simulation takes owned particles only (its ghosts are generated)",
            ));
        }
        if cfg.symmetry == Symmetry::Quarter {
            if let Some(q) = particles.x.iter().find(|q| !(q[0] > 0.0 && q[1] > 0.0)) {
                return Err(SphError::invalid(
                    "model.symmetry",
                    format!(
                        "quarter, with a particle at ({:e}, {:e}, {:e})",
                        q[0], q[1], q[2]
                    ),
                    "the quarter model needs every particle in x > 0, y > 0",
                ));
            }
        }
        if cfg.mirror_wall() {
            if let Some(q) = particles.x.iter().find(|q| q[2].is_nan() || q[2] <= 0.0) {
                return Err(SphError::invalid(
                    "contact.wall",
                    format!(
                        "mirror, with a particle at ({:e}, {:e}, {:e})",
                        q[0], q[1], q[2]
                    ),
                    "the mirror wall needs every particle centre above the wall, z > 0",
                ));
            }
        }
        let h = cfg.h();
        let support = cfg.kernel.kappa() * h;
        let skin = cfg.skin_factor * support;
        let rr = (support + skin) / cfg.spacing;
        let stride = (4.0 / 3.0 * std::f64::consts::PI * rr * rr * rr * 1.6) as usize + 16;
        let nl = NeighbourList::new(n, support, skin, stride);
        // ghosts: room for twice the initial set (grows only at rebuilds);
        // the mirror wall's images appear as the stone nears the wall, so
        // its room is that of the stone's lowest layers at contact: the
        // particles within `reach` of the stone's lowest point
        let reach = support + skin;
        let planes = cfg.ghost_planes();
        let zmin = particles
            .x
            .iter()
            .map(|q| q[2])
            .fold(f64::INFINITY, f64::min);
        let n_ghost0 = if planes != 0 {
            particles
                .x
                .iter()
                .map(|&q| crate::symmetry::image_count([q[0], q[1], q[2] - zmin], reach, planes))
                .sum::<usize>()
        } else {
            0
        };
        let cap = 2 * n_ghost0 + if n_ghost0 > 0 { 64 } else { 0 };
        let mut particles = particles;
        particles.reserve(cap);
        let scratch = |v: [f64; 9]| {
            let mut b = Vec::with_capacity(n + cap);
            b.resize(n, v);
            b
        };
        let c = material.wave_speed();
        let bulk_on = cfg.bulk_viscosity();
        let av_on = cfg.av_alpha != 0.0 || cfg.av_beta != 0.0;
        let pair = PairParams {
            h,
            dx: cfg.spacing,
            corrected_gradient: cfg.corrected_gradient,
            av_alpha: cfg.av_alpha,
            av_beta: cfg.av_beta,
            art_eps: cfg.artificial_stress,
            art_n: 4.0,
            c0: c,
            density_diffusion: cfg.density_diffusion,
        };
        let contact_params = ContactParams {
            distance: cfg.contact_distance_factor * cfg.spacing,
            stiffness_per_mass: cfg.penalty_scale * (c / cfg.spacing).powi(2),
            damping_ratio: cfg.contact_damping,
            footprint: cfg.contact_footprint,
            footprint_side: cfg.spacing,
        };
        let cfg_diffusion = cfg.density_diffusion != 0.0;
        let mut sim = Simulation {
            cfg,
            particles,
            material,
            target,
            nl,
            pairs: PairCache::default(),
            pair,
            contact_params,
            time: 0.0,
            steps: 0,
            pair_visits: 0,
            dt: 0.0,
            initial_kinetic: 0.0,
            plastic: 0.0,
            viscous: 0.0,
            work_target: 0.0,
            contact_out: 0.0,
            contact: ContactEval::default(),
            min_gap: f64::INFINITY,
            impulse_total: [0.0; 3],
            backstop_force: 0.0,
            backstop_contacts: 0,
            window_impulse: [0.0; 3],
            window_nodal_impulse: Vec::new(),
            window_t0: 0.0,
            diag: Diagnostics::default(),
            failure_log: None,
            phase_seconds: [0.0; 5],
            sr2: {
                let mut b = Vec::with_capacity(n + cap);
                b.resize(n, [0.0; 6]);
                b
            },
            binv: scratch([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]),
            mfull: if cfg_corr {
                scratch([0.0; 9])
            } else {
                Vec::new()
            },
            diss: vec![0.0; n],
            dif: if cfg_diffusion {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            dif_e: if cfg_diffusion {
                vec![0.0; n]
            } else {
                Vec::new()
            },
            q_bulk: if bulk_on {
                let mut b = Vec::with_capacity(n + cap);
                b.resize(n, 0.0);
                b
            } else {
                Vec::new()
            },
            a_visc: if bulk_on || av_on {
                vec![[0.0; 3]; n]
            } else {
                Vec::new()
            },
            e_contact: vec![0.0; n],
            f_nodes_prev: Vec::new(),
            spare: Particles::default(),
            ghosts: Ghosts::with_capacity(cap),
            sphere_centre: None,
        };
        sim.initialise_stress();
        sim.rebuild_neighbours();
        sim.update_rates();
        sim.refresh_ghosts();
        sim.compute_accelerations();
        sim.initial_kinetic = sim.kinetic_energy();
        sim.check(false)?;
        Ok(sim)
    }

    fn initialise_stress(&mut self) {
        let p = &mut self.particles;
        let (k, r0) = (self.material.bulk_modulus(), self.material.rho0());
        for i in 0..p.owned() {
            p.p[i] = crate::material::pressure(k, r0, p.rho[i]);
            let s = p.s[i];
            let r2 = p.rho[i] * p.rho[i];
            self.sr2[i] = [
                (s[0] - p.p[i]) / r2,
                (s[1] - p.p[i]) / r2,
                (s[2] - p.p[i]) / r2,
                s[3] / r2,
                s[4] / r2,
                s[5] / r2,
            ];
        }
    }

    /// Replace the target by a facet surface (coupled runs). `facets` are
    /// 0-based node indices, 4 per quad; `x`, `v` node by node.
    #[allow(clippy::manual_is_multiple_of)] // MSRV 1.80
    pub fn set_surface(&mut self, facets: &[i32], x: &[f64], v: &[f64]) -> Result<(), SphError> {
        if facets.len() % 4 != 0 || x.len() % 3 != 0 || v.len() != x.len() {
            return Err(SphError::invalid(
                "surface",
                format!("{} facet ints, {} x, {} v", facets.len(), x.len(), v.len()),
                "needs 4 ints per facet and 3 reals per node in surface.x and surface.v",
            ));
        }
        if let Some(bad) = facets.iter().find(|&&k| k < 0) {
            return Err(SphError::invalid(
                "surface.facets",
                bad,
                "node indices must be >= 0",
            ));
        }
        let f: Vec<[u32; 4]> = facets
            .chunks(4)
            .map(|c| [c[0] as u32, c[1] as u32, c[2] as u32, c[3] as u32])
            .collect();
        let xs: Vec<V3> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let vs: Vec<V3> = v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let nn = xs.len();
        if self.cfg.symmetry == Symmetry::Quarter {
            let tol = 1e-9 * self.cfg.diameter;
            if let Some(q) = xs.iter().find(|q| q[0] < -tol || q[1] < -tol) {
                return Err(SphError::invalid(
                    "model.symmetry",
                    format!("quarter, with a target node at ({:e}, {:e}, {:e})", q[0], q[1], q[2]),
                    "a quarter projectile needs the target's quarter x >= 0, y >= 0 (the same symmetry on both units)",
                ));
            }
        }
        if self.cfg.contact_wall == contact::Wall::Mirror {
            return Err(SphError::invalid(
                "contact.wall",
                "mirror, with a facet target (surface)",
                "the mirror wall is the built-in rigid plane z = 0 only; a facet target takes contact.wall = penalty",
            ));
        }
        let mut s = FacetSurface::new(f, xs, vs, self.particles.owned())
            .map_err(|m| SphError::invalid("surface.facets", "(connectivity)", &m))?;
        s.t0 = self.time;
        self.target = Some(Target::Surface(Box::new(s)));
        self.window_nodal_impulse = vec![[0.0; 3]; nn];
        self.f_nodes_prev = vec![[0.0; 3]; nn];
        self.update_rates();
        self.refresh_ghosts();
        self.compute_accelerations();
        Ok(())
    }

    /// Start a communication window at the current time: reset the window
    /// accumulators; for a facet surface, take the node positions and
    /// velocities held over the window.
    pub fn begin_window(&mut self, surface_x: Option<(&[f64], &[f64])>) {
        self.window_t0 = self.time;
        self.window_impulse = [0.0; 3];
        for j in self.window_nodal_impulse.iter_mut() {
            *j = [0.0; 3];
        }
        if let (Some(Target::Surface(s)), Some((x, v))) = (self.target.as_mut(), surface_x) {
            s.set_window(self.time, x, v);
        }
    }

    /// Time-averaged contact force on the particles over the window since
    /// [`Self::begin_window`] (N).
    pub fn window_mean_force(&self) -> V3 {
        let h = self.time - self.window_t0;
        if h > 0.0 {
            [
                self.window_impulse[0] / h,
                self.window_impulse[1] / h,
                self.window_impulse[2] / h,
            ]
        } else {
            let c = self.copies();
            [
                c * self.contact.force[0],
                c * self.contact.force[1],
                c * self.contact.force[2],
            ]
        }
    }

    /// Copies of the modelled part that make the whole stone (1, or 4 for
    /// the quarter).
    pub fn copies(&self) -> f64 {
        self.cfg.symmetry.copies()
    }

    /// Initial centre of the sphere of diameter `cfg.diameter` that
    /// [`Self::new`] filled with particles (the lattice's or the relaxed
    /// packing's centre, which it lifts so that the lowest particle's contact
    /// skin `d0` is at `cfg.gap`); `None` for [`Self::with_particles`]. Its
    /// height minus the radius is where the sphere's lowest point starts: at
    /// gap 0, 0.26-0.47 dx above the wall for the lattices (a particle near
    /// the pole sits almost on the sphere and its skin reaches `d0` beyond
    /// it) and within 0.01 dx of it for the relaxed packing (its outer layer
    /// sits `dx/2` inside the sphere); docs/solid-phase.md section 12.
    pub fn sphere_centre(&self) -> Option<V3> {
        self.sphere_centre
    }

    /// Time at which the lowest point of the filled sphere
    /// ([`Self::sphere_centre`]) reaches the target plane `z = 0` at the
    /// initial normal speed `v cos(impact angle)` (s): the time origin of
    /// the continuum's contact, `s0 / v` after the lowest particle's skin
    /// touches at gap 0 (docs/solid-phase.md section 12); 0 if the sphere
    /// starts on or below the plane; `None` for [`Self::with_particles`].
    pub fn sphere_contact_time(&self) -> Option<f64> {
        let c = self.sphere_centre?;
        let vn = -self.cfg.velocity_vector()[2];
        Some((c[2] - 0.5 * self.cfg.diameter).max(0.0) / vn)
    }

    /// Number of owned (modelled) particles; [`Particles::len`] counts the
    /// ghosts too.
    pub fn n_owned(&self) -> usize {
        self.particles.owned()
    }

    /// Number of ghost particles now.
    pub fn n_ghosts(&self) -> usize {
        self.ghosts.len()
    }

    /// The ghosts now: ghost `g` (particle `n_owned + g`) is the image of
    /// owned particle `source[g]` by the reflection `mask[g]`
    /// ([`crate::symmetry`] bits).
    pub fn ghost_sources(&self) -> (&[u32], &[u8]) {
        (&self.ghosts.source, &self.ghosts.mask)
    }

    /// Quarter model: replace every owned particle that has left `x > 0,
    /// y > 0` by its image; true if there was one. The target's surface is
    /// the quarter's, so a particle outside the quarter would find no facet.
    fn reflect_crossings(&mut self) -> bool {
        use crate::symmetry::{MIRROR_X, MIRROR_Y};
        let n = self.particles.owned();
        let out = self.particles.x[..n]
            .par_iter()
            .any(|q| q[0] < 0.0 || q[1] < 0.0);
        if !out {
            return false;
        }
        for i in 0..n {
            let q = self.particles.x[i];
            let mask =
                if q[0] < 0.0 { MIRROR_X } else { 0 } | if q[1] < 0.0 { MIRROR_Y } else { 0 };
            if mask != 0 {
                self.particles.mirror_in_place(i, mask);
            }
        }
        true
    }

    /// Refresh the ghosts' state from their sources, with the scratch
    /// arrays the pair passes read (`sigma / rho^2`, `B^-1`).
    fn refresh_ghosts(&mut self) {
        if self.ghosts.is_empty() {
            return;
        }
        let n = self.particles.owned();
        self.ghosts.refresh(&mut self.particles);
        self.ghosts.refresh_sym(n, &mut self.sr2);
        self.ghosts.refresh_mat(n, &mut self.binv);
        if !self.q_bulk.is_empty() {
            self.ghosts.refresh_scalar(n, &mut self.q_bulk);
        }
    }

    /// Stable time step now.
    pub fn stable_dt(&self) -> f64 {
        let vmax = self.diag.vmax.max(self.cfg.velocity);
        let c = self.material.wave_speed();
        cfl_step(
            self.cfg.cfl,
            self.pair.h,
            c,
            vmax,
            self.cfg.av_alpha,
            self.cfg.av_beta,
            crate::timestep::bulk_viscosity_speed(
                self.cfg.bulk_viscosity_linear,
                self.cfg.bulk_viscosity_quadratic,
                c,
                self.cfg.spacing,
                self.diag.max_compression_rate,
            ),
        )
    }

    /// Advance to exactly `t_end` with equal stable sub-steps; returns the
    /// number of steps.
    pub fn advance_to(&mut self, t_end: f64) -> Result<usize, SphError> {
        let mut k = 0;
        while self.time < t_end {
            let rem = t_end - self.time;
            let n = (rem / self.stable_dt() - 1e-9).ceil().max(1.0);
            let dt = rem / n;
            self.step(dt)?;
            if n <= 1.0 {
                self.time = t_end;
            }
            k += 1;
        }
        Ok(k)
    }

    /// One explicit step of size `dt` (see [`crate::integrator`]).
    pub fn step(&mut self, dt: f64) -> Result<(), SphError> {
        let f_old = self.contact.force;
        if let Some(Target::Surface(s)) = &self.target {
            self.f_nodes_prev.copy_from_slice(&s.f);
        }
        let n = self.particles.owned();
        kick(&mut self.particles.v[..n], &self.particles.a[..n], 0.5 * dt);
        let w_a = self.contact_power(0.5 * dt);
        let wv_a = self.viscous_power(0.5 * dt);
        drift(&mut self.particles.x[..n], &self.particles.v[..n], dt);
        self.time += dt;
        self.dt = dt;
        self.steps += 1;
        if let Some(Target::Surface(s)) = &mut self.target {
            s.move_to(self.time);
        }
        let t0 = std::time::Instant::now();
        // an owned particle that crossed a mirror plane is replaced by its
        // image (inside the quarter): the neighbour rows then point at the
        // wrong copies, so the list is rebuilt
        let crossed = self.cfg.symmetry == Symmetry::Quarter && self.reflect_crossings();
        if crossed || self.nl.needs_rebuild(&self.particles.x) {
            self.rebuild_neighbours();
        } else {
            self.refresh_ghosts();
        }
        let t1 = std::time::Instant::now();
        self.update_rates();
        self.pair_visits += self.pairs.total() as u64;
        let t2 = std::time::Instant::now();
        self.book_density_diffusion(dt);
        self.update_material(dt);
        self.update_bulk_viscosity();
        if let Some(log) = self.failure_log.as_mut() {
            log.record(self.time, &self.particles);
        }
        self.refresh_ghosts();
        let t3 = std::time::Instant::now();
        self.compute_accelerations();
        let t4 = std::time::Instant::now();
        self.phase_seconds[0] += (t1 - t0).as_secs_f64();
        self.phase_seconds[1] += (t2 - t1).as_secs_f64();
        self.phase_seconds[2] += (t3 - t2).as_secs_f64();
        self.phase_seconds[3] += (t4 - t3).as_secs_f64();
        let w_b = self.contact_power(0.5 * dt);
        let wv_b = self.viscous_power(0.5 * dt);
        // energy the viscosities took from the particles: minus the work of
        // their forces, booked like the contact's (each force times the
        // velocity of the two half kicks that apply it), so the kinetic
        // energy they remove is booked exactly
        self.viscous -= wv_a + wv_b;
        // energy that left the particles through contact: minus the work of
        // the contact forces over the drift, f^n for the first half and
        // f^{n+1} for the second (exactly what the two half kicks apply)
        self.contact_out -= w_a + w_b;
        kick(&mut self.particles.v[..n], &self.particles.a[..n], 0.5 * dt);
        // impulses (trapezoidal, exactly what the two half kicks applied),
        // of the whole stone
        let f_new = self.contact.force;
        let c = self.copies();
        for d in 0..3 {
            let j = c * 0.5 * dt * (f_old[d] + f_new[d]);
            self.window_impulse[d] += j;
            self.impulse_total[d] += j;
        }
        if let Some(Target::Surface(s)) = &self.target {
            for n in 0..s.f.len() {
                let mut jn = [0.0; 3];
                for d in 0..3 {
                    jn[d] = 0.5 * dt * (self.f_nodes_prev[n][d] + s.f[n][d]);
                    self.window_nodal_impulse[n][d] += jn[d];
                }
                self.work_target += jn[0] * s.vel[n][0] + jn[1] * s.vel[n][1] + jn[2] * s.vel[n][2];
            }
        }
        self.plastic += self.diss.iter().sum::<f64>();
        let t5 = std::time::Instant::now();
        let r = self.check(true);
        self.phase_seconds[4] += t5.elapsed().as_secs_f64();
        r
    }

    /// Re-sort the particles into Morton order (when [`SimConfig::reorders`]) and
    /// build the neighbour list. The scratch arrays need no reordering: each
    /// is recomputed from the particle fields before it is read.
    fn rebuild_neighbours(&mut self) {
        let planes = self.cfg.ghost_planes();
        let ghosted = planes != 0;
        let n = self.particles.owned();
        if ghosted {
            // the permutation and the ghost set apply to the owned particles
            self.particles.truncate(n);
        }
        if self.cfg.reorders(n) {
            let perm = self.nl.sort_order(&self.particles.x);
            self.particles.permute(perm, &mut self.spare);
            // sr2 is read by the first force evaluation of a new simulation
            // before any material update: keep it in step with the particles
            if self.steps == 0 {
                self.initialise_stress();
            }
        }
        if ghosted {
            self.ghosts
                .rebuild(&mut self.particles, self.nl.radius(), planes);
            let total = self.particles.len();
            self.sr2.resize(total, [0.0; 6]);
            self.binv
                .resize(total, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
            if !self.mfull.is_empty() {
                self.mfull.resize(total, [0.0; 9]);
            }
            if !self.q_bulk.is_empty() {
                self.q_bulk.resize(total, 0.0);
            }
            self.ghosts.refresh_sym(n, &mut self.sr2);
            self.ghosts.refresh_mat(n, &mut self.binv);
            if !self.q_bulk.is_empty() {
                self.ghosts.refresh_scalar(n, &mut self.q_bulk);
            }
        }
        self.nl.build(&self.particles.x, n);
    }

    fn update_rates(&mut self) {
        let p = &mut self.particles;
        let n_owned = p.owned();
        let pp = &self.pair;
        // the diffusion's rates are recorded only for its energy booking
        // (`dif_e` is empty when it is off: nothing written)
        let dif = if self.dif_e.is_empty() {
            None
        } else {
            if self.dif.len() < n_owned {
                // a state saved before the field existed: sized once
                self.dif.resize(n_owned, 0.0);
            }
            Some(&mut self.dif[..])
        };
        with_kernel!(self.cfg.kernel, |k| forces::rates(
            k,
            pp,
            &p.x,
            &p.v,
            &p.mass,
            &p.rho,
            &self.nl,
            &mut self.pairs,
            &mut p.drho,
            dif,
            &mut p.l,
            &mut self.binv,
            n_owned,
        ))
    }

    /// The elastic energy the density diffusion removes in the step (it
    /// changes `rho` without work): per owned particle `E(rho + dt (drho -
    /// D)) - E(rho + dt drho)` at the state before the material update
    /// (`D` its diffusion rate), summed in particle order into `viscous`
    /// (docs/solid-phase.md section 9). Nothing when the diffusion is off.
    fn book_density_diffusion(&mut self, dt: f64) {
        if self.dif_e.is_empty() {
            return;
        }
        let p = &self.particles;
        let n = p.owned();
        if self.dif_e.len() < n {
            self.dif_e.resize(n, 0.0);
        }
        let mat = &self.material;
        let floor = failed_density_floor(mat.rho0());
        let dif = &self.dif;
        self.dif_e[..n]
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, de)| {
                let st = p.mat_state(i);
                let with = p.rho[i] + dt * p.drho[i];
                let without = with - dt * dif[i];
                // the floor of a failed fragment's density (update_material)
                let e = |r: f64| {
                    mat.elastic_energy(p.mass[i], r.max(if st.failed { floor } else { 0.0 }), &st)
                };
                *de = e(without) - e(with);
            });
        self.viscous += self.dif_e[..n].iter().sum::<f64>();
    }

    fn update_material(&mut self, dt: f64) {
        let p = &mut self.particles;
        let mat = &self.material;
        let art = self.pair.art_eps;
        let floor = failed_density_floor(mat.rho0());
        let n = p.owned();
        (
            p.rho[..n].par_iter_mut(),
            p.drho[..n].par_iter(),
            p.l[..n].par_iter(),
            p.s[..n].par_iter_mut(),
            p.p[..n].par_iter_mut(),
            p.eps_pl[..n].par_iter_mut().zip(
                p.damage[..n]
                    .par_iter_mut()
                    .zip(p.vol_pl[..n].par_iter_mut()),
            ),
            p.rate_pl[..n].par_iter_mut(),
            p.failed[..n].par_iter_mut(),
            self.sr2[..n].par_iter_mut(),
            p.r_art[..n].par_iter_mut(),
            self.diss[..n].par_iter_mut(),
            p.mass[..n].par_iter(),
        )
            .into_par_iter()
            .for_each(
                |(rho, drho, l, s, pr, (eps, (damage, vol_pl)), rate, failed, sr2, ra, diss, m)| {
                    *rho += dt * drho;
                    let mut st = MatState {
                        s: *s,
                        p: *pr,
                        eps_pl: *eps,
                        rate: *rate,
                        failed: *failed,
                        damage: *damage,
                        vol_pl: *vol_pl,
                    };
                    if *failed && *rho < floor {
                        // a fragment of the granular phase flying apart
                        // (see failed_density_floor); with ductile pressure
                        // (tensile_pressure = "ductile") it carries -p_max:
                        // its volumetric memory moves with the floor so that
                        // the elastic strain rho / rho_ref, hence the
                        // pressure, is unchanged
                        if st.vol_pl > 0.0 {
                            st.vol_pl -= (floor / *rho).ln();
                        }
                        *rho = floor;
                    }
                    let dvol = mat.update(*rho, l, dt, &mut st);
                    *diss = dvol * m / *rho;
                    *s = st.s;
                    *pr = st.p;
                    *eps = st.eps_pl;
                    *rate = st.rate;
                    *failed = st.failed;
                    *damage = st.damage;
                    *vol_pl = st.vol_pl;
                    let r2 = *rho * *rho;
                    *sr2 = [
                        (st.s[0] - st.p) / r2,
                        (st.s[1] - st.p) / r2,
                        (st.s[2] - st.p) / r2,
                        st.s[3] / r2,
                        st.s[4] / r2,
                        st.s[5] / r2,
                    ];
                    if art != 0.0 {
                        *ra = forces::artificial_stress(art, sr2);
                    }
                },
            );
    }

    /// The bulk viscosity (Wilkins 1980; Abaqus Theory Manual 3.4.5, the
    /// form of `fe::ul::element_step`): per owned particle in compression
    /// (`div v = tr L < 0`, `L` of pass A) `q = rho l b1 c (-div v) + rho (b2
    /// l div v)^2`, `c = sqrt((K + 4G/3) / rho)` of the current density and
    /// `l` = the initial particle spacing `dx` (the particle's own size, as
    /// the element's characteristic length is the FE element's; the kernel
    /// support, 3 dx for the quintic, would smear the shock over three
    /// times the length). `q` is subtracted from the diagonal of `sigma /
    /// rho^2` of the momentum equation only: the material's stored stress
    /// (and its elastic energy, failure, plasticity) never sees it.
    fn update_bulk_viscosity(&mut self) {
        if self.q_bulk.is_empty() {
            return;
        }
        let p = &self.particles;
        let n = p.owned();
        let (b1, b2) = (
            self.cfg.bulk_viscosity_linear,
            self.cfg.bulk_viscosity_quadratic,
        );
        let lc = self.cfg.spacing;
        let c0 = self.material.wave_speed();
        let rho0 = self.material.rho0();
        self.q_bulk[..n]
            .par_iter_mut()
            .zip(self.sr2[..n].par_iter_mut())
            .zip(p.l[..n].par_iter().zip(p.rho[..n].par_iter()))
            .for_each(|((q, sr2), (l, &rho))| {
                *q = bulk_viscosity_pressure(b1, b2, lc, c0 * (rho0 / rho).sqrt(), rho, l);
                if *q != 0.0 {
                    let qr = *q / (rho * rho);
                    sr2[0] -= qr;
                    sr2[1] -= qr;
                    sr2[2] -= qr;
                }
            });
    }

    /// The bulk-viscosity pressures of the owned particles of the last
    /// step (Pa, compression positive; empty when the bulk viscosity is
    /// off).
    pub fn bulk_viscosity_pressures(&self) -> &[f64] {
        let n = self.particles.owned().min(self.q_bulk.len());
        &self.q_bulk[..n]
    }

    /// `fdt * sum_i m_i a_visc_i . v_i`: the power of the viscous forces
    /// (bulk and Monaghan) on the owned particles times `fdt`.
    fn viscous_power(&self, fdt: f64) -> f64 {
        if self.a_visc.is_empty() {
            return 0.0;
        }
        let p = &self.particles;
        let n = p.owned();
        // sequential: a fixed summation order for any thread count
        let mut w = 0.0;
        for i in 0..n {
            let (a, v) = (self.a_visc[i], p.v[i]);
            w += p.mass[i] * (a[0] * v[0] + a[1] * v[1] + a[2] * v[2]);
        }
        fdt * w
    }

    fn compute_accelerations(&mut self) {
        let p = &mut self.particles;
        let n_owned = p.owned();
        let pp = &self.pair;
        if pp.corrected_gradient {
            // M_i = (sigma_i / rho_i^2) B_i^-1
            self.mfull
                .par_iter_mut()
                .zip(self.sr2.par_iter().zip(self.binv.par_iter()))
                .for_each(|(m, (s, b))| {
                    let sm = [s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2]];
                    for r in 0..3 {
                        for c in 0..3 {
                            m[r * 3 + c] = sm[r * 3] * b[c]
                                + sm[r * 3 + 1] * b[3 + c]
                                + sm[r * 3 + 2] * b[6 + c];
                        }
                    }
                });
            with_kernel!(self.cfg.kernel, |k| forces::accelerations_corrected(
                k,
                pp,
                &p.x,
                &p.v,
                &p.rho,
                &self.mfull,
                &p.r_art,
                &self.pairs,
                &mut p.a,
                n_owned,
            ))
        } else {
            with_kernel!(self.cfg.kernel, |k| forces::accelerations(
                k,
                pp,
                &p.x,
                &p.v,
                &p.rho,
                &self.sr2,
                &p.r_art,
                &self.pairs,
                &mut p.a,
                n_owned,
            ))
        }
        if self.cfg.mirror_wall() {
            // the wall is what the mirror images exert (the pair passes'
            // accelerations so far), plus the backstop's spring on the
            // particles within its distance
            let mut ev = contact::mirror_wall(
                &p.x[..n_owned],
                &p.a[..n_owned],
                &p.mass[..n_owned],
                self.contact_params.distance,
                self.cfg.symmetry == Symmetry::Quarter,
            );
            if self.cfg.mirror_backstop > 0.0 {
                let cp = ContactParams {
                    distance: self.cfg.mirror_backstop * self.cfg.spacing,
                    ..self.contact_params
                };
                let b = contact::evaluate(
                    &mut Target::RigidWall,
                    &cp,
                    &p.x[..n_owned],
                    &p.v[..n_owned],
                    &p.mass[..n_owned],
                    &mut p.fc[..n_owned],
                    &mut self.e_contact[..n_owned],
                );
                if b.n_contact > 0 {
                    add_contact_accelerations(
                        &mut p.a[..n_owned],
                        &p.fc[..n_owned],
                        &p.mass[..n_owned],
                    );
                    ev.force[2] += b.force[2];
                    ev.energy = b.energy;
                    ev.damping_power = b.damping_power;
                }
                self.backstop_force = self.copies() * b.force[2];
                self.backstop_contacts = b.n_contact;
            }
            self.contact = ev;
            self.min_gap = self.min_gap.min(self.contact.worst_gap);
        } else if let Some(t) = self.target.as_mut() {
            self.contact = contact::evaluate(
                t,
                &self.contact_params,
                &p.x[..n_owned],
                &p.v[..n_owned],
                &p.mass[..n_owned],
                &mut p.fc[..n_owned],
                &mut self.e_contact[..n_owned],
            );
            if self.contact.n_contact > 0 {
                self.min_gap = self
                    .min_gap
                    .min(if self.contact.worst_particle == usize::MAX {
                        self.contact_params.distance
                    } else {
                        self.contact.worst_gap.min(self.contact_params.distance)
                    });
                add_contact_accelerations(
                    &mut p.a[..n_owned],
                    &p.fc[..n_owned],
                    &p.mass[..n_owned],
                );
            }
        }
        if !self.a_visc.is_empty() {
            // the viscous part of the accelerations just applied, for the
            // energy booking only
            let p = &self.particles;
            let none: &[f64] = &[];
            forces::viscous_accelerations(
                &self.pair,
                &p.x,
                &p.v,
                &p.rho,
                if self.q_bulk.is_empty() {
                    none
                } else {
                    &self.q_bulk
                },
                if self.pair.corrected_gradient {
                    Some(&self.binv[..])
                } else {
                    None
                },
                &self.pairs,
                &mut self.a_visc[..n_owned],
            );
        }
    }

    /// `fdt * sum_i f_i . v_i` over the particles in contact.
    fn contact_power(&self, fdt: f64) -> f64 {
        if self.contact.n_contact == 0 {
            return 0.0;
        }
        let p = &self.particles;
        let mut w = 0.0;
        for i in 0..p.owned() {
            let f = p.fc[i];
            if f[0] != 0.0 || f[1] != 0.0 || f[2] != 0.0 {
                let v = p.v[i];
                w += f[0] * v[0] + f[1] * v[1] + f[2] * v[2];
            }
        }
        fdt * w
    }

    fn kinetic_energy(&self) -> f64 {
        let p = &self.particles;
        let mut e = 0.0;
        for i in 0..p.owned() {
            let v = p.v[i];
            e += 0.5 * p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
        e
    }

    /// Recompute the diagnostics and check for instability.
    fn check(&mut self, growth: bool) -> Result<(), SphError> {
        let p = &self.particles;
        let mut ke = 0.0;
        let mut el = 0.0;
        let mut mom = [0.0; 3];
        let mut vmax2: f64 = 0.0;
        let mut rate_max: f64 = 0.0;
        let mut failed = 0;
        let mut failed_mass = 0.0;
        let mut mass = 0.0;
        let unstable = |i: usize, q: &str, v: f64, why: &str| SphError::Unstable {
            time: self.time,
            step: self.steps,
            particle: i,
            quantity: q.to_string(),
            value: v,
            reason: why.to_string(),
        };
        // first: a crossing makes the particle and its image pass through
        // each other, which the checks below would report as a collapse
        if self.cfg.mirror_wall() && self.contact.worst_gap < 0.0 {
            return Err(unstable(
                self.contact.worst_particle,
                "height of the particle centre above the mirror wall z = 0 (m)",
                self.contact.worst_gap,
                "the particle centre crossed the mirror wall (penetration: the particle and its image passed through each other); lower sph.cfl",
            ));
        }
        for i in 0..p.owned() {
            let v = p.v[i];
            let x = p.x[i];
            let s = p.s[i];
            let finite = v
                .iter()
                .chain(x.iter())
                .chain(s.iter())
                .all(|c| c.is_finite())
                && p.rho[i].is_finite()
                && p.p[i].is_finite();
            if !finite {
                let (q, val) = if !x.iter().all(|c| c.is_finite()) {
                    ("position", x[0] + x[1] + x[2])
                } else if !v.iter().all(|c| c.is_finite()) {
                    ("velocity", v[0] + v[1] + v[2])
                } else if !p.rho[i].is_finite() {
                    ("density", p.rho[i])
                } else if !p.p[i].is_finite() {
                    ("pressure", p.p[i])
                } else {
                    ("deviatoric stress", s.iter().sum())
                };
                return Err(unstable(i, q, val, "not finite"));
            }
            let x_r = p.rho[i] / self.material.rho0();
            let bad = if p.failed[i] {
                x_r < 0.05
            } else {
                !(0.05..20.0).contains(&x_r)
            };
            if bad {
                return Err(unstable(
                    i,
                    "density ratio rho/rho0",
                    x_r,
                    "outside [0.05, 20]: the particle has collapsed or exploded",
                ));
            }
            let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            ke += 0.5 * p.mass[i] * v2;
            let l = &p.l[i];
            rate_max = rate_max.max(-(l[0] + l[4] + l[8]));
            vmax2 = vmax2.max(v2);
            for d in 0..3 {
                mom[d] += p.mass[i] * v[d];
            }
            el += self
                .material
                .elastic_energy(p.mass[i], p.rho[i], &p.mat_state(i));
            mass += p.mass[i];
            if p.failed[i] {
                failed += 1;
                failed_mass += p.mass[i];
            }
        }
        if self.contact.n_contact > 0 && self.contact.worst_gap < 0.0 {
            return Err(unstable(
                self.contact.worst_particle,
                "gap to the contact surface (m)",
                self.contact.worst_gap,
                "the particle centre crossed the surface: raise contact.penalty_scale or lower sph.cfl",
            ));
        }
        let contact = self.contact_out;
        let e0 = if growth { self.initial_kinetic } else { ke };
        let total = ke + el + self.plastic + contact + self.viscous;
        let en = Energies {
            kinetic: ke,
            elastic: el,
            plastic: self.plastic,
            contact,
            viscous: self.viscous,
            initial_kinetic: e0,
            numerical_loss: e0 - total,
        };
        if growth && total > e0 * (1.0 + self.cfg.energy_growth_limit) + 1e-12 {
            return Err(unstable(
                usize::MAX,
                "total energy (J)",
                total,
                &format!(
                    "grew above the input {e0:.6e} J by more than {:.0}%",
                    100.0 * self.cfg.energy_growth_limit
                ),
            ));
        }
        let n = p.owned();
        // the whole stone's totals (x 4 for the quarter)
        let c = self.copies();
        let en = Energies {
            kinetic: c * en.kinetic,
            elastic: c * en.elastic,
            plastic: c * en.plastic,
            contact: c * en.contact,
            viscous: c * en.viscous,
            initial_kinetic: c * en.initial_kinetic,
            numerical_loss: c * en.numerical_loss,
        };
        let f = self.contact.force;
        self.diag = Diagnostics {
            time: self.time,
            steps: self.steps,
            dt: self.dt,
            energies: en,
            failed,
            failed_fraction: if mass > 0.0 { failed_mass / mass } else { 0.0 },
            // the whole stone's x and y momentum vanish by symmetry
            momentum: if self.cfg.symmetry == Symmetry::Quarter {
                [0.0, 0.0, c * mom[2]]
            } else {
                [c * mom[0], c * mom[1], c * mom[2]]
            },
            vmax: vmax2.sqrt(),
            contact_force: [c * f[0], c * f[1], c * f[2]],
            n_contact: self.contact.n_contact,
            min_gap: self.min_gap,
            neighbour_builds: self.nl.builds,
            mean_neighbours: self.nl.total() as f64 / n as f64,
            max_compression_rate: rate_max,
        };
        Ok(())
    }

    /// Start recording where and when the stone fails
    /// ([`crate::failure::FailureLog`]) at tension `p_max` of the ice
    /// model, to `t_end` every `sample_dt`, following `probes` (ids).
    pub fn enable_failure_log(&mut self, t_end: f64, sample_dt: f64, probes: Vec<u32>) {
        self.failure_log = Some(Box::new(crate::failure::FailureLog::new(
            &self.particles,
            self.cfg.ice.p_max,
            self.cfg.diameter,
            self.cfg.spacing,
            t_end,
            sample_dt,
            probes,
        )));
    }

    /// The diagnostics of the last step.
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diag
    }

    /// Nodal forces on the target of the last evaluation (empty for the wall).
    pub fn nodal_forces(&self) -> &[V3] {
        match &self.target {
            Some(Target::Surface(s)) => &s.f,
            _ => &[],
        }
    }

    /// Mean number of neighbours within the kernel support (not the skin).
    pub fn neighbours_in_support(&self) -> f64 {
        self.pairs.total() as f64 / self.particles.owned() as f64
    }

    /// Mean number of neighbours within the support over the steps taken
    /// (0 before the first step).
    pub fn neighbours_mean(&self) -> f64 {
        if self.steps == 0 {
            return 0.0;
        }
        self.pair_visits as f64 / (self.steps as f64 * self.particles.owned() as f64)
    }

    /// Total mass of the whole stone (kg).
    pub fn mass(&self) -> f64 {
        self.copies() * self.particles.total_mass()
    }

    /// Build the ice material from an [`IceModel`].
    pub fn tippmann(ice: &IceModel) -> Material {
        Material::Tippmann(Tippmann::new(ice))
    }
}

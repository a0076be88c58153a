//! The composite plate: a flat rectangular laminate of solid hexahedra
//! (`fe::Mesh::block`, `elements_per_ply` element layers per ply), each
//! ply an orthotropic [`PlyElement`] rotated to its angle, on the shared
//! explicit solver `fe::ExplicitSolid` (lumped mass, central differences
//! with the stable step, Flanagan-Belytschko hourglass control).
//!
//! Frame (docs/interface.md): the top skin is the plane `z = 0` (outward
//! normal `+z`), the laminate fills `-h <= z <= 0`, centred on the z axis.
//! The first ply of the layup is the top one. Edges: the four edge faces
//! have `u_z = 0` and zero tangential displacement (simply supported; they
//! rotate freely about the edge) or all displacements zero (clamped).
//! With `quarter = true` only the quadrant `x, y >= 0` is modelled with
//! symmetry planes `u_x = 0` at `x = 0` and `u_y = 0` at `y = 0` (valid for
//! a laminate and a load symmetric about both planes, e.g. cross-ply under
//! pressure): a cheaper model for the verification tests.

use fe::cohesive::{CohesiveInterfaces, CohesivePoint, Integration};
use fe::{plane_face, Energies, ExplicitSolid, Face, Material, Mesh, SolidParams, SolidState};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::delamination;
use crate::element::PlyElement;
use crate::error::{PlateError, Result};
use crate::hashin::{Mode, PlyState};
use crate::layup::Layup;
use crate::ply::PlyMaterial;

/// Communication steps per through-thickness period of an element layer
/// that a coupled run needs ([`Plate::max_communication_step`]). Measured
/// (docs/validation/plate.md, "The stone no coarser than the plate, and the
/// coupling step"; 4 mm panel, 0.5 mm plies, period 0.57 us, 25 m/s): at
/// 2.85 steps per period (0.2 us) the held contact force rings the plies
/// and damages 962-2,856 mm^2; at 5.7 and 11.4 (0.1, 0.05 us) 12.5 mm^2 at
/// the same force. 5 lies between the two measured sides, on the safe one.
pub const STEPS_PER_THROUGH_THICKNESS_PERIOD: f64 = 5.0;

/// Edge support of the plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Edges {
    Clamped,
    SimplySupported,
}

impl Edges {
    /// Parse `"clamped"` / `"simply-supported"`.
    pub fn parse(s: &str) -> Result<Self> {
        match s.trim() {
            "clamped" => Ok(Edges::Clamped),
            "simply-supported" => Ok(Edges::SimplySupported),
            other => Err(PlateError::range(
                "plate.edges",
                format!("\"{other}\""),
                "\"clamped\" or \"simply-supported\"",
            )),
        }
    }

    /// The parameter text.
    pub fn as_str(self) -> &'static str {
        match self {
            Edges::Clamped => "clamped",
            Edges::SimplySupported => "simply-supported",
        }
    }
}

/// Everything that defines a plate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlateParams {
    /// Plate length along x (m).
    pub length_x_m: f64,
    /// Plate length along y (m).
    pub length_y_m: f64,
    /// Thickness of one ply (m).
    pub ply_thickness_m: f64,
    /// Stacking sequence, top ply first (see [`Layup::parse`]).
    pub layup_deg: String,
    /// Edge support.
    pub edges: Edges,
    /// The ply material.
    pub ply: PlyMaterial,
    /// Elements along x and y (even, so that a node sits at the centre).
    pub elements_x: usize,
    pub elements_y: usize,
    /// Element layers per ply (>= 1).
    pub elements_per_ply: usize,
    /// Hourglass control: `true` the physical (incompatible-mode)
    /// stiffness of `fe::hourglass` from each ply's stiffness (exact
    /// bending of the flat ply elements); `false` Flanagan-Belytschko with
    /// `hourglass_coefficient` (locks in bending for flat elements).
    pub physical_hourglass: bool,
    /// Flanagan-Belytschko hourglass coefficient (when not physical).
    pub hourglass_coefficient: f64,
    /// Safety factor on the stable step.
    pub dt_safety: f64,
    /// Hashin damage on (false: linear elastic plies).
    pub damage: bool,
    /// Model the quadrant `x, y >= 0` with symmetry planes.
    pub quarter: bool,
    /// With damage and the physical hourglass: the hourglass stiffness
    /// degrades with the element's damage (see
    /// [`PlyElement::hourglass_weights_of`]) and failed elements are eroded
    /// (see `PlyElement`'s `erode_at`) (`true`), or the hourglass stays
    /// that of the intact ply and nothing erodes (`false`, default: the
    /// verified model; measured to store 20-35 % of the work in the
    /// hourglass modes of damaged elements, docs/targets.md). Not yet the
    /// default: the coupled reference case stops earlier with it
    /// (docs/targets.md, "Mechanism of the first damage").
    #[serde(default)]
    pub damaged_hourglass: bool,
    /// Crack closure of the matrix damage (`true`, see
    /// [`crate::HashinPly::with_crack_closure`]) or matrix damage softening
    /// the normal moduli in compression too (`false`, default).
    #[serde(default)]
    pub crack_closure: bool,
    /// Weight of the longitudinal shear in the fibre-tension mode: 1
    /// Hashin (1980, default), 0 Hashin-Rotem (see
    /// [`crate::HashinPly::with_fibre_shear`]).
    #[serde(default = "one")]
    pub fibre_shear_alpha: f64,
    /// In-situ `Y_T`, `S_L` per ply from its block thickness and position
    /// (Camanho et al. 2006, [`crate::insitu`]; `false`, default: the
    /// material file's unidirectional strengths).
    #[serde(default)]
    pub in_situ_strengths: bool,
    /// Elements larger than `2 G E / X^2`: the Bazant-Oh strength
    /// (`true`, default) or onset at the full strength with an immediate
    /// drop (`false`; [`crate::HashinPly::with_strength_reduction`]).
    #[serde(default = "yes")]
    pub strength_reduction: bool,
    /// Cohesive interfaces that open at every ply interface (`true`; each
    /// ply's element block has its own nodes, joined by the 8-node
    /// interface elements of [`fe::cohesive`] with the material file's
    /// interface values), or perfectly bonded plies with only the
    /// delamination onset criterion of [`crate::delamination`] (`false`,
    /// default).
    #[serde(default)]
    pub cohesive: bool,
    /// With `cohesive`: Turon et al.'s (2007) engineering solution for
    /// coarse meshes (`true`): the interface strengths lowered so that each
    /// cohesive zone spans `cohesive_zone_elements` in-plane elements,
    /// toughnesses kept ([`fe::cohesive::CohesiveLaw::with_zone_resolution`]);
    /// `false` (default): the material file's strengths.
    #[serde(default)]
    pub cohesive_strength_reduction: bool,
    /// Elements per cohesive zone `N_e` of the strength reduction (default
    /// 3, Turon et al. 2007).
    #[serde(default = "three")]
    pub cohesive_zone_elements: f64,
    /// With `cohesive`: viscosity `mu` (s) of the interface damage, Gao &
    /// Bower's (2004) `d_v' = (d - d_v) / mu` with the tractions on `d_v`
    /// ([`fe::cohesive`], "Viscous regularisation"); 0 (default): the
    /// inviscid law, bit for bit.
    #[serde(default)]
    pub cohesive_viscosity_s: f64,
}

fn three() -> f64 {
    3.0
}

fn yes() -> bool {
    true
}

fn one() -> f64 {
    1.0
}

impl Default for PlateParams {
    /// A 150 x 100 mm quasi-isotropic IM7/8552 panel, 8 plies of 0.5 mm
    /// (4 mm), simply supported, 2.5 mm elements in plane.
    fn default() -> Self {
        PlateParams {
            length_x_m: 0.15,
            length_y_m: 0.10,
            ply_thickness_m: 0.5e-3,
            layup_deg: "45,0,-45,90,90,-45,0,45".into(),
            edges: Edges::SimplySupported,
            ply: PlyMaterial::im7_8552(),
            elements_x: 60,
            elements_y: 40,
            elements_per_ply: 1,
            physical_hourglass: true,
            hourglass_coefficient: 0.05,
            dt_safety: 0.9,
            damage: true,
            quarter: false,
            damaged_hourglass: false,
            crack_closure: false,
            fibre_shear_alpha: 1.0,
            in_situ_strengths: false,
            strength_reduction: true,
            cohesive: false,
            cohesive_strength_reduction: false,
            cohesive_zone_elements: 3.0,
            cohesive_viscosity_s: 0.0,
        }
    }
}

/// Allowed ranges of the plate parameters.
pub mod ranges {
    pub const LENGTH_M: (f64, f64) = (1e-3, 10.0);
    pub const PLY_THICKNESS_M: (f64, f64) = (1e-6, 0.1);
    pub const ELEMENTS: (usize, usize) = (2, 2000);
    pub const ELEMENTS_PER_PLY: (usize, usize) = (1, 16);
    pub const HOURGLASS: (f64, f64) = (0.0, 1.0);
    pub const DT_SAFETY: (f64, f64) = (0.05, 1.0);
    /// Viscosity of the interface damage (s), both ends included.
    pub const COHESIVE_VISCOSITY_S: (f64, f64) = (0.0, 1.0);
}

impl PlateParams {
    /// Check every parameter; returns the parsed layup.
    pub fn validate(&self) -> Result<Layup> {
        let f = |name: &str, v: f64, (lo, hi): (f64, f64), unit: &str| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(PlateError::range(
                    name,
                    v,
                    &format!("[{lo:e}, {hi:e}] {unit}"),
                ))
            }
        };
        f("plate.length_x_m", self.length_x_m, ranges::LENGTH_M, "m")?;
        f("plate.length_y_m", self.length_y_m, ranges::LENGTH_M, "m")?;
        f(
            "plate.ply_thickness_m",
            self.ply_thickness_m,
            ranges::PLY_THICKNESS_M,
            "m",
        )?;
        let (lo, hi) = ranges::ELEMENTS;
        for (name, n) in [
            ("plate.elements_x", self.elements_x),
            ("plate.elements_y", self.elements_y),
        ] {
            if !(lo..=hi).contains(&n) || n % 2 != 0 {
                return Err(PlateError::range(
                    name,
                    n,
                    &format!("an even number in {lo}..={hi} (a node at the centre)"),
                ));
            }
        }
        let (lo, hi) = ranges::ELEMENTS_PER_PLY;
        if !(lo..=hi).contains(&self.elements_per_ply) {
            return Err(PlateError::range(
                "plate.elements_per_ply",
                self.elements_per_ply,
                &format!("{lo}..={hi}"),
            ));
        }
        if !(0.0..=1.0).contains(&self.fibre_shear_alpha) {
            return Err(PlateError::range(
                "plate.fibre_shear_alpha",
                self.fibre_shear_alpha,
                "[0, 1] (1 Hashin 1980, 0 Hashin-Rotem)",
            ));
        }
        if self.in_situ_strengths && self.ply.G_IIc_Jpm2.is_none() {
            return Err(PlateError::Input(format!(
                "plate.in_situ_strengths needs G_IIc_Jpm2 in the ply material file ({})",
                self.ply.name
            )));
        }
        let (lo, hi) = ranges::COHESIVE_VISCOSITY_S;
        if !(self.cohesive_viscosity_s.is_finite()
            && (lo..=hi).contains(&self.cohesive_viscosity_s))
        {
            return Err(PlateError::range(
                "plate.cohesive_viscosity_s",
                self.cohesive_viscosity_s,
                &format!("[{lo}, {hi}] s (0: no viscous regularisation)"),
            ));
        }
        if self.cohesive {
            self.cohesive_law()?;
        }
        f(
            "plate.hourglass_coefficient",
            self.hourglass_coefficient,
            ranges::HOURGLASS,
            "",
        )?;
        if !(self.dt_safety > ranges::DT_SAFETY.0 && self.dt_safety <= ranges::DT_SAFETY.1) {
            return Err(PlateError::range(
                "plate.dt_safety",
                self.dt_safety,
                "(0.05, 1]",
            ));
        }
        self.ply.validate()?;
        Layup::parse(&self.layup_deg)
    }

    /// The traction-separation law of the cohesive interfaces: strengths
    /// `ZT`, `ZS`, the interface toughnesses and B-K exponent of the
    /// material file, the penalty from the file or `50 E3 / t_ply` (Turon
    /// et al. 2007, eq. 14).
    pub fn cohesive_law(&self) -> Result<fe::cohesive::CohesiveLaw> {
        let m = &self.ply;
        let need = |v: Option<f64>, name: &str| {
            v.ok_or_else(|| {
                PlateError::Input(format!(
                    "plate.cohesive needs {name} in the ply material file ({})",
                    m.name
                ))
            })
        };
        let g1 = need(m.interface_G_Ic_Jpm2, "interface_G_Ic_Jpm2")?;
        let g2 = need(m.interface_G_IIc_Jpm2, "interface_G_IIc_Jpm2")?;
        let eta = need(m.interface_BK_eta, "interface_BK_eta")?;
        let k = m.interface_penalty_Npm3.unwrap_or_else(|| {
            fe::cohesive::CohesiveLaw::turon_penalty(m.E2_Pa, self.ply_thickness_m)
        });
        let law = fe::cohesive::CohesiveLaw::new(k, m.ZT_Pa, m.ZS_Pa, g1, g2, eta)
            .and_then(|l| l.with_viscosity(self.cohesive_viscosity_s))
            .map_err(|e| PlateError::Input(format!("plate.cohesive: {e}")))?;
        if !self.cohesive_strength_reduction {
            return Ok(law);
        }
        let n_e = self.cohesive_zone_elements;
        if !(n_e.is_finite() && (1.0..=100.0).contains(&n_e)) {
            return Err(PlateError::range(
                "plate.cohesive_zone_elements",
                n_e,
                "[1, 100]",
            ));
        }
        law.with_zone_resolution(m.E2_Pa, n_e, self.interface_element_length())
            .map_err(|e| PlateError::Input(format!("plate.cohesive_strength_reduction: {e}")))
    }

    /// In-plane length of the interface elements for the cohesive zone
    /// (m): the larger side of a cell.
    pub fn interface_element_length(&self) -> f64 {
        let f = if self.quarter { 0.5 } else { 1.0 };
        (f * self.length_x_m / self.elements_x as f64)
            .max(f * self.length_y_m / self.elements_y as f64)
    }

    /// The cohesive zone against the mesh (Turon et al. 2007): mode I and
    /// mode II zone lengths `M E2 G_c / tau^2` (m, `M = 9 pi / 32`) of the
    /// interface law in use, and the elements per zone `N_e = l_cz / l_e`
    /// of each; `None` without cohesive interfaces or interface values.
    pub fn cohesive_zone(&self) -> Option<CohesiveZone> {
        if !self.cohesive {
            return None;
        }
        let law = self.cohesive_law().ok()?;
        let e = self.ply.E2_Pa;
        let le = self.interface_element_length();
        let (l1, l2) = (
            law.cohesive_zone_length(e),
            law.cohesive_zone_length_shear(e),
        );
        Some(CohesiveZone {
            length_mode_i_m: l1,
            length_mode_ii_m: l2,
            elements_mode_i: l1 / le,
            elements_mode_ii: l2 / le,
            normal_strength_Pa: law.normal_strength,
            shear_strength_Pa: law.shear_strength,
        })
    }

    /// Total thickness (m).
    pub fn thickness(&self, layup: &Layup) -> f64 {
        layup.len() as f64 * self.ply_thickness_m
    }
}

/// A cohesive zone against the mesh ([`PlateParams::cohesive_zone`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub struct CohesiveZone {
    pub length_mode_i_m: f64,
    pub length_mode_ii_m: f64,
    pub elements_mode_i: f64,
    pub elements_mode_ii: f64,
    /// The strengths of the law in use (reduced with
    /// `cohesive_strength_reduction`).
    pub normal_strength_Pa: f64,
    pub shear_strength_Pa: f64,
}

/// The dynamic state of a plate (for FMU state save/restore).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlateState {
    pub solid: SolidState<PlyState>,
    pub surface_f: Vec<f64>,
    pub load: f64,
    pub reaction_impulse: [f64; 3],
    pub reaction_prev: [f64; 3],
    pub delaminated: Vec<bool>,
    pub first_damage: Option<[f64; 2]>,
    pub first_delamination: Option<[f64; 2]>,
    #[serde(default)]
    pub first_damage_site: Option<DamageSite>,
    #[serde(default)]
    pub max_nodal_force: f64,
    /// History of the cohesive interface points (with `cohesive`).
    #[serde(default)]
    pub cohesive: Option<Vec<[CohesivePoint; 4]>>,
    #[serde(default)]
    pub first_interface_damage: Option<InterfaceEvent>,
    #[serde(default)]
    pub first_opening: Option<InterfaceEvent>,
}

/// An event at a cohesive interface: when, at which interface (0: between
/// ply 0 and ply 1), where, under which interface force (read at the end
/// of the communication step in which it happened).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InterfaceEvent {
    pub time: f64,
    pub force: f64,
    pub interface: usize,
    /// In-plane centre of the element (m).
    pub x: f64,
    pub y: f64,
}

/// Where and how the first intralaminar damage appeared: the element with
/// the largest damage when any ply first damaged (read at the end of the
/// communication step in which it happened).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DamageSite {
    /// Ply index (0 = top ply).
    pub ply: usize,
    /// The Hashin mode with the largest damage there.
    pub mode: Mode,
    /// In-plane centre of the element (m).
    pub x: f64,
    pub y: f64,
    /// Effective stress in the ply frame, `[11, 22, 33, 12, 23, 31]` (Pa),
    /// of that element at its onset (what the criterion saw).
    pub stress_ply: [f64; 6],
    /// Number of elements damaged at that time.
    pub elements: usize,
    /// Largest nodal contact force on the top surface at that time (N).
    pub peak_nodal_force: f64,
}

/// The composite plate.
#[derive(Debug)]
pub struct Plate {
    params: PlateParams,
    layup: Layup,
    solid: ExplicitSolid<PlyElement>,
    face: Face,
    surface_x0: Vec<f64>,
    surface_f: Vec<f64>,
    load: f64,
    /// Constrained degrees of freedom (3 node + dir), ascending.
    fixed: Vec<u32>,
    reaction_impulse: [f64; 3],
    reaction_prev: [f64; 3],
    /// Node of the bottom (back) face at the plate centre.
    center_bottom: u32,
    /// Node of the top face at the centre.
    center_top: u32,
    nx: usize,
    ny: usize,
    cell_area: f64,
    /// Delamination onset per interface and in-plane cell.
    delaminated: Vec<bool>,
    first_damage: Option<[f64; 2]>,
    first_delamination: Option<[f64; 2]>,
    first_damage_site: Option<DamageSite>,
    /// Largest nodal contact force received so far (N).
    max_nodal_force: f64,
    /// Cohesive interfaces (element `i * nx * ny + c`: interface `i`, cell `c`).
    cohesive: Option<CohesiveInterfaces>,
    /// Stable step including the interface springs (s).
    dt: f64,
    first_interface_damage: Option<InterfaceEvent>,
    first_opening: Option<InterfaceEvent>,
}

impl Plate {
    /// Build the plate from its parameters.
    pub fn new(params: PlateParams) -> Result<Plate> {
        let layup = params.validate()?;
        let h = params.thickness(&layup);
        let (nx, ny) = (params.elements_x, params.elements_y);
        let nplies = layup.len();
        let nz = nplies * params.elements_per_ply;
        let (ox, oy, lx, ly) = if params.quarter {
            (0.0, 0.0, 0.5 * params.length_x_m, 0.5 * params.length_y_m)
        } else {
            (
                -0.5 * params.length_x_m,
                -0.5 * params.length_y_m,
                params.length_x_m,
                params.length_y_m,
            )
        };
        let epp = params.elements_per_ply;
        let sx = nx + 1;
        let s = sx * (ny + 1);
        // node layers (from the top): nz + 1 shared, or epp + 1 per ply
        // with the cohesive interfaces (each ply its own nodes)
        let (mesh, node_layers) = if params.cohesive {
            let tp = params.ply_thickness_m;
            let mut m = Mesh {
                nodes: Vec::with_capacity(nplies * (epp + 1) * s),
                elements: Vec::with_capacity(nz * nx * ny),
                class: Vec::new(),
                layers: None,
            };
            for p in 0..nplies {
                let b = Mesh::block(
                    [ox, oy, -((p + 1) as f64) * tp],
                    [lx, ly, tp],
                    [nx, ny, epp],
                );
                let off = m.nodes.len() as u32;
                m.nodes.extend_from_slice(&b.nodes);
                m.elements
                    .extend(b.elements.iter().map(|c| c.map(|n| n + off)));
            }
            m.class = vec![0; m.elements.len()];
            (m, nplies * (epp + 1))
        } else {
            (Mesh::block([ox, oy, -h], [lx, ly, h], [nx, ny, nz]), nz + 1)
        };
        let (dx, dy) = (lx / nx as f64, ly / ny as f64);
        let lc = (dx * dy).sqrt();
        let plies = if params.in_situ_strengths {
            crate::insitu::ply_materials(&params.ply, &layup.angles_deg, params.ply_thickness_m)?
        } else {
            vec![params.ply.clone(); layup.len()]
        };
        let mats = layup
            .angles_deg
            .iter()
            .zip(&plies)
            .map(|(&a, ply)| {
                PlyElement::with_options(
                    ply,
                    a,
                    lc,
                    params.damage,
                    params.damaged_hourglass,
                    params.crack_closure,
                )?
                .with_fibre_shear(params.fibre_shear_alpha)
                .map(|m| m.with_strength_reduction(params.strength_reduction))
            })
            .collect::<Result<Vec<_>>>()?;
        let per_layer = nx * ny;
        let mat_of: Vec<u16> = (0..nz * per_layer)
            .map(|e| ((e / per_layer) / params.elements_per_ply) as u16)
            .collect();
        let face = plane_face(&mesh, true).map_err(|e| PlateError::Input(e.to_string()))?;
        let mut solid = ExplicitSolid::new(
            mesh,
            mats,
            mat_of,
            SolidParams {
                hourglass_coefficient: params.hourglass_coefficient,
                dt_safety: params.dt_safety,
            },
        )
        .map_err(|e| PlateError::Input(e.to_string()))?;
        if params.physical_hourglass {
            let m = solid.mesh();
            let x: [[f64; 3]; 8] = std::array::from_fn(|a| m.nodes[m.elements[0][a] as usize]);
            let k = solid
                .materials()
                .iter()
                .map(|mat| fe::hourglass::enhanced_hourglass_stiffness(&x, mat.stiffness()))
                .collect::<std::result::Result<Vec<_>, String>>()
                .map_err(PlateError::Input)?;
            solid
                .set_hourglass_matrices(k)
                .map_err(|e| PlateError::Input(e.to_string()))?;
            if params.damage && params.damaged_hourglass {
                // the hourglass stiffness of the cracked ply, weighted by
                // each element's damage (PlyElement::hourglass_weights_of)
                let k1 = solid
                    .materials()
                    .iter()
                    .map(|mat| {
                        fe::hourglass::enhanced_hourglass_stiffness(&x, &mat.cracked_stiffness())
                    })
                    .collect::<std::result::Result<Vec<_>, String>>()
                    .map_err(PlateError::Input)?;
                solid
                    .set_damaged_hourglass_matrices(k1)
                    .map_err(|e| PlateError::Input(e.to_string()))?;
            }
        }
        // supports and symmetry planes
        let mut fixed = Vec::new();
        for k in 0..node_layers {
            for j in 0..=ny {
                for i in 0..=nx {
                    let n = (i + sx * j + s * k) as u32;
                    let mut dirs = [false; 3];
                    let (lo_x, hi_x, lo_y, hi_y) = (i == 0, i == nx, j == 0, j == ny);
                    let edge_x = hi_x || (lo_x && !params.quarter);
                    let edge_y = hi_y || (lo_y && !params.quarter);
                    if edge_x || edge_y {
                        match params.edges {
                            Edges::Clamped => dirs = [true; 3],
                            Edges::SimplySupported => {
                                dirs[2] = true;
                                if edge_x {
                                    dirs[1] = true;
                                }
                                if edge_y {
                                    dirs[0] = true;
                                }
                            }
                        }
                    }
                    if params.quarter {
                        if lo_x {
                            dirs[0] = true;
                        }
                        if lo_y {
                            dirs[1] = true;
                        }
                    }
                    for (d, &on) in dirs.iter().enumerate() {
                        if on {
                            solid.fix(n, d);
                            fixed.push(3 * n + d as u32);
                        }
                    }
                }
            }
        }
        solid.set_loaded_nodes(&face.nodes);
        let (ci, cj) = if params.quarter {
            (0, 0)
        } else {
            (nx / 2, ny / 2)
        };
        let center_top = (ci + sx * cj) as u32;
        let center_bottom = center_top + (s * (node_layers - 1)) as u32;
        // cohesive interface i: bottom face = top nodes of ply i + 1,
        // top face = bottom nodes of ply i (normal +z)
        let cohesive = if params.cohesive {
            let law = params.cohesive_law()?;
            let mut el = Vec::with_capacity((nplies - 1) * per_layer);
            for i in 0..nplies.saturating_sub(1) {
                let upper = (s * (i * (epp + 1) + epp)) as u32;
                let lower = (s * ((i + 1) * (epp + 1))) as u32;
                el.extend(
                    fe::mesh::grid_quads(nx, ny).map(|q| fe::mesh::join_layers(q, lower, upper)),
                );
            }
            let ne = el.len();
            let ci = CohesiveInterfaces::new(
                &solid.mesh().nodes,
                el,
                vec![law],
                vec![0; ne],
                Integration::NewtonCotes,
            )
            .map_err(|e| PlateError::Input(format!("plate.cohesive: {e}")))?;
            Some(ci)
        } else {
            None
        };
        // stable step: Weyl's inequality, omega^2 <= omega_solid^2 +
        // omega_interface^2, so 1/dt^2 = 1/dt_solid^2 + 1/dt_interface^2
        // with dt_interface = safety x 2 / omega of the interface springs
        // alone (fe::cohesive::CohesiveInterfaces::stable_step: dt <= 2
        // sqrt(m / (K A)) per spring between two nodes of mass m)
        let dt = match &cohesive {
            Some(ci) => {
                let dc = params.dt_safety * ci.stable_step(solid.mass());
                let ds = solid.dt_stable();
                1.0 / (1.0 / (ds * ds) + 1.0 / (dc * dc)).sqrt()
            }
            None => solid.dt_stable(),
        };
        let m = solid.mesh();
        let surface_x0 = face
            .nodes
            .iter()
            .flat_map(|&n| m.nodes[n as usize])
            .collect();
        let nf = face.nodes.len();
        Ok(Plate {
            delaminated: vec![false; nplies.saturating_sub(1) * per_layer],
            layup,
            solid,
            surface_x0,
            surface_f: vec![0.0; 3 * nf],
            load: 0.0,
            fixed,
            reaction_impulse: [0.0; 3],
            reaction_prev: [0.0; 3],
            center_bottom,
            center_top,
            nx,
            ny,
            cell_area: dx * dy,
            first_damage: None,
            first_delamination: None,
            first_damage_site: None,
            max_nodal_force: 0.0,
            cohesive,
            dt,
            first_interface_damage: None,
            first_opening: None,
            face,
            params,
        })
    }

    fn update_external(&mut self) {
        let a = self.face.area;
        let fe = self.solid.f_ext_mut();
        for (k, &n) in self.face.nodes.iter().enumerate() {
            let n = n as usize;
            let share = self.face.node_area[k] / a;
            fe[3 * n] = self.surface_f[3 * k];
            fe[3 * n + 1] = self.surface_f[3 * k + 1];
            fe[3 * n + 2] = self.surface_f[3 * k + 2] - self.load * share;
        }
    }

    /// Sum over the constrained dofs of the force the supports exert on the
    /// plate, `R = f_int - f_ext` (zero acceleration there).
    fn reaction(&self) -> [f64; 3] {
        let fi = self.solid.internal_forces();
        let fe = self.solid.f_ext();
        let mut r = [0.0; 3];
        for &j in &self.fixed {
            let j = j as usize;
            r[j % 3] += fi[j] - fe[j];
        }
        r
    }

    /// Advance to `t_end` in equal sub-steps no longer than the stable
    /// step; the support reaction impulse is integrated with the
    /// trapezoidal rule of the central-difference scheme. Then the damage
    /// read-outs (first damage, delamination onset) are updated.
    pub fn advance(&mut self, t_end: f64) -> Result<()> {
        if !t_end.is_finite() {
            return Err(PlateError::Input(format!(
                "advance to non-finite time {t_end}"
            )));
        }
        let span = t_end - self.solid.time();
        if span <= 0.0 {
            return Ok(());
        }
        let n = (span / self.dt).ceil().max(1.0) as u64;
        let dt = span / n as f64;
        for _ in 0..n {
            let ci = &mut self.cohesive;
            self.solid
                .substep_with(dt, |u, f| {
                    if let Some(ci) = ci.as_mut() {
                        ci.add_forces_after(u, f, dt)
                    }
                })
                .map_err(|e| PlateError::Input(e.to_string()))?;
            let r = self.reaction();
            for i in 0..3 {
                self.reaction_impulse[i] += 0.5 * dt * (r[i] + self.reaction_prev[i]);
            }
            self.reaction_prev = r;
        }
        self.update_damage_readouts();
        Ok(())
    }

    fn update_damage_readouts(&mut self) {
        let t = self.solid.time();
        let force = self.interface_force();
        if self.first_damage.is_none() && self.solid.state().material.iter().any(|s| s.damaged()) {
            self.first_damage = Some([t, force]);
            self.first_damage_site = Some(self.damage_site());
        }
        // delamination onset at each interface (Brewer & Lagace 1988)
        let (nx, ny) = (self.nx, self.ny);
        let per_layer = nx * ny;
        let epp = self.params.elements_per_ply;
        let zt = self.params.ply.ZT_Pa;
        let zs = self.params.ply.ZS_Pa;
        let solid = &self.solid;
        let u = solid.displacements();
        let mesh = solid.mesh();
        let states = &solid.state().material;
        let stress_of = |e: usize| {
            let conn = &mesh.elements[e];
            let ue: [[f64; 3]; 8] = std::array::from_fn(|a| {
                let n = 3 * conn[a] as usize;
                [u[n], u[n + 1], u[n + 2]]
            });
            let eps = solid.element_geometry(e).strain(&ue);
            solid.element_material(e).peek_stress(&eps, &states[e])
        };
        let mut newly = false;
        self.delaminated
            .par_chunks_mut(per_layer)
            .enumerate()
            .for_each(|(i, cells)| {
                // interface i between ply i and ply i + 1
                let above = (i * epp + epp - 1) * per_layer;
                let below = ((i + 1) * epp) * per_layer;
                for (c, d) in cells.iter_mut().enumerate() {
                    if !*d {
                        let s = delamination::interface_stress(
                            &stress_of(above + c),
                            &stress_of(below + c),
                        );
                        if delamination::onset_index(&s, zt, zs) >= 1.0 {
                            *d = true;
                        }
                    }
                }
            });
        if self.first_delamination.is_none() && self.delaminated.iter().any(|&d| d) {
            newly = true;
        }
        if newly {
            self.first_delamination = Some([t, force]);
        }
        if let Some(ci) = &self.cohesive {
            if self.first_interface_damage.is_none() {
                self.first_interface_damage = self.interface_event(ci, t, force, |e| ci.onset(e));
            }
            if self.first_opening.is_none() {
                self.first_opening = self.interface_event(ci, t, force, |e| ci.opened(e));
            }
        }
    }

    /// The first interface element (interface-major order) for which
    /// `hit(e)` holds, as an event at time `t` and force `force`.
    fn interface_event(
        &self,
        ci: &CohesiveInterfaces,
        t: f64,
        force: f64,
        hit: impl Fn(usize) -> bool + Sync,
    ) -> Option<InterfaceEvent> {
        let e = (0..ci.len()).into_par_iter().find_first(|&e| hit(e))?;
        let per_layer = self.nx * self.ny;
        let c = e % per_layer;
        let conn = &self.solid.mesh().elements[c];
        let m = self.solid.mesh();
        let x = conn.iter().map(|&n| m.nodes[n as usize][0]).sum::<f64>() / 8.0;
        let y = conn.iter().map(|&n| m.nodes[n as usize][1]).sum::<f64>() / 8.0;
        Some(InterfaceEvent {
            time: t,
            force,
            interface: e / per_layer,
            x,
            y,
        })
    }

    /// Number of eroded elements.
    pub fn eroded_elements(&self) -> usize {
        self.solid
            .state()
            .material
            .iter()
            .filter(|s| s.eroded)
            .count()
    }

    /// The most damaged element now (see [`DamageSite`]).
    fn damage_site(&self) -> DamageSite {
        let st = &self.solid.state().material;
        let per_layer = self.nx * self.ny;
        let epp = self.params.elements_per_ply;
        let dmax = |s: &PlyState| s.d.iter().fold(0.0_f64, |m, &d| m.max(d));
        let (e, _) = st.iter().enumerate().fold((0, -1.0), |(be, bd), (e, s)| {
            let d = dmax(s);
            if d > bd {
                (e, d)
            } else {
                (be, bd)
            }
        });
        let s = &st[e];
        let k = (0..4).fold(0, |b, k| if s.d[k] > s.d[b] { k } else { b });
        let m = self.solid.mesh();
        let conn = &m.elements[e];
        let c: [f64; 3] = std::array::from_fn(|i| {
            conn.iter().map(|&n| m.nodes[n as usize][i]).sum::<f64>() / 8.0
        });
        let peak = (0..self.face.nodes.len())
            .map(|k| {
                let f = &self.surface_f[3 * k..3 * k + 3];
                (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt()
            })
            .fold(0.0, f64::max);
        DamageSite {
            ply: (e / per_layer) / epp,
            mode: Mode::ALL[k],
            x: c[0],
            y: c[1],
            stress_ply: s.sig_onset,
            elements: st.iter().filter(|s| s.damaged()).count(),
            peak_nodal_force: peak,
        }
    }

    /// Where and how the first damage appeared.
    pub fn first_damage_site(&self) -> Option<DamageSite> {
        self.first_damage_site
    }

    /// Set the nodal contact forces on the surface (N, 3 per surface node).
    pub fn set_surface_forces(&mut self, f: &[f64]) -> Result<()> {
        if f.len() != self.surface_f.len() {
            return Err(PlateError::Input(format!(
                "surface.f: {} values, expected {}",
                f.len(),
                self.surface_f.len()
            )));
        }
        if let Some(i) = f.iter().position(|x| !x.is_finite()) {
            return Err(PlateError::Input(format!("surface.f[{i}] is {}", f[i])));
        }
        self.surface_f.copy_from_slice(f);
        let peak = f
            .chunks_exact(3)
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0, f64::max);
        self.max_nodal_force = self.max_nodal_force.max(peak);
        self.update_external();
        Ok(())
    }

    /// Largest nodal contact force received so far (N; the magnitude of
    /// one node's `surface.f`, a communication step's mean): over the
    /// node's tributary area, the largest contact pressure the plate saw.
    pub fn max_nodal_force(&self) -> f64 {
        self.max_nodal_force
    }

    /// Set the load resultant (N, compressive positive), a uniform
    /// pressure over the top surface added to the surface forces.
    pub fn set_load(&mut self, force: f64) -> Result<()> {
        if !force.is_finite() {
            return Err(PlateError::Input(format!("load.force_N = {force}")));
        }
        self.load = force;
        self.update_external();
        Ok(())
    }

    /// Total compressive force on the surface, `-sum f_z + load` (N).
    pub fn interface_force(&self) -> f64 {
        let mut s = 0.0;
        for k in 0..self.face.nodes.len() {
            s -= self.surface_f[3 * k + 2];
        }
        s + self.load
    }

    /// Deflection of the back face at the centre (m, positive along -z).
    pub fn center_deflection(&self) -> f64 {
        -self.solid.displacements()[3 * self.center_bottom as usize + 2]
    }

    /// Deflection of the top face at the centre (m, positive along -z).
    pub fn center_deflection_top(&self) -> f64 {
        -self.solid.displacements()[3 * self.center_top as usize + 2]
    }

    /// Momentum of the plate (kg m/s).
    pub fn momentum(&self) -> [f64; 3] {
        let v = self.solid.velocities();
        let m = self.solid.mass();
        let mut p = [0.0; 3];
        for (n, &mn) in m.iter().enumerate() {
            for i in 0..3 {
                p[i] += mn * v[3 * n + i];
            }
        }
        p
    }

    /// Impulse the supports have exerted on the plate so far (N s).
    pub fn reaction_impulse(&self) -> [f64; 3] {
        self.reaction_impulse
    }

    /// Energies (J): kinetic, strain, hourglass, external work, damage
    /// dissipation. With cohesive interfaces `strain` includes the
    /// interfaces' stored elastic energy and `dissipated` their
    /// dissipation (split: [`Plate::cohesive_energies`]).
    pub fn energies(&self) -> Energies {
        let mut e = self.solid.energies();
        if let Some([stored, dis]) = self.cohesive_energies() {
            e.strain += stored;
            e.dissipated += dis;
        }
        e
    }

    /// Discrete work of the damaged plies that is neither stored nor
    /// dissipated (J; see [`PlyState::switching`]): with it the energy
    /// balance closes, `work = kinetic + strain + hourglass + dissipated +
    /// switching` (to the scheme's second order; the modelled part, as
    /// [`Plate::energies`]). Not a dissipation: its
    /// sign is that of the sign switches of the active damage.
    pub fn ply_switching_energy(&self) -> f64 {
        let st = &self.solid.state().material;
        st.iter()
            .enumerate()
            .filter(|(_, s)| s.switching != 0.0)
            .map(|(e, s)| s.switching * self.solid.element_geometry(e).volume)
            .sum()
    }

    /// The cohesive interfaces' discrete work neither stored nor dissipated
    /// (J; [`fe::cohesive::CohesivePoint::switching`]; 0 without them).
    pub fn interface_switching_energy(&self) -> f64 {
        self.cohesive.as_ref().map_or(0.0, |c| c.switching_energy())
    }

    /// `|work - (kinetic + strain + hourglass + dissipated + switching)| /
    /// |work|`: the energy balance with the plies' and the interfaces'
    /// switching terms ([`Plate::ply_switching_energy`],
    /// [`Plate::interface_switching_energy`]), as `energy.csv` of a run
    /// sums it (0 before any work).
    pub fn balance_error(&self) -> f64 {
        // the switching terms are booked with the dissipation of a copy,
        // so that the one fe::solver::Energies::relative_error says it
        let mut e = self.energies();
        e.dissipated += self.ply_switching_energy() + self.interface_switching_energy();
        e.relative_error()
    }

    /// First time and interface force at which any ply damaged.
    pub fn first_damage(&self) -> Option<[f64; 2]> {
        self.first_damage
    }

    /// First time and interface force of delamination: with cohesive
    /// interfaces the first opening, else the first onset (Brewer-Lagace).
    pub fn first_delamination(&self) -> Option<[f64; 2]> {
        match &self.cohesive {
            Some(_) => self.first_opening.map(|e| [e.time, e.force]),
            None => self.first_delamination,
        }
    }

    /// Area (m^2) of each ply (rows) damaged in each Hashin mode
    /// ([`Mode`] order): in-plane area of the elements with `d > 0`
    /// (an element counts once per ply even with several element layers).
    pub fn damaged_area_per_ply(&self) -> Vec<[f64; 4]> {
        let per_layer = self.nx * self.ny;
        let epp = self.params.elements_per_ply;
        let st = &self.solid.state().material;
        (0..self.layup.len())
            .map(|p| {
                let mut a = [0.0; 4];
                for c in 0..per_layer {
                    for m in Mode::ALL {
                        let k = m as usize;
                        if (0..epp).any(|l| st[((p * epp + l) * per_layer) + c].d[k] > 0.0) {
                            a[k] += self.cell_area;
                        }
                    }
                }
                a
            })
            .collect()
    }

    /// Projected damaged area (m^2): in-plane cells where any ply has any
    /// intralaminar damage (what a C-scan of the panel would show). The
    /// quarter model reports the full plate's area (x 4).
    pub fn damaged_area(&self) -> f64 {
        let per_layer = self.nx * self.ny;
        let st = &self.solid.state().material;
        let nz = st.len() / per_layer;
        let cells = (0..per_layer)
            .filter(|&c| (0..nz).any(|l| st[l * per_layer + c].damaged()))
            .count();
        cells as f64 * self.cell_area * self.symmetry_factor()
    }

    /// Projected delaminated area (m^2, x 4 for the quarter model): with
    /// cohesive interfaces the in-plane cells where any interface element
    /// has opened (damage 1 at all its points); without, where any
    /// interface has reached the onset criterion of Brewer & Lagace.
    pub fn delaminated_area(&self) -> f64 {
        match &self.cohesive {
            Some(ci) => self.interface_area(|e| ci.opened(e)),
            None => self.onset_criterion_area(),
        }
    }

    /// Projected area (m^2) of delamination onset: with cohesive
    /// interfaces the cells where any interface element has begun to
    /// damage (`d > 0` at a point); without, the Brewer-Lagace onset area
    /// (then equal to [`Plate::delaminated_area`]).
    pub fn delamination_onset_area(&self) -> f64 {
        match &self.cohesive {
            Some(ci) => self.interface_area(|e| ci.onset(e)),
            None => self.onset_criterion_area(),
        }
    }

    /// Projected area where the Brewer-Lagace quadratic criterion on the
    /// elements' interlaminar stresses has been reached (whatever the
    /// interface model).
    pub fn onset_criterion_area(&self) -> f64 {
        let per_layer = self.nx * self.ny;
        let cells = (0..per_layer)
            .filter(|&c| self.delaminated.chunks(per_layer).any(|l| l[c]))
            .count();
        cells as f64 * self.cell_area * self.symmetry_factor()
    }

    fn interface_area(&self, hit: impl Fn(usize) -> bool) -> f64 {
        let per_layer = self.nx * self.ny;
        let ni = self.layup.len().saturating_sub(1);
        let cells = (0..per_layer)
            .filter(|&c| (0..ni).any(|i| hit(i * per_layer + c)))
            .count();
        cells as f64 * self.cell_area * self.symmetry_factor()
    }

    /// Per interface `i` (between ply `i` and `i + 1`): opened area and
    /// onset area (m^2, x 4 for the quarter model); empty without
    /// cohesive interfaces.
    pub fn interface_areas(&self) -> Vec<[f64; 2]> {
        let Some(ci) = &self.cohesive else {
            return Vec::new();
        };
        let per_layer = self.nx * self.ny;
        let f = self.cell_area * self.symmetry_factor();
        (0..self.layup.len().saturating_sub(1))
            .map(|i| {
                let r = i * per_layer..(i + 1) * per_layer;
                [
                    r.clone().filter(|&e| ci.opened(e)).count() as f64 * f,
                    r.filter(|&e| ci.onset(e)).count() as f64 * f,
                ]
            })
            .collect()
    }

    /// Largest damage of each cohesive element of interface `i` (one per
    /// in-plane cell, row-major in x); `None` without cohesive interfaces.
    pub fn interface_damage_map(&self, i: usize) -> Option<Vec<f64>> {
        let ci = self.cohesive.as_ref()?;
        let per_layer = self.nx * self.ny;
        Some(
            ci.state()[i * per_layer..(i + 1) * per_layer]
                .iter()
                .map(|p| p.iter().fold(0.0_f64, |m, q| m.max(q.d)))
                .collect(),
        )
    }

    /// Cohesive interfaces `[stored elastic, dissipated]` energy (J);
    /// `None` without them.
    pub fn cohesive_energies(&self) -> Option<[f64; 2]> {
        let ci = self.cohesive.as_ref()?;
        Some([
            ci.stored_energy(self.solid.displacements()),
            ci.dissipated_energy(),
        ])
    }

    /// Fracture energy consumed by the cohesive interfaces (J, never
    /// negative; `None` without them): see
    /// [`fe::cohesive::CohesivePoint::fracture`].
    pub fn interface_fracture_energy(&self) -> Option<f64> {
        self.cohesive.as_ref().map(|c| c.fracture_energy())
    }

    /// First damage (onset) of a cohesive interface.
    pub fn first_interface_damage(&self) -> Option<InterfaceEvent> {
        self.first_interface_damage
    }

    /// First opening (damage 1) of a cohesive interface element.
    pub fn first_opening(&self) -> Option<InterfaceEvent> {
        self.first_opening
    }

    /// The cohesive interfaces, if any.
    pub fn cohesive(&self) -> Option<&CohesiveInterfaces> {
        self.cohesive.as_ref()
    }

    /// Delamination onset flags of interface `i` (between ply `i` and
    /// `i + 1`), one per in-plane cell, row-major in x.
    pub fn delamination_map(&self, i: usize) -> &[bool] {
        let per_layer = self.nx * self.ny;
        &self.delaminated[i * per_layer..(i + 1) * per_layer]
    }

    /// Largest damage of any mode in each in-plane cell of ply `p` (row-
    /// major in x).
    pub fn damage_map(&self, p: usize) -> Vec<f64> {
        let per_layer = self.nx * self.ny;
        let epp = self.params.elements_per_ply;
        let st = &self.solid.state().material;
        (0..per_layer)
            .map(|c| {
                (0..epp)
                    .map(|l| {
                        st[(p * epp + l) * per_layer + c]
                            .d
                            .iter()
                            .fold(0.0_f64, |m, &d| m.max(d))
                    })
                    .fold(0.0, f64::max)
            })
            .collect()
    }

    fn symmetry_factor(&self) -> f64 {
        if self.params.quarter {
            4.0
        } else {
            1.0
        }
    }

    /// Surface node count `Nn`.
    pub fn surface_node_count(&self) -> usize {
        self.face.nodes.len()
    }

    /// Facets of the surface (CCW from +z, surface-node indices).
    pub fn surface_facets(&self) -> &[[u32; 4]] {
        &self.face.facets
    }

    /// Current surface node positions into `out` (3 per node).
    pub fn surface_positions(&self, out: &mut [f64]) {
        let u = self.solid.displacements();
        for (k, &n) in self.face.nodes.iter().enumerate() {
            for i in 0..3 {
                out[3 * k + i] = self.surface_x0[3 * k + i] + u[3 * n as usize + i];
            }
        }
    }

    /// Current surface node velocities into `out` (3 per node).
    pub fn surface_velocities(&self, out: &mut [f64]) {
        let v = self.solid.velocities();
        for (k, &n) in self.face.nodes.iter().enumerate() {
            out[3 * k..3 * k + 3].copy_from_slice(&v[3 * n as usize..3 * n as usize + 3]);
        }
    }

    /// Add a dashpot `c_per_kg * m_I` to every free degree of freedom
    /// (mass-proportional damping, for dynamic relaxation to a static
    /// state in tests).
    pub fn set_mass_damping(&mut self, c_per_kg: f64) {
        let m: Vec<f64> = self.solid.mass().to_vec();
        let fixed: std::collections::HashSet<u32> = self.fixed.iter().copied().collect();
        for (n, &mn) in m.iter().enumerate() {
            for d in 0..3 {
                if !fixed.contains(&(3 * n as u32 + d as u32)) {
                    self.solid.set_dashpot(n as u32, d, c_per_kg * mn);
                }
            }
        }
    }

    /// Set the velocity of every free node from its reference position
    /// (displacements zero), e.g. a mode shape for a free-vibration test.
    pub fn set_velocity_field(&mut self, v_of: impl Fn([f64; 3]) -> [f64; 3]) -> Result<()> {
        let nn = self.solid.mesh().nodes.len();
        let mut v = vec![0.0; 3 * nn];
        for (n, p) in self.solid.mesh().nodes.iter().enumerate() {
            v[3 * n..3 * n + 3].copy_from_slice(&v_of(*p));
        }
        for &j in &self.fixed {
            v[j as usize] = 0.0;
        }
        let u = vec![0.0; 3 * nn];
        self.solid
            .set_motion(&u, &v)
            .map_err(|e| PlateError::Input(e.to_string()))
    }

    /// The parameters.
    pub fn params(&self) -> &PlateParams {
        &self.params
    }
    /// The stacking sequence.
    pub fn layup(&self) -> &Layup {
        &self.layup
    }
    /// The solver.
    pub fn solid(&self) -> &ExplicitSolid<PlyElement> {
        &self.solid
    }
    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.solid.time()
    }
    /// Stable step (s), including the cohesive interface springs.
    pub fn dt_stable(&self) -> f64 {
        self.dt
    }

    /// Period (s) of one element layer's through-thickness mode,
    /// `T = pi t sqrt(rho / C33)` (`t` the element layer's thickness,
    /// `C33` the ply's through-thickness stiffness, which a rotation about
    /// `z` leaves unchanged): the mode of two lumped half masses on the
    /// layer's spring, `omega = 2 c / t`. It is the mode a contact force
    /// held over the coupling step rings (docs/validation/plate.md, "The
    /// stone no coarser than the plate, and the coupling step": 0.57 us
    /// for 0.5 mm plies).
    pub fn through_thickness_period(&self) -> f64 {
        let t = self.params.ply_thickness_m / self.params.elements_per_ply as f64;
        let c33 = self.params.ply.stiffness()[2][2];
        std::f64::consts::PI * t * (self.params.ply.rho_kgpm3 / c33).sqrt()
    }

    /// The longest communication step (s) at which the held contact force
    /// does not ring the plies: [`Self::through_thickness_period`] divided
    /// by [`STEPS_PER_THROUGH_THICKNESS_PERIOD`].
    pub fn max_communication_step(&self) -> f64 {
        self.through_thickness_period() / STEPS_PER_THROUGH_THICKNESS_PERIOD
    }
    /// Total mass (kg) of the modelled part.
    pub fn total_mass(&self) -> f64 {
        self.solid.total_mass()
    }
    /// In-plane cells `(nx, ny)`.
    pub fn cells(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The dynamic state.
    pub fn state(&self) -> PlateState {
        PlateState {
            solid: self.solid.state().clone(),
            surface_f: self.surface_f.clone(),
            load: self.load,
            reaction_impulse: self.reaction_impulse,
            reaction_prev: self.reaction_prev,
            delaminated: self.delaminated.clone(),
            first_damage: self.first_damage,
            first_delamination: self.first_delamination,
            first_damage_site: self.first_damage_site,
            max_nodal_force: self.max_nodal_force,
            cohesive: self.cohesive.as_ref().map(|c| c.state().to_vec()),
            first_interface_damage: self.first_interface_damage,
            first_opening: self.first_opening,
        }
    }

    /// Restore a state taken from a plate with the same parameters.
    pub fn set_state(&mut self, st: PlateState) -> Result<()> {
        if st.surface_f.len() != self.surface_f.len()
            || st.delaminated.len() != self.delaminated.len()
        {
            return Err(PlateError::Input("state of a different plate".into()));
        }
        match (&mut self.cohesive, st.cohesive) {
            (Some(ci), Some(cs)) => ci
                .set_state(cs)
                .map_err(|e| PlateError::Input(e.to_string()))?,
            (None, None) => {}
            _ => {
                return Err(PlateError::Input(
                    "state of a plate with other interfaces (plate.cohesive)".into(),
                ))
            }
        }
        self.solid
            .set_state(st.solid)
            .map_err(|e| PlateError::Input(e.to_string()))?;
        if let Some(ci) = self.cohesive.as_mut() {
            // the interface forces at the restored displacements (the
            // damage there is already in the restored history)
            self.solid.add_internal_forces(|u, f| ci.add_forces(u, f));
        }
        self.first_interface_damage = st.first_interface_damage;
        self.first_opening = st.first_opening;
        self.surface_f = st.surface_f;
        self.load = st.load;
        self.reaction_impulse = st.reaction_impulse;
        self.reaction_prev = st.reaction_prev;
        self.delaminated = st.delaminated;
        self.first_damage = st.first_damage;
        self.first_delamination = st.first_delamination;
        self.first_damage_site = st.first_damage_site;
        self.max_nodal_force = st.max_nodal_force;
        self.update_external();
        Ok(())
    }

    /// The density of ply 0's material (kg/m^3).
    pub fn density(&self) -> f64 {
        self.solid.materials()[0].density()
    }
}

//! `plate.fmu`: the composite plate as an FMI co-simulation unit (model
//! identifier `plate`), the target side of docs/interface.md exactly as
//! `sensor.fmu` is.
//!
//! String settings: `fmi-export` has no String variables (Real, Integer,
//! Boolean only), so the stacking sequence, the edge support and the ply
//! material file are build-time settings in the FMU's
//! `resources/config.toml` ([`PlateConfig`]: `layup_deg`, `edges`,
//! `[material]` = the content of the `plate.material` file), as the sensor
//! does for its structural section divisions; the mesh divisions are there
//! too (they fix the interface size `Nn`, `Nf`). `hail fmu build` writes it
//! from the scenario. Everything numeric is an FMI parameter: the plate's
//! dimensions and the ply constants `ply.*`, which default to the
//! material's values.

use fmi_export::{FmuModel, Io, ModelError, ModelInfo, VarId, VariableTable};
use serde::{Deserialize, Serialize};

use crate::error::PlateError;
use crate::hashin::Mode;
use crate::layup::Layup;
use crate::plate::{ranges, Edges, Plate, PlateParams, PlateState};
use crate::ply::PlyMaterial;

/// Build-time configuration of plate.fmu (`resources/config.toml`),
/// checked when read (a bad layup, edge name or material is refused when
/// the FMU is built, with the field named).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields, try_from = "RawPlateConfig")]
pub struct PlateConfig {
    /// Stacking sequence, top (impacted) ply first (`plate.layup_deg`).
    pub layup_deg: String,
    /// `"clamped"` or `"simply-supported"` (`plate.edges`).
    pub edges: String,
    /// The ply material (`plate.material`: the model file's content).
    pub material: PlyMaterial,
    /// In-plane elements along x and y (even); `Nn = (nx+1)(ny+1)`.
    pub elements_x: usize,
    pub elements_y: usize,
    /// Element layers per ply.
    pub elements_per_ply: usize,
    /// Hashin damage on.
    pub damage: bool,
    /// Model variants (see [`PlateParams::damaged_hourglass`],
    /// [`PlateParams::crack_closure`]); off by default.
    #[serde(default)]
    pub damaged_hourglass: bool,
    #[serde(default)]
    pub crack_closure: bool,
    /// [`PlateParams::fibre_shear_alpha`] (1 default).
    pub fibre_shear_alpha: f64,
    /// [`PlateParams::in_situ_strengths`] (off by default).
    #[serde(default)]
    pub in_situ_strengths: bool,
    /// [`PlateParams::strength_reduction`] (on by default).
    pub strength_reduction: bool,
    /// [`PlateParams::cohesive`]: cohesive interfaces that open (off by
    /// default). Structural (it changes the mesh), so build-time.
    #[serde(default)]
    pub cohesive: bool,
    /// [`PlateParams::cohesive_strength_reduction`] (off by default).
    #[serde(default)]
    pub cohesive_strength_reduction: bool,
}

/// [`PlateConfig`] as written, before its check.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct RawPlateConfig {
    layup_deg: String,
    edges: String,
    material: PlyMaterial,
    elements_x: usize,
    elements_y: usize,
    elements_per_ply: usize,
    damage: bool,
    damaged_hourglass: bool,
    crack_closure: bool,
    fibre_shear_alpha: f64,
    in_situ_strengths: bool,
    strength_reduction: bool,
    cohesive: bool,
    cohesive_strength_reduction: bool,
}

impl Default for RawPlateConfig {
    fn default() -> Self {
        let c = PlateConfig::default();
        RawPlateConfig {
            layup_deg: c.layup_deg,
            edges: c.edges,
            material: c.material,
            elements_x: c.elements_x,
            elements_y: c.elements_y,
            elements_per_ply: c.elements_per_ply,
            damage: c.damage,
            damaged_hourglass: c.damaged_hourglass,
            crack_closure: c.crack_closure,
            fibre_shear_alpha: c.fibre_shear_alpha,
            in_situ_strengths: c.in_situ_strengths,
            strength_reduction: c.strength_reduction,
            cohesive: c.cohesive,
            cohesive_strength_reduction: c.cohesive_strength_reduction,
        }
    }
}

impl TryFrom<RawPlateConfig> for PlateConfig {
    type Error = String;
    fn try_from(r: RawPlateConfig) -> Result<Self, String> {
        let c = PlateConfig {
            layup_deg: r.layup_deg,
            edges: r.edges,
            material: r.material,
            elements_x: r.elements_x,
            elements_y: r.elements_y,
            elements_per_ply: r.elements_per_ply,
            damage: r.damage,
            damaged_hourglass: r.damaged_hourglass,
            crack_closure: r.crack_closure,
            fibre_shear_alpha: r.fibre_shear_alpha,
            in_situ_strengths: r.in_situ_strengths,
            strength_reduction: r.strength_reduction,
            cohesive: r.cohesive,
            cohesive_strength_reduction: r.cohesive_strength_reduction,
        };
        c.validate().map_err(|e| e.to_string())?;
        Ok(c)
    }
}

impl Default for PlateConfig {
    fn default() -> Self {
        let p = PlateParams::default();
        PlateConfig {
            layup_deg: p.layup_deg,
            edges: p.edges.as_str().into(),
            material: p.ply,
            elements_x: p.elements_x,
            elements_y: p.elements_y,
            elements_per_ply: p.elements_per_ply,
            damage: p.damage,
            damaged_hourglass: p.damaged_hourglass,
            crack_closure: p.crack_closure,
            fibre_shear_alpha: p.fibre_shear_alpha,
            in_situ_strengths: p.in_situ_strengths,
            strength_reduction: p.strength_reduction,
            cohesive: p.cohesive,
            cohesive_strength_reduction: p.cohesive_strength_reduction,
        }
    }
}

impl PlateConfig {
    fn validate(&self) -> Result<(Layup, Edges), PlateError> {
        let layup = Layup::parse(&self.layup_deg)?;
        let edges = Edges::parse(&self.edges)?;
        self.material.validate()?;
        let p = self.params(&PlateParams::default());
        p.validate()?;
        Ok((layup, edges))
    }

    fn params(&self, base: &PlateParams) -> PlateParams {
        PlateParams {
            layup_deg: self.layup_deg.clone(),
            edges: Edges::parse(&self.edges).unwrap_or(Edges::SimplySupported),
            ply: self.material.clone(),
            elements_x: self.elements_x,
            elements_y: self.elements_y,
            elements_per_ply: self.elements_per_ply,
            damage: self.damage,
            damaged_hourglass: self.damaged_hourglass,
            crack_closure: self.crack_closure,
            fibre_shear_alpha: self.fibre_shear_alpha,
            in_situ_strengths: self.in_situ_strengths,
            strength_reduction: self.strength_reduction,
            cohesive: self.cohesive,
            cohesive_strength_reduction: self.cohesive_strength_reduction,
            ..base.clone()
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Ids {
    lx: VarId,
    ly: VarId,
    t_ply: VarId,
    e1: VarId,
    e2: VarId,
    g12: VarId,
    g23: VarId,
    nu12: VarId,
    rho: VarId,
    dt_safety: VarId,
    cohesive_viscosity: VarId,
    surface_f: VarId,
    load: VarId,
    facets: VarId,
    surface_x: VarId,
    surface_v: VarId,
    interface_force: VarId,
    deflection: VarId,
    damaged: VarId,
    delaminated: VarId,
    damaged_ply_mode: VarId,
    first_damage_t: VarId,
    first_damage_f: VarId,
    first_delam_t: VarId,
    first_delam_f: VarId,
    onset_area: VarId,
    first_onset_t: VarId,
    first_onset_f: VarId,
    first_open_interface: VarId,
    e_interface: VarId,
    e_fracture: VarId,
    max_nodal_f: VarId,
    max_step: VarId,
    momentum: VarId,
    reaction: VarId,
    damage_map: VarId,
    cells_x: VarId,
    cells_y: VarId,
    e_kin: VarId,
    e_strain: VarId,
    e_hg: VarId,
    e_dmg: VarId,
    e_switch: VarId,
    e_iswitch: VarId,
    e_ext: VarId,
    /// First of the [`SITE_VARS`] consecutive first-damage-site outputs.
    site0: VarId,
    /// First of the `4 n_plies` consecutive per-ply, per-mode damaged areas.
    ply_mode0: VarId,
    eroded: VarId,
}

/// The scalar outputs describing the first damage site (name suffix,
/// unit, description), in [`plate_fmu::DamageSite`] order.
const SITE_VARS: [(&str, &str, &str); 12] = [
    (
        "ply",
        "1",
        "ply of the first damage (0 = top ply, -1 before)",
    ),
    (
        "mode",
        "1",
        "Hashin mode of the first damage: 0 ft, 1 fc, 2 mt, 3 mc (-1 before)",
    ),
    ("x_m", "m", "x of the first damaged element's centre"),
    ("y_m", "m", "y of the first damaged element's centre"),
    (
        "elements",
        "1",
        "elements damaged when the first damage was seen",
    ),
    (
        "peak_nodal_force_N",
        "N",
        "largest nodal contact force on the surface when the first damage was seen",
    ),
    (
        "s11_Pa",
        "Pa",
        "effective ply-frame stress s11 of the first damaged element",
    ),
    (
        "s22_Pa",
        "Pa",
        "effective ply-frame stress s22 of the first damaged element",
    ),
    (
        "s33_Pa",
        "Pa",
        "effective ply-frame stress s33 (through the thickness) of the first damaged element",
    ),
    (
        "s12_Pa",
        "Pa",
        "effective ply-frame stress s12 of the first damaged element",
    ),
    (
        "s23_Pa",
        "Pa",
        "effective ply-frame stress s23 of the first damaged element",
    ),
    (
        "s31_Pa",
        "Pa",
        "effective ply-frame stress s31 of the first damaged element",
    ),
];

const E_RANGE: (f64, f64) = (1e6, 1e13);
const NU_RANGE: (f64, f64) = (-0.99, 0.99);
const RHO_RANGE: (f64, f64) = (1.0, 1e5);

fn table(cfg: &PlateConfig) -> (VariableTable, Ids) {
    let d = PlateParams::default();
    let m = &cfg.material;
    let nn = (cfg.elements_x + 1) * (cfg.elements_y + 1);
    let nf = cfg.elements_x * cfg.elements_y;
    let nplies = Layup::parse(&cfg.layup_deg).map(|l| l.len()).unwrap_or(1);
    let mut t = VariableTable::new();
    let real_par =
        |t: &mut VariableTable, name: &str, unit: &str, r: (f64, f64), start: f64, doc: &str| {
            t.real(name)
                .parameter()
                .unit(unit)
                .range(r.0, r.1)
                .start_real(start)
                .describe(doc)
                .id()
        };
    let lx = real_par(
        &mut t,
        "plate.length_x_m",
        "m",
        ranges::LENGTH_M,
        d.length_x_m,
        "plate length along x (centred on the impact axis)",
    );
    let ly = real_par(
        &mut t,
        "plate.length_y_m",
        "m",
        ranges::LENGTH_M,
        d.length_y_m,
        "plate length along y",
    );
    let t_ply = real_par(
        &mut t,
        "plate.ply_thickness_m",
        "m",
        ranges::PLY_THICKNESS_M,
        d.ply_thickness_m,
        "thickness of one ply (the laminate fills -h <= z <= 0)",
    );
    let e1 = real_par(
        &mut t,
        "ply.E1_Pa",
        "Pa",
        E_RANGE,
        m.E1_Pa,
        "ply longitudinal modulus (default: the material file's)",
    );
    let e2 = real_par(
        &mut t,
        "ply.E2_Pa",
        "Pa",
        E_RANGE,
        m.E2_Pa,
        "ply transverse modulus, E3 = E2",
    );
    let g12 = real_par(
        &mut t,
        "ply.G12_Pa",
        "Pa",
        E_RANGE,
        m.G12_Pa,
        "ply in-plane shear modulus, G13 = G12",
    );
    let g23 = real_par(
        &mut t,
        "ply.G23_Pa",
        "Pa",
        E_RANGE,
        m.G23_Pa,
        "ply transverse shear modulus",
    );
    let nu12 = real_par(
        &mut t,
        "ply.nu12",
        "1",
        NU_RANGE,
        m.nu12,
        "ply major Poisson's ratio",
    );
    let rho = real_par(
        &mut t,
        "ply.rho_kgpm3",
        "kg/m3",
        RHO_RANGE,
        m.rho_kgpm3,
        "ply density",
    );
    let dt_safety = real_par(
        &mut t,
        "plate.dt_safety",
        "1",
        ranges::DT_SAFETY,
        d.dt_safety,
        "safety factor on the stable time step",
    );
    let cohesive_viscosity = real_par(
        &mut t,
        "plate.cohesive_viscosity_s",
        "s",
        ranges::COHESIVE_VISCOSITY_S,
        m.interface_viscosity_s.unwrap_or(d.cohesive_viscosity_s),
        "with plate.cohesive: viscosity mu of the interface damage (Gao & Bower 2004, d_v' = (d - d_v) / mu, the tractions on d_v; 0: the inviscid law; default the material file's interface_viscosity_s, else 0)",
    );
    let ids = Ids {
        lx,
        ly,
        t_ply,
        e1,
        e2,
        g12,
        g23,
        nu12,
        rho,
        dt_safety,
        cohesive_viscosity,
        surface_f: t
            .real("surface.f")
            .input()
            .len(3 * nn)
            .unit("N")
            .start_real(0.0)
            .describe("nodal contact forces acting on the target, [fx0, fy0, fz0, ...], held over the step")
            .id(),
        load: t
            .real("load.force_N")
            .input()
            .unit("N")
            .start_real(0.0)
            .describe("extra resultant, compressive positive, applied as uniform pressure over the top skin")
            .id(),
        facets: t
            .integer("surface.facets")
            .output()
            .len(4 * nf)
            .describe("surface facets: 0-based node indices, counter-clockwise seen from outside (+z)")
            .id(),
        surface_x: t.real("surface.x").output().len(3 * nn).unit("m").describe("current surface node positions").id(),
        surface_v: t.real("surface.v").output().len(3 * nn).unit("m/s").describe("current surface node velocities").id(),
        interface_force: t
            .real("interface.force_N")
            .output()
            .unit("N")
            .describe("total compressive force received by the surface (contact + load)")
            .id(),
        deflection: t
            .real("plate.center_deflection_m")
            .output()
            .unit("m")
            .describe("deflection of the back face at the plate centre, positive along -z")
            .id(),
        damaged: t
            .real("plate.damaged_area_m2")
            .output()
            .unit("m2")
            .describe("projected area where any ply has intralaminar (Hashin) damage")
            .id(),
        delaminated: t
            .real("plate.delaminated_area_m2")
            .output()
            .unit("m2")
            .describe("projected delaminated area: with plate.cohesive where any interface element has opened (damage 1), else where any interface has reached delamination onset (quadratic criterion)")
            .id(),
        onset_area: t
            .real("plate.delamination_onset_area_m2")
            .output()
            .unit("m2")
            .describe("projected area of delamination onset: with plate.cohesive where any interface element has begun to damage, else as plate.delaminated_area_m2")
            .id(),
        first_onset_t: t
            .real("plate.first_interface_damage_time_s")
            .output()
            .unit("s")
            .describe("with plate.cohesive: time of the first interface damage (onset; -1 before or without)")
            .id(),
        first_onset_f: t
            .real("plate.first_interface_damage_force_N")
            .output()
            .unit("N")
            .describe("with plate.cohesive: interface force at the first interface damage (-1 before or without)")
            .id(),
        first_open_interface: t
            .real("plate.first_opening_interface")
            .output()
            .describe("with plate.cohesive: the interface (0 = below the top ply) that opened first (-1 before or without)")
            .id(),
        e_interface: t
            .real("plate.interface_dissipation_J")
            .output()
            .unit("J")
            .describe("energy dissipated by the cohesive interfaces (part of energy.damage_J; 0 without plate.cohesive)")
            .id(),
        e_fracture: t
            .real("plate.interface_fracture_J")
            .output()
            .unit("J")
            .describe("fracture energy consumed by the cohesive interfaces by their law (never negative; with plate.cohesive_viscosity_s > 0 the viscous excess included; equal to plate.interface_dissipation_J, which books the same increments; the rest of the discrete work is energy.interface_switching_J; 0 without plate.cohesive)")
            .id(),
        damaged_ply_mode: t
            .real("plate.damaged_area_ply_mode_m2")
            .output()
            .len(4 * nplies)
            .unit("m2")
            .describe("damaged area per ply (top first) and Hashin mode [ft, fc, mt, mc]")
            .id(),
        first_damage_t: t
            .real("plate.first_damage_time_s")
            .output()
            .unit("s")
            .describe("time of the first intralaminar damage (-1 before)")
            .id(),
        first_damage_f: t
            .real("plate.first_damage_force_N")
            .output()
            .unit("N")
            .describe("interface force at the first intralaminar damage (-1 before)")
            .id(),
        first_delam_t: t
            .real("plate.first_delamination_time_s")
            .output()
            .unit("s")
            .describe("time of the first delamination: with plate.cohesive the first opening, else the first onset (-1 before)")
            .id(),
        first_delam_f: t
            .real("plate.first_delamination_force_N")
            .output()
            .unit("N")
            .describe("interface force at the first delamination: with plate.cohesive the first opening, else the first onset (-1 before)")
            .id(),
        max_nodal_f: t
            .real("plate.max_nodal_force_N")
            .output()
            .unit("N")
            .describe(
                "largest nodal contact force received so far (magnitude of one node's surface.f); \
                 over the node's area dx dy, the largest contact pressure",
            )
            .id(),
        max_step: t
            .real("target.max_communication_step_s")
            .output()
            .unit("s")
            .describe(
                "longest communication step at which the contact force held over the step does not ring the plies: \
                 a fifth of one element layer's through-thickness period pi t sqrt(rho / C33) \
                 (docs/interface.md; the master refuses a coarser coupling.step_s)",
            )
            .id(),
        momentum: t
            .real("plate.momentum_Ns")
            .output()
            .unit("N.s")
            .describe("momentum of the plate along -z")
            .id(),
        reaction: t
            .real("plate.support_impulse_Ns")
            .output()
            .unit("N.s")
            .describe("impulse of the support reactions on the plate so far, along +z")
            .id(),
        damage_map: t
            .real("plate.damage_map")
            .output()
            .len(nplies * nf)
            .unit("1")
            .describe("largest damage of any Hashin mode per ply (top first) and in-plane cell (row-major in x, from -x/2, -y/2)")
            .id(),
        cells_x: t
            .real("plate.cells_x")
            .output()
            .describe("in-plane cells along x of plate.damage_map")
            .id(),
        cells_y: t
            .real("plate.cells_y")
            .output()
            .describe("in-plane cells along y of plate.damage_map")
            .id(),
        e_kin: t.real("energy.kinetic_J").output().unit("J").describe("kinetic energy").id(),
        e_strain: t.real("energy.strain_J").output().unit("J").describe("recoverable strain energy").id(),
        e_hg: t.real("energy.hourglass_J").output().unit("J").describe("hourglass (stabilisation) energy").id(),
        e_dmg: t.real("energy.damage_J").output().unit("J").describe("energy dissipated by ply damage (sum of Y dd, never decreasing) and the cohesive interfaces").id(),
        e_iswitch: t
            .real("energy.interface_switching_J")
            .output()
            .unit("J")
            .describe("discrete work of the cohesive interfaces neither stored nor dissipated: damaged points whose normal gap crosses zero (plies that slap and part); a balance term, not a dissipation (0 without plate.cohesive)")
            .id(),
        e_switch: t
            .real("energy.ply_switching_J")
            .output()
            .unit("J")
            .describe("discrete work of the damaged plies neither stored nor dissipated: the non-conservative switch of the active damage with the stress sign (tension/compression modes); a balance term, not a dissipation")
            .id(),
        e_ext: t
            .real("energy.external_work_J")
            .output()
            .unit("J")
            .describe("work of the surface forces and the load")
            .id(),
        site0: VarId(0),
        ply_mode0: VarId(0),
        eroded: VarId(0),
    };
    let mut ids = ids;
    for (k, (suffix, unit, desc)) in SITE_VARS.iter().enumerate() {
        let id = t
            .real(&format!("plate.first_damage_{suffix}"))
            .output()
            .unit(unit)
            .describe(desc)
            .id();
        if k == 0 {
            ids.site0 = id;
        }
    }
    ids.eroded = t
        .real("plate.eroded_elements")
        .output()
        .describe("elements eroded (fibre failure or crushed below half their volume)")
        .id();
    for p in 0..nplies {
        for m in Mode::ALL {
            let id = t
                .real(&format!("plate.damaged_area_ply{p}_{}_m2", m.tag()))
                .output()
                .unit("m2")
                .describe(&format!(
                    "area of ply {p} (0 = top) damaged in Hashin mode {}",
                    m.tag()
                ))
                .id();
            if p == 0 && m == Mode::FibreTension {
                ids.ply_mode0 = id;
            }
        }
    }
    (t, ids)
}

fn to_model_error(e: PlateError) -> ModelError {
    match e {
        PlateError::OutOfRange {
            name,
            value,
            allowed,
        } => ModelError::OutOfRange {
            name,
            value,
            allowed,
        },
        other => ModelError::Other(other.to_string()),
    }
}

fn real_in(io: &Io, id: VarId, name: &str, (lo, hi): (f64, f64)) -> Result<f64, ModelError> {
    let v = io.real(id);
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(ModelError::OutOfRange {
            name: name.into(),
            value: v.to_string(),
            allowed: format!("[{lo}, {hi}]"),
        })
    }
}

/// The FMU model of the plate.
#[derive(Debug)]
pub struct PlateModel {
    config: PlateConfig,
    ids: Ids,
    plate: Option<Plate>,
    /// Diagnostic record of the plate's inputs (see [`RECORD_ENV`]).
    record: Option<std::fs::File>,
}

/// Environment variable naming a file to which the plate FMU writes its
/// parameters and, every communication step, the inputs it received (a
/// diagnostic: `plate_fmu::replay` reads it back and drives a plate alone
/// through the same steps, bit for bit, to trace what happens inside a
/// coupled run; `examples/onset_trace.rs`). Unset (the default): nothing
/// is written.
pub const RECORD_ENV: &str = "HAIL_PLATE_RECORD";

#[derive(Serialize, Deserialize)]
struct Saved {
    params: PlateParams,
    state: PlateState,
}

impl PlateModel {
    /// The plate, once set up.
    pub fn plate(&self) -> Option<&Plate> {
        self.plate.as_ref()
    }

    fn params(&self, io: &Io) -> Result<PlateParams, ModelError> {
        let i = &self.ids;
        let mut p = self.config.params(&PlateParams::default());
        p.length_x_m = real_in(io, i.lx, "plate.length_x_m", ranges::LENGTH_M)?;
        p.length_y_m = real_in(io, i.ly, "plate.length_y_m", ranges::LENGTH_M)?;
        p.ply_thickness_m = real_in(
            io,
            i.t_ply,
            "plate.ply_thickness_m",
            ranges::PLY_THICKNESS_M,
        )?;
        p.dt_safety = real_in(io, i.dt_safety, "plate.dt_safety", ranges::DT_SAFETY)?;
        p.cohesive_viscosity_s = real_in(
            io,
            i.cohesive_viscosity,
            "plate.cohesive_viscosity_s",
            ranges::COHESIVE_VISCOSITY_S,
        )?;
        p.ply.E1_Pa = real_in(io, i.e1, "ply.E1_Pa", E_RANGE)?;
        p.ply.E2_Pa = real_in(io, i.e2, "ply.E2_Pa", E_RANGE)?;
        p.ply.G12_Pa = real_in(io, i.g12, "ply.G12_Pa", E_RANGE)?;
        p.ply.G23_Pa = real_in(io, i.g23, "ply.G23_Pa", E_RANGE)?;
        p.ply.nu12 = real_in(io, i.nu12, "ply.nu12", NU_RANGE)?;
        p.ply.rho_kgpm3 = real_in(io, i.rho, "ply.rho_kgpm3", RHO_RANGE)?;
        Ok(p)
    }

    fn write_outputs(&self, io: &mut Io) {
        let Some(p) = &self.plate else { return };
        let i = self.ids;
        p.surface_positions(io.reals_mut(i.surface_x));
        p.surface_velocities(io.reals_mut(i.surface_v));
        io.set_real(i.interface_force, p.interface_force());
        io.set_real(i.deflection, p.center_deflection());
        io.set_real(i.damaged, p.damaged_area());
        io.set_real(i.delaminated, p.delaminated_area());
        let per = p.damaged_area_per_ply();
        let out = io.reals_mut(i.damaged_ply_mode);
        for (k, a) in per.iter().enumerate() {
            for m in Mode::ALL {
                out[4 * k + m as usize] = a[m as usize];
            }
        }
        for (k, a) in per.iter().enumerate() {
            for m in Mode::ALL {
                let j = 4 * k + m as usize;
                io.set_real(VarId(i.ply_mode0.0 + j), a[m as usize]);
            }
        }
        let site = match p.first_damage_site() {
            Some(s) => {
                let mut v = [0.0; 12];
                v[0] = s.ply as f64;
                v[1] = s.mode as usize as f64;
                v[2] = s.x;
                v[3] = s.y;
                v[4] = s.elements as f64;
                v[5] = s.peak_nodal_force;
                v[6..].copy_from_slice(&s.stress_ply);
                v
            }
            None => {
                let mut v = [0.0; 12];
                v[0] = -1.0;
                v[1] = -1.0;
                v
            }
        };
        io.set_real(i.eroded, p.eroded_elements() as f64);
        for (k, x) in site.into_iter().enumerate() {
            io.set_real(VarId(i.site0.0 + k), x);
        }
        let (t, f) = p
            .first_damage()
            .map(|v| (v[0], v[1]))
            .unwrap_or((-1.0, -1.0));
        io.set_real(i.first_damage_t, t);
        io.set_real(i.first_damage_f, f);
        let (t, f) = p
            .first_delamination()
            .map(|v| (v[0], v[1]))
            .unwrap_or((-1.0, -1.0));
        io.set_real(i.first_delam_t, t);
        io.set_real(i.first_delam_f, f);
        io.set_real(i.onset_area, p.delamination_onset_area());
        let (t, f) = p
            .first_interface_damage()
            .map(|v| (v.time, v.force))
            .unwrap_or((-1.0, -1.0));
        io.set_real(i.first_onset_t, t);
        io.set_real(i.first_onset_f, f);
        io.set_real(
            i.first_open_interface,
            p.first_opening()
                .map(|v| v.interface as f64)
                .unwrap_or(-1.0),
        );
        io.set_real(
            i.e_interface,
            p.cohesive_energies().map(|e| e[1]).unwrap_or(0.0),
        );
        io.set_real(i.e_fracture, p.interface_fracture_energy().unwrap_or(0.0));
        io.set_real(i.max_nodal_f, p.max_nodal_force());
        io.set_real(i.max_step, p.max_communication_step());
        io.set_real(i.momentum, -p.momentum()[2]);
        let (cx, cy) = p.cells();
        io.set_real(i.cells_x, cx as f64);
        io.set_real(i.cells_y, cy as f64);
        let per = cx * cy;
        let out = io.reals_mut(i.damage_map);
        for k in 0..p.layup().len() {
            out[k * per..(k + 1) * per].copy_from_slice(&p.damage_map(k));
        }
        io.set_real(i.reaction, p.reaction_impulse()[2]);
        let e = p.energies();
        io.set_real(i.e_kin, e.kinetic);
        io.set_real(i.e_strain, e.strain);
        io.set_real(i.e_hg, e.hourglass);
        io.set_real(i.e_dmg, e.dissipated);
        io.set_real(i.e_switch, p.ply_switching_energy());
        io.set_real(i.e_iswitch, p.interface_switching_energy());
        io.set_real(i.e_ext, e.external_work);
    }

    fn read_inputs(&mut self, io: &Io) -> Result<(), ModelError> {
        let i = self.ids;
        let p = self
            .plate
            .as_mut()
            .ok_or_else(|| ModelError::Other("step before setup".into()))?;
        p.set_surface_forces(io.reals(i.surface_f))
            .map_err(to_model_error)?;
        p.set_load(io.real(i.load)).map_err(to_model_error)?;
        Ok(())
    }
}

impl FmuModel for PlateModel {
    type Config = PlateConfig;

    fn info(config: &PlateConfig) -> ModelInfo {
        let (variables, _) = table(config);
        ModelInfo {
            model_identifier: "plate".into(),
            model_name: "plate".into(),
            description: format!(
                "Composite plate: {} [{}] laminate of solid hexahedra (one-point, physical hourglass control), \
                 explicit dynamics, Hashin ply damage and delamination onset; edges {}",
                config.material.name, config.layup_deg, config.edges
            ),
            token: fmi_export::guid_token(&variables.signature("hail-plate-1")),
            default_start_time: 0.0,
            default_stop_time: 1e-3,
            default_step_size: 1e-6,
            variables,
        }
    }

    fn new(config: PlateConfig) -> Result<Self, ModelError> {
        config.validate().map_err(to_model_error)?;
        let (_, ids) = table(&config);
        Ok(PlateModel {
            config,
            ids,
            plate: None,
            record: None,
        })
    }

    fn setup(&mut self, io: &mut Io) -> Result<(), ModelError> {
        let params = self.params(io)?;
        let plate = Plate::new(params).map_err(to_model_error)?;
        if 3 * plate.surface_node_count() != io.reals(self.ids.surface_x).len() {
            return Err(ModelError::Other(format!(
                "mesh has {} surface nodes, the variable table {}",
                plate.surface_node_count(),
                io.reals(self.ids.surface_x).len() / 3
            )));
        }
        for (k, f) in plate.surface_facets().iter().enumerate() {
            for a in 0..4 {
                io.ints_mut(self.ids.facets)[4 * k + a] = f[a] as i32;
            }
        }
        if let Some(path) = std::env::var_os(RECORD_ENV) {
            let f = crate::replay::create(std::path::Path::new(&path), plate.params())
                .map_err(|e| ModelError::Other(format!("{RECORD_ENV}: {e}")))?;
            self.record = Some(f);
        }
        self.plate = Some(plate);
        self.read_inputs(io)?;
        self.write_outputs(io);
        Ok(())
    }

    fn step(&mut self, _t: f64, h: f64, io: &mut Io) -> Result<(), ModelError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(ModelError::OutOfRange {
                name: "communication step".into(),
                value: h.to_string(),
                allowed: "> 0 s".into(),
            });
        }
        self.read_inputs(io)?;
        let p = self
            .plate
            .as_mut()
            .ok_or_else(|| ModelError::Other("step before setup".into()))?;
        let t0 = p.time();
        if let Some(f) = self.record.as_mut() {
            crate::replay::append(
                f,
                t0,
                h,
                io.real(self.ids.load),
                io.reals(self.ids.surface_f),
            )
            .map_err(|e| ModelError::Other(format!("{RECORD_ENV}: {e}")))?;
        }
        p.advance(t0 + h).map_err(|e| ModelError::Failed {
            time: t0,
            message: e.to_string(),
        })?;
        self.write_outputs(io);
        Ok(())
    }

    fn save(&self) -> Result<Vec<u8>, ModelError> {
        let blob = self.plate.as_ref().map(|p| Saved {
            params: p.params().clone(),
            state: p.state(),
        });
        bincode::serialize(&blob).map_err(|e| ModelError::Other(format!("save: {e}")))
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let blob: Option<Saved> =
            bincode::deserialize(bytes).map_err(|e| ModelError::Other(format!("restore: {e}")))?;
        match blob {
            None => {
                self.plate = None;
                Ok(())
            }
            Some(s) => {
                if self
                    .plate
                    .as_ref()
                    .map(|p| p.params() != &s.params)
                    .unwrap_or(true)
                {
                    self.plate = Some(Plate::new(s.params).map_err(to_model_error)?);
                }
                self.plate
                    .as_mut()
                    .expect("built above")
                    .set_state(s.state)
                    .map_err(to_model_error)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_errors_name_the_field() {
        let e = toml::from_str::<PlateConfig>("layup_deg = \"0,95\"").unwrap_err();
        assert!(e.to_string().contains("plate.layup_deg"), "{e}");
        let e = toml::from_str::<PlateConfig>("edges = \"pinned\"").unwrap_err();
        assert!(e.to_string().contains("plate.edges"), "{e}");
        let e = toml::from_str::<PlateConfig>("elements_x = 7").unwrap_err();
        assert!(e.to_string().contains("plate.elements_x"), "{e}");
        let c: PlateConfig = toml::from_str("layup_deg = \"[0/90]s\"").unwrap();
        assert_eq!(c.layup_deg, "[0/90]s");
        // the variable table sizes the per-ply output by the layup
        let (t, ids) = table(&c);
        assert_eq!(t.get(ids.damaged_ply_mode).len, 16);
        assert_eq!(t.get(ids.surface_x).len, 3 * 61 * 41);
    }

    #[test]
    fn cohesive_viscosity_is_range_checked_and_defaults_to_the_file() {
        let cfg: PlateConfig =
            toml::from_str("layup_deg = \"0,90\"\nelements_x = 4\nelements_y = 4\ncohesive = true")
                .unwrap();
        let info = PlateModel::info(&cfg);
        let (t, ids) = table(&cfg);
        let v = t.get(ids.cohesive_viscosity);
        assert_eq!(v.name, "plate.cohesive_viscosity_s");
        assert_eq!(v.start, Some(fmi_export::model::Start::Real(0.0)));
        // a negative viscosity: a clear error naming the parameter
        let mut m = PlateModel::new(cfg.clone()).unwrap();
        let mut io = Io::new(&info.variables);
        io.set_real(m.ids.cohesive_viscosity, -1e-9);
        let e = m.setup(&mut io).unwrap_err().to_string();
        assert!(
            e.contains("plate.cohesive_viscosity_s") && e.contains("[0, 1]"),
            "{e}"
        );
        // set: the plate's law has it
        let mut m = PlateModel::new(cfg.clone()).unwrap();
        let mut io = Io::new(&info.variables);
        io.set_real(m.ids.cohesive_viscosity, 1e-7);
        m.setup(&mut io).unwrap();
        let law = m.plate().unwrap().cohesive().unwrap().laws()[0];
        assert_eq!(law.viscosity, 1e-7);
        // the material file's value is the parameter's default
        let mut file = cfg.clone();
        file.material.interface_viscosity_s = Some(2e-8);
        let (t, ids) = table(&file);
        assert_eq!(
            t.get(ids.cohesive_viscosity).start,
            Some(fmi_export::model::Start::Real(2e-8))
        );
        let mut bad = cfg.material.clone();
        bad.interface_viscosity_s = Some(-1.0);
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("ply.interface_viscosity_s"), "{e}");
    }

    #[test]
    fn state_round_trip_continues_bit_for_bit() {
        let cfg: PlateConfig =
            toml::from_str("layup_deg = \"0,90\"\nelements_x = 4\nelements_y = 4").unwrap();
        let mut m = PlateModel::new(cfg.clone()).unwrap();
        let mut io = Io::new(&PlateModel::info(&cfg).variables);
        io.set_real(m.ids.load, 1e3);
        m.setup(&mut io).unwrap();
        m.step(0.0, 1e-6, &mut io).unwrap();
        let saved = m.save().unwrap();
        m.step(1e-6, 1e-6, &mut io).unwrap();
        let a = io.real(m.ids.deflection);
        let mut fresh = PlateModel::new(cfg).unwrap();
        fresh.restore(&saved).unwrap();
        let mut io2 = io.clone();
        fresh.step(1e-6, 1e-6, &mut io2).unwrap();
        assert_eq!(a.to_bits(), io2.real(fresh.ids.deflection).to_bits());
        assert!(a != 0.0);
    }
}

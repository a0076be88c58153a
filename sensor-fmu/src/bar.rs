//! The pressure bar: the O-grid mesh on the shared explicit solid
//! ([`fe::ExplicitSolid`]: lumped masses, one-point hexahedra with
//! hourglass control, central differences with the stable step,
//! deterministic parallel element loop), with the bar's own parts: the
//! impact face that carries the contact forces, the far-end condition
//! (free, fixed, or the non-reflecting dashpot), and the gauge.
//!
//! Small-strain, total formulation: nodal forces are an exact linear
//! function of the displacements (bar strains are ~1e-4), so the dynamic
//! state is just `u, v` and save/restore is bit-exact.

use serde::{Deserialize, Serialize};

use crate::boundary::{end_face, Face, FarEnd};
use crate::energy::Energies;
use crate::error::{BarError, Result};
use crate::gauge::Gauge;
use crate::mesh::{cylinder_part, Mesh, SectionDivisions, Symmetry};
use fe::hex8::HexGeometry;
use fe::material::{LinearElastic, Material, PreparedElastic};
use fe::{ExplicitSolid, SolidParams, SolidState};

/// Parameters of a bar; the defaults are the lab's pressure bar
/// (models/bar/pressure-bar.toml).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BarParams {
    /// Diameter (m). Default 0.080: wider than the ~50 mm crushed footprint
    /// of the reference hailstone.
    pub diameter_m: f64,
    /// Length (m). Default 1.0.
    pub length_m: f64,
    /// Element layers along the bar. Default 232 (4.31 mm; 80 x 232 =
    /// 18,560 elements, the reference model's count).
    pub elements_along: usize,
    /// Cross-section divisions. Default 4 x 4 (80 elements, 89 nodes).
    pub section: SectionDivisions,
    /// Material. Default aluminium, E = 70 GPa, nu = 0.33, rho = 2700 kg/m^3.
    pub material: LinearElastic,
    /// Far-end condition. Default non-reflecting.
    pub far_end: FarEnd,
    /// Distance of the gauge station from the impact face (m). Default 0.25
    /// (delay x / c0 = 49.1 us).
    pub gauge_distance_m: f64,
    /// Dimensionless hourglass stiffness coefficient `Q`. Default 0.3: with
    /// 0.1 the impact face hourglassed under the concentrated contact loads
    /// of a 150 m/s hailstone and the face swept through SPH particles.
    pub hourglass_coefficient: f64,
    /// Safety factor on the stable time step. Default 0.9.
    pub dt_safety: f64,
    /// The whole bar (default) or its quarter with symmetry conditions
    /// (normal impacts on the axis). Scalar read-outs (gauge, face force,
    /// energies, mass, load) are always for the whole bar; the surface
    /// arrays are those of the modelled part.
    pub symmetry: Symmetry,
}

impl Default for BarParams {
    fn default() -> Self {
        BarParams {
            diameter_m: 0.08,
            length_m: 1.0,
            elements_along: 232,
            section: SectionDivisions::default(),
            material: LinearElastic::ALUMINIUM,
            far_end: FarEnd::NonReflecting,
            gauge_distance_m: 0.25,
            hourglass_coefficient: 0.3,
            dt_safety: 0.9,
            symmetry: Symmetry::None,
        }
    }
}

/// Allowed ranges, shared with the FMU's modelDescription.
pub mod ranges {
    pub const DIAMETER_M: (f64, f64) = (1e-3, 1.0);
    pub const LENGTH_M: (f64, f64) = (1e-2, 20.0);
    pub const ELEMENTS_ALONG: (usize, usize) = (1, 20_000);
    pub const GAUGE_M: (f64, f64) = (0.0, 20.0);
    pub const HOURGLASS: (f64, f64) = (0.0, 1.0);
    pub const DT_SAFETY: (f64, f64) = (0.05, 1.0);
}

fn check(name: &str, v: f64, (lo, hi): (f64, f64)) -> Result<()> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(BarError::range(name, v, &format!("[{lo}, {hi}]")))
    }
}

impl BarParams {
    /// Parse a bar model file (TOML, fields of [`BarParams`], all optional).
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| BarError::Input(format!("bar model file: {e}")))
    }

    /// Check every parameter against its range.
    pub fn validate(&self) -> Result<()> {
        check("bar.diameter_m", self.diameter_m, ranges::DIAMETER_M)?;
        check("bar.length_m", self.length_m, ranges::LENGTH_M)?;
        let (lo, hi) = ranges::ELEMENTS_ALONG;
        if !(lo..=hi).contains(&self.elements_along) {
            return Err(BarError::range(
                "bar.elements_along",
                self.elements_along,
                &format!("{lo}..={hi}"),
            ));
        }
        self.section.validate_for(self.symmetry)?;
        self.material.validate("bar")?;
        check(
            "bar.hourglass_coefficient",
            self.hourglass_coefficient,
            ranges::HOURGLASS,
        )?;
        if !(self.dt_safety > ranges::DT_SAFETY.0 && self.dt_safety <= ranges::DT_SAFETY.1) {
            return Err(BarError::range(
                "bar.dt_safety",
                self.dt_safety,
                "(0.05, 1]",
            ));
        }
        self.check_gauge(self.length_m)
    }

    fn check_gauge(&self, length: f64) -> Result<()> {
        let g = self.gauge_distance_m;
        if !(g.is_finite() && g > 0.0 && g < length) {
            return Err(BarError::range(
                "gauge.distance_m",
                g,
                &format!("(0, bar.length_m = {length}) m"),
            ));
        }
        Ok(())
    }
}

/// The dynamic state of a bar: everything that changes during a run. The
/// rest of a [`Bar`] is a function of its parameters and mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BarState {
    /// Time, displacements, velocities, work and dashpot loss of the solid.
    pub solid: SolidState<()>,
    /// Held surface forces, 3 per surface node.
    pub surface_f: Vec<f64>,
    /// Held load resultant (N, compressive positive).
    pub load: f64,
}

/// The pressure bar.
#[derive(Debug)]
pub struct Bar {
    params: BarParams,
    solid: ExplicitSolid<PreparedElastic>,
    mat: LinearElastic,
    face: Face,
    surface_x0: Vec<f64>,
    gauge: Gauge,
    surface_f: Vec<f64>,
    load: f64,
    /// Copies of the modelled part that make the whole bar (1, or 4 for a quarter).
    copies: f64,
}

/// The contact surface (docs/interface.md).
#[derive(Debug, Clone, Copy)]
pub struct Surface<'a> {
    /// Global node index of each surface node.
    pub nodes: &'a [u32],
    /// Reference positions, 3 per surface node (m).
    pub positions: &'a [f64],
    /// Quadrilateral facets, 0-based surface-node indices, CCW from +z.
    pub facets: &'a [[u32; 4]],
    /// Consistent tributary area of each surface node (m^2).
    pub node_area: &'a [f64],
}

impl Bar {
    /// Build the generated O-grid bar from its parameters.
    pub fn new(params: BarParams) -> Result<Bar> {
        params.validate()?;
        let mesh = cylinder_part(
            params.diameter_m,
            params.length_m,
            params.section,
            params.elements_along,
            params.symmetry,
        );
        Bar::build(mesh, params)
    }

    /// Build a bar on a user mesh (for example from [`Mesh::read`]). The
    /// geometry fields of `params` (diameter, length, divisions) are not
    /// used; the impact face is the mesh's top face `z = 0`.
    pub fn from_mesh(mesh: Mesh, params: BarParams) -> Result<Bar> {
        params.material.validate("bar")?;
        check(
            "bar.hourglass_coefficient",
            params.hourglass_coefficient,
            ranges::HOURGLASS,
        )?;
        if !(params.dt_safety > ranges::DT_SAFETY.0 && params.dt_safety <= ranges::DT_SAFETY.1) {
            return Err(BarError::range(
                "bar.dt_safety",
                params.dt_safety,
                "(0.05, 1]",
            ));
        }
        let zmin = mesh
            .nodes
            .iter()
            .map(|p| p[2])
            .fold(f64::INFINITY, f64::min);
        params.check_gauge(-zmin)?;
        Bar::build(mesh, params)
    }

    fn build(mesh: Mesh, params: BarParams) -> Result<Bar> {
        let mat = params.material;
        let face = end_face(&mesh, true)?;
        let far = end_face(&mesh, false)?;
        let mut solid = ExplicitSolid::new(
            mesh,
            vec![mat.prepare()],
            Vec::new(),
            SolidParams {
                hourglass_coefficient: params.hourglass_coefficient,
                dt_safety: params.dt_safety,
            },
        )?;
        match params.far_end {
            FarEnd::Free => {}
            FarEnd::Fixed => {
                for &n in &far.nodes {
                    for dir in 0..3 {
                        solid.fix(n, dir);
                    }
                }
            }
            FarEnd::NonReflecting => {
                // axial dashpot rho c0 a_I per end node (data.md section 2)
                let z = mat.density() * mat.bar_wave_speed();
                for (k, &n) in far.nodes.iter().enumerate() {
                    solid.set_dashpot(n, 2, z * far.node_area[k]);
                }
            }
        }
        if params.symmetry == Symmetry::Quarter {
            // symmetry planes x = 0 and y = 0: no normal displacement
            let on_plane: Vec<[bool; 2]> = solid
                .mesh()
                .nodes
                .iter()
                .map(|p| [p[0] == 0.0, p[1] == 0.0])
                .collect();
            for (n, on) in on_plane.iter().enumerate() {
                for dir in 0..2 {
                    if on[dir] {
                        solid.fix(n as u32, dir);
                    }
                }
            }
        }
        solid.set_loaded_nodes(&face.nodes);
        let mesh = solid.mesh();
        let surface_x0 = face
            .nodes
            .iter()
            .flat_map(|&n| mesh.nodes[n as usize])
            .collect();
        let gauge = Gauge::new(
            mesh,
            solid.geometry(),
            params.gauge_distance_m,
            mat.youngs_modulus(),
            face.area,
        );
        let nf = face.nodes.len();
        let copies = params.symmetry.copies();
        Ok(Bar {
            params,
            solid,
            mat,
            surface_x0,
            gauge,
            surface_f: vec![0.0; 3 * nf],
            load: 0.0,
            copies,
            face,
        })
    }

    /// Put the held surface forces and load on the face nodes.
    fn update_external(&mut self) {
        let a = self.face.area;
        let fe = self.solid.f_ext_mut();
        for (k, &n) in self.face.nodes.iter().enumerate() {
            let n = n as usize;
            let share = self.face.node_area[k] / a;
            fe[3 * n] = self.surface_f[3 * k];
            fe[3 * n + 1] = self.surface_f[3 * k + 1];
            fe[3 * n + 2] = self.surface_f[3 * k + 2] - self.load / self.copies * share;
        }
    }

    /// Advance to `t_end` in equal sub-steps no longer than the stable step.
    /// Does nothing if `t_end <= time()`.
    pub fn advance(&mut self, t_end: f64) -> Result<()> {
        Ok(self.solid.advance(t_end)?)
    }

    /// Set the nodal contact forces on the surface (N, 3 per surface node,
    /// global frame), held until changed.
    pub fn set_surface_forces(&mut self, f: &[f64]) -> Result<()> {
        if f.len() != self.surface_f.len() {
            return Err(BarError::Input(format!(
                "surface forces: {} values, expected {}",
                f.len(),
                self.surface_f.len()
            )));
        }
        if let Some(i) = f.iter().position(|x| !x.is_finite()) {
            return Err(BarError::Input(format!("surface force {i} is {}", f[i])));
        }
        self.surface_f.copy_from_slice(f);
        self.update_external();
        Ok(())
    }

    /// Set the load resultant on the whole bar (N, compressive positive),
    /// applied as a uniform pressure over the face and added to the surface
    /// forces.
    pub fn set_load(&mut self, force: f64) -> Result<()> {
        if !force.is_finite() {
            return Err(BarError::Input(format!("load {force}")));
        }
        self.load = force;
        self.update_external();
        Ok(())
    }

    /// The contact surface: nodes, reference positions, facets.
    pub fn surface(&self) -> Surface<'_> {
        Surface {
            nodes: &self.face.nodes,
            positions: &self.surface_x0,
            facets: &self.face.facets,
            node_area: &self.face.node_area,
        }
    }

    /// Number of surface nodes `Nn`.
    pub fn surface_node_count(&self) -> usize {
        self.face.nodes.len()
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

    /// Gauge reading `E A <eps_zz>` at the gauge station (N, compressive
    /// positive), for the whole bar.
    pub fn gauge_force(&self) -> f64 {
        self.read_gauge(&self.gauge)
    }

    /// A further gauge at `distance` from the face (read with [`Bar::read_gauge`]).
    pub fn gauge_at(&self, distance: f64) -> Gauge {
        Gauge::new(
            self.solid.mesh(),
            self.solid.geometry(),
            distance,
            self.mat.youngs_modulus(),
            self.face.area,
        )
    }

    /// Read a gauge made by [`Bar::gauge_at`] (whole bar).
    pub fn read_gauge(&self, g: &Gauge) -> f64 {
        self.copies
            * g.read(
                self.solid.mesh(),
                self.solid.geometry(),
                self.solid.displacements(),
            )
    }

    /// Total compressive force on the face of the whole bar, `-sum f_z + load` (N).
    pub fn interface_force(&self) -> f64 {
        let mut s = 0.0;
        for k in 0..self.face.nodes.len() {
            s -= self.surface_f[3 * k + 2];
        }
        self.copies * s + self.load
    }

    /// Energies of the whole bar at the current time.
    pub fn energies(&self) -> Energies {
        let e = self.solid.energies();
        let c = self.copies;
        Energies {
            kinetic: c * e.kinetic,
            strain: c * e.strain,
            hourglass: c * e.hourglass,
            external_work: c * e.external_work,
            boundary_loss: c * e.boundary_loss,
            dissipated: c * e.dissipated,
        }
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.solid.time()
    }
    /// Sub-steps taken so far.
    pub fn steps(&self) -> u64 {
        self.solid.steps()
    }
    /// Stable time step (s), safety factor included.
    pub fn dt_stable(&self) -> f64 {
        self.solid.dt_stable()
    }
    /// The parameters.
    pub fn params(&self) -> &BarParams {
        &self.params
    }
    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        self.solid.mesh()
    }
    /// Element geometry by class.
    pub fn geometry(&self) -> &[HexGeometry] {
        self.solid.geometry()
    }
    /// The explicit solid the bar is made of.
    pub fn solid(&self) -> &ExplicitSolid<PreparedElastic> {
        &self.solid
    }
    /// Number of elements.
    pub fn element_count(&self) -> usize {
        self.solid.element_count()
    }
    /// Section area of the whole bar's face (m^2).
    pub fn section_area(&self) -> f64 {
        self.copies * self.face.area
    }
    /// Total mass of the whole bar (kg).
    pub fn total_mass(&self) -> f64 {
        self.copies * self.solid.total_mass()
    }
    /// The modelled part (whole bar or quarter).
    pub fn symmetry(&self) -> Symmetry {
        self.params.symmetry
    }
    /// The material.
    pub fn material(&self) -> &LinearElastic {
        &self.mat
    }
    /// Nodal displacements (3 per node).
    pub fn displacements(&self) -> &[f64] {
        self.solid.displacements()
    }
    /// Internal nodal forces at the current displacements (3 per node).
    pub fn internal_forces(&self) -> &[f64] {
        self.solid.internal_forces()
    }
    /// Set displacements and velocities directly (3 per node), e.g. for a patch test.
    pub fn set_motion(&mut self, u: &[f64], v: &[f64]) -> Result<()> {
        Ok(self.solid.set_motion(u, v)?)
    }

    /// The dynamic state.
    pub fn state(&self) -> BarState {
        BarState {
            solid: self.solid.state().clone(),
            surface_f: self.surface_f.clone(),
            load: self.load,
        }
    }

    /// Replace the dynamic state by one taken from a bar with the same
    /// parameters; the derived arrays are recomputed, so the run continues
    /// bit for bit.
    pub fn set_state(&mut self, st: BarState) -> Result<()> {
        if st.surface_f.len() != self.surface_f.len() {
            return Err(BarError::State("state of a different mesh".into()));
        }
        self.solid
            .set_state(st.solid)
            .map_err(|e| BarError::State(e.to_string()))?;
        self.surface_f = st.surface_f;
        self.load = st.load;
        self.update_external();
        Ok(())
    }

    /// Serialise parameters and state (bincode).
    pub fn save(&self) -> Vec<u8> {
        bincode::serialize(&(&self.params, &self.state())).expect("bincode of plain data")
    }

    /// Parameters stored in a [`Bar::save`] blob.
    pub fn saved_params(bytes: &[u8]) -> Result<BarParams> {
        let (p, _): (BarParams, BarState) = bincode::deserialize(bytes)
            .map_err(|e| BarError::State(format!("corrupt state: {e}")))?;
        Ok(p)
    }

    /// Restore from [`Bar::save`]; the parameters must match this bar's.
    pub fn restore(&mut self, bytes: &[u8]) -> Result<()> {
        let (p, st): (BarParams, BarState) = bincode::deserialize(bytes)
            .map_err(|e| BarError::State(format!("corrupt state: {e}")))?;
        if p != self.params {
            return Err(BarError::State(
                "state of a bar with other parameters".into(),
            ));
        }
        self.set_state(st)
    }
}

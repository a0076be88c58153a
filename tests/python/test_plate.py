"""plate.fmu (issue 12): fmpy validates it in both FMI versions; its
variables are those of docs/interface.md plus the plate's, and its String
settings sit in resources/config.toml."""

import zipfile

import pytest
from conftest import ROOT, run_hail
from fmpy import read_model_description
from fmpy.validation import validate_fmu


@pytest.fixture(scope="session")
def plate_fmus(tmp_path_factory):
    """{2: dir, 3: dir}: plate.fmu + projectile.fmu + system.ssd of the plate scenario."""
    out = {}
    for version in (2, 3):
        d = tmp_path_factory.mktemp(f"plate-fmi{version}")
        # a coarse mesh: validation checks the structure, and FMI 2 spells
        # every array element as its own variable
        run_hail("fmu", "build", "--out", d, "--fmi", version,
                 "--scenario", ROOT / "models/scenarios/plate-reference.toml",
                 "--set", "target.plate.elements_x=16", "--set", "target.plate.elements_y=16")
        out[version] = d
    return out


@pytest.mark.parametrize("version", [2, 3])
def test_fmpy_validate_plate(plate_fmus, version):
    assert (plate_fmus[version] / "plate.fmu").is_file()
    assert (plate_fmus[version] / "projectile.fmu").is_file()
    assert (plate_fmus[version] / "system.ssd").is_file()
    assert validate_fmu(str(plate_fmus[version] / "plate.fmu")) == []


@pytest.mark.parametrize("version", [2, 3])
def test_plate_variables_and_config(plate_fmus, version):
    path = plate_fmus[version] / "plate.fmu"
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == "plate"
    names = {v.name.split("[")[0] for v in md.modelVariables}
    for n in ["surface.f", "surface.x", "surface.v", "surface.facets", "load.force_N", "interface.force_N",
              "plate.length_x_m", "plate.length_y_m", "plate.ply_thickness_m",
              "ply.E1_Pa", "ply.E2_Pa", "ply.G12_Pa", "ply.G23_Pa", "ply.nu12", "ply.rho_kgpm3",
              "plate.center_deflection_m", "plate.damaged_area_m2", "plate.delaminated_area_m2",
              "energy.kinetic_J", "energy.strain_J", "energy.damage_J", "energy.hourglass_J"]:
        assert n in names, n
    with zipfile.ZipFile(path) as z:
        cfg = z.read("resources/config.toml").decode()
    assert 'layup_deg = "45,0,-45,90,90,-45,0,45"' in cfg
    assert 'edges = "clamped"' in cfg
    assert 'name = "IM7/8552"' in cfg


def test_fmpy_coupled_plate_gives_hails_center_deflection(tmp_path):
    """projectile.fmu + plate.fmu coupled by fmpy (Jacobi, the FMUs and
    parameters of a `hail run`) end with the centre deflection, contact force
    and plate momentum that `hail` reports (1 %)."""
    import numpy as np
    from conftest import read_summary
    from fmu_tools import jacobi

    out = tmp_path / "run"
    run_hail("run", "models/scenarios/plate-reference.toml", "--out", out, "--quiet",
             "--set", "projectile.spacing_m=0.005", "--set", "run.end_time_s=1e-4",
             "--set", "coupling.algorithm=jacobi",
             "--set", "target.plate.length_x_m=0.08", "--set", "target.plate.length_y_m=0.08",
             "--set", "target.plate.elements_x=16", "--set", "target.plate.elements_y=16",
             "--set", 'target.plate.layup_deg="0,90,90,0"', "--set", "output.figures=false")
    s = read_summary(out)
    names = ["plate.plate.center_deflection_m", "plate.plate.momentum_Ns", "projectile.contact.force_N"]
    times, rows, names = jacobi(out / "fmus", out, record=names)
    w = rows[-1, 0]
    assert abs(s["target_outputs"]["plate.center_deflection_m"]) > 0
    assert w == pytest.approx(s["target_outputs"]["plate.center_deflection_m"], rel=0.01)
    assert rows[-1, 1] == pytest.approx(s["target_outputs"]["plate.momentum_Ns"], rel=0.01)
    assert np.max(rows[:, 2]) == pytest.approx(s["peak_contact_force_N"], rel=0.01)

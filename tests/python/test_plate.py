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
        run_hail("fmu", "build", "--out", d, "--fmi", version,
                 "--scenario", ROOT / "models/scenarios/plate-reference.toml")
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

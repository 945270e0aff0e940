"""The module's functions: catalog, pack, evaluate, recognize, and the errors they raise."""

import json
import subprocess

import numpy as np
import pytest

import opapack


def test_version_and_methods():
    assert opapack.__version__
    methods = opapack.methods()
    assert methods[:4] == ["firstfit", "dbl", "minz", "hm"]
    assert "opa" in methods and "irbpp" in methods


def test_catalog_looks_objects_up_as_dicts(catalog):
    assert len(catalog) >= 1234
    subsets = catalog.subsets()
    assert {"kitchen", "hardware_stationery", "daily_necessities"} <= set(subsets)
    kitchen = catalog.ids("kitchen")
    assert len(kitchen) == subsets["kitchen"]
    first = catalog[kitchen[0]]
    assert first["id"] == kitchen[0] and first["subset"] == "kitchen"
    assert set(first["properties"]) >= {"soft", "sharp", "fragile", "density_level", "edible", "flammable"}
    assert kitchen[0] in catalog and "no-such-object" not in catalog
    with pytest.raises(KeyError, match="no-such-object"):
        catalog["no-such-object"]
    listed = catalog.list("kitchen")
    assert [o["id"] for o in listed] == kitchen


def test_mesh_arrays_are_read_only_views_that_keep_the_catalog_alive():
    catalog = opapack.Catalog()
    object_id = catalog.ids("kitchen")[0]
    a, b = catalog.mesh(object_id), catalog.mesh(object_id)
    assert np.shares_memory(a["vertices"], b["vertices"])  # no copy
    vertices, faces = a["vertices"], a["faces"]
    assert vertices.dtype == np.float64 and vertices.shape[1] == 3
    assert faces.dtype == np.int32 and faces.shape[1] == 3
    assert faces.min() >= 0 and faces.max() < len(vertices)
    with pytest.raises(ValueError):
        vertices[0, 0] = 1.0
    del catalog, b
    assert np.isfinite(vertices).all()  # still valid: the view owns a reference to its catalog


def test_error_classes_exit_as_the_cli_does():
    # docs/cli.md's exit codes, as the C++ library gives them to the classes.
    expected = {"usage": 2, "input": 3, "output": 4, "unavailable": 5, "internal": 1}
    classes = [opapack.UsageError, opapack.InputError, opapack.OutputError, opapack.UnavailableError, opapack.InternalError]
    assert {c.kind: c.exit_code for c in classes} == expected


def test_errors_carry_the_kind_and_name_the_value(tmp_path):
    with pytest.raises(opapack.UsageError, match="unknown method 'nope'") as e:
        opapack.pack("nope", subset="kitchen")
    assert isinstance(e.value, ValueError) and e.value.kind == "usage" and e.value.exit_code == 2
    with pytest.raises(opapack.UsageError, match=r"seed=-1 is not a whole number"):
        opapack.pack("hm", seed=-1)
    with pytest.raises(opapack.UsageError, match=r"seed=18446744073709551616"):
        opapack.pack("hm", seed=2**64)
    with pytest.raises(opapack.UsageError, match="unknown keyword 'sede'"):
        opapack.pack("hm", sede=3)
    with pytest.raises(opapack.UsageError, match=r"container_cm=\(32, 32\) is not 3 finite numbers"):
        opapack.pack("hm", container_cm=(32, 32))
    with pytest.raises(opapack.UsageError, match=r"cell_cm=nan is not a finite number"):
        opapack.pack("hm", cell_cm=float("nan"))
    with pytest.raises(opapack.UsageError, match="too small for every object"):
        opapack.pack("hm", subset="kitchen", container_cm=(1, 1, 1))
    with pytest.raises(opapack.UsageError, match="unknown or empty subset 'no_such_subset'"):
        opapack.pack("hm", subset="no_such_subset")
    missing = tmp_path / "missing.json"
    with pytest.raises(opapack.InputError, match="missing.json"):
        opapack.Catalog.load(missing)
    bad_rules = tmp_path / "rules.json"
    bad_rules.write_text("{\"avoid\": [")
    with pytest.raises(opapack.InputError, match="rules.json"):
        opapack.pack("hm", subset="kitchen", rules=bad_rules)
    with pytest.raises(opapack.UsageError, match="is one string"):
        opapack.evaluate("hm")


def test_pack_gives_the_placements_of_the_command(opapack_bin, tmp_path):
    out = tmp_path / "pack.json"
    subprocess.run([opapack_bin, "pack", "--subset", "kitchen", "--method", "hm", "--seed", "7", "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL)
    cli = json.loads(out.read_text())
    ours = opapack.pack("hm", subset="kitchen", seed=7)
    assert ours["format"] == "opapack-pack-result"
    assert ours["placements"] == cli["placements"]
    assert ours["metrics"]["compactness"] == cli["metrics"]["compactness"]


def test_evaluate_reports_every_method_and_repeats_itself():
    def without_timings(report):
        out = {}
        for name, method in report["methods"].items():
            out[name] = {k: v for k, v in method.items() if k not in ("decision_ms", "settle_ms", "sequences")}
            out[name]["compactness_per_sequence"] = [s["compactness"] for s in method["sequences"]]
        return out

    a = opapack.evaluate(["dbl", "hm"], subset="kitchen", sequences=3, seed=11, sequence_length=30, workers=2)
    b = opapack.evaluate(["dbl", "hm"], subset="kitchen", sequences=3, seed=11, sequence_length=30, workers=1)
    assert set(a["methods"]) == {"dbl", "hm"}
    assert len(a["methods"]["hm"]["sequences"]) == 3
    assert 0 < a["methods"]["hm"]["compactness"] < 1
    assert without_timings(a) == without_timings(b)


def test_recognize_labels_names_and_rows():
    mug = opapack.recognize("ceramic mug")
    assert mug["name"] == "ceramic mug"
    assert mug["properties"]["fragile"] is True
    assert mug["rationale"] and 0 <= mug["confidence"] <= 1
    rows = opapack.recognize(["bottle of bleach", {"name": "loaf of bread", "length_cm": 25, "width_cm": 12, "height_cm": 10}])
    assert rows[0]["properties"]["household_chemical"] is True
    assert rows[1]["properties"]["edible"] is True
    assert opapack.recognize(["bottle of bleach"]) == [rows[0]]  # deterministic
    with pytest.raises(opapack.UsageError, match=r"objects\[0\]: length_cm=-3 is not a size"):
        opapack.recognize([{"name": "box", "length_cm": -3}])
    with pytest.raises(opapack.UsageError, match=r"objects\[1\] is not a name"):
        opapack.recognize(["box", 12])

"""The reference data shipped with the tests is the published data in ../shared/reference."""

from __future__ import annotations

import pytest
from conftest import DATA, SHARED_REFERENCE

#: Files of tests/data that copy ../shared/reference (the others carry their own source).
COPIES = ("meijaard2007_benchmark.json",)


@pytest.mark.parametrize("name", COPIES)
def test_copy_equals_shared_reference(name):
    shared = SHARED_REFERENCE / name
    if not shared.is_file():
        pytest.skip(f"{shared} not present outside a project checkout")
    assert (DATA / name).read_bytes() == shared.read_bytes()  # exact: a copy of the file
    assert b'"source"' in (DATA / name).read_bytes()


@pytest.mark.parametrize("name", sorted(p.name for p in DATA.glob("*.json")))
def test_reference_data_names_its_source(name):
    assert b'"source"' in (DATA / name).read_bytes()

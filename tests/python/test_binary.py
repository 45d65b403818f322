"""Checks of the shipped binary, binaries/linux64/ASST.so inside fmu/ASST.fmu (DESIGN.md pitfalls 1, 10),
which fmu/fmi3/ASST.fmu ships too: the 34 functions of FMI 2.0 and the 75 of FMI 3.0."""

import pathlib
import re
import subprocess

import pytest

STANDARD = pathlib.Path(__file__).resolve().parents[1] / "standard"


def functions(header: str) -> set[str]:
    """The functions a standard's header declares, as tests/standard/<header>.txt lists them."""
    lines = (STANDARD / f"{header}.txt").read_text().splitlines()
    return {line for line in lines if line and not line.startswith("#")}


FMI2_FUNCTIONS = functions("fmi2Functions")
FMI3_FUNCTIONS = functions("fmi3Functions")
assert len(FMI2_FUNCTIONS) == 34 and len(FMI3_FUNCTIONS) == 75
# What the one binary of each FMU exports: both standards' functions, nothing else.
EXPORTED = FMI2_FUNCTIONS | FMI3_FUNCTIONS

# glibc's own libraries and libgcc_s. Before glibc 2.34 the pthread and dl functions live in
# libpthread.so.0 and libdl.so.2, which every glibc system has: a binary for glibc 2.17 that uses
# threads or thread-locals needs them (they are empty stubs from 2.34 on).
ALLOWED_NEEDED = {
    "libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2",
    "libpthread.so.0", "libdl.so.2", "librt.so.1",
}  # fmt: skip
MAX_GLIBC = (2, 17)


@pytest.fixture(scope="module")
def so(model) -> pathlib.Path:
    path = pathlib.Path(model.unzipdir) / "binaries" / "linux64" / "ASST.so"
    assert path.is_file(), "binaries/linux64/ASST.so missing in the FMU"
    return path


def tool(*args) -> str:
    return subprocess.run(args, capture_output=True, text=True, check=True, timeout=60).stdout


def check_glibc_library(so, allowed_needed=ALLOWED_NEEDED):
    """The checks of a shipped ELF library in one: it defines exactly the 34 fmi2 and the 75 fmi3
    functions, needs no library outside `allowed_needed`, and no glibc symbol newer than MAX_GLIBC."""
    exported = {
        ln.split()[2].split("@")[0]
        for ln in tool("nm", "-D", "--defined-only", str(so)).splitlines()
        if len(ln.split()) >= 3 and ln.split()[1] == "T"
    }
    assert exported == EXPORTED, (sorted(EXPORTED - exported), sorted(exported - EXPORTED))
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", tool("readelf", "-d", str(so))))
    assert needed and needed <= allowed_needed, sorted(needed - allowed_needed)
    versions = {tuple(int(x) for x in m.groups() if x is not None)
                for m in re.finditer(r"GLIBC_(\d+)\.(\d+)(?:\.(\d+))?", tool("objdump", "-T", str(so)))}
    assert versions and all(v[:2] <= MAX_GLIBC for v in versions), sorted(versions)


def test_exactly_the_34_fmi2_and_75_fmi3_functions_are_exported(so):
    assert len(FMI2_FUNCTIONS) == 34
    exported = set()
    for line in tool("nm", "-D", "--defined-only", str(so)).splitlines():
        parts = line.split()
        if len(parts) >= 3:
            exported.add(parts[2].split("@")[0])
    assert exported == EXPORTED, (
        f"missing {sorted(EXPORTED - exported)}, extra {sorted(exported - EXPORTED)}"
    )
    functions = {
        ln.split()[2] for ln in tool("nm", "-D", "--defined-only", str(so)).splitlines() if ln.split()[1] == "T"
    }
    assert functions == EXPORTED


def test_only_glibc_and_libgcc_dynamic_dependencies(so):
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", tool("readelf", "-d", str(so))))
    assert needed, "readelf found no NEEDED entries: not a dynamic library?"
    assert needed <= ALLOWED_NEEDED, f"unexpected dependencies {sorted(needed - ALLOWED_NEEDED)}"
    assert "libc.so.6" in needed


def test_no_symbol_needs_a_glibc_newer_than_2_17(so):
    versions = set()
    for m in re.finditer(r"GLIBC_(\d+)\.(\d+)(?:\.(\d+))?", tool("objdump", "-T", str(so))):
        versions.add(tuple(int(x) for x in m.groups() if x is not None))
    assert versions, "objdump -T shows no versioned glibc symbol"
    too_new = sorted(v for v in versions if v[:2] > MAX_GLIBC)
    assert not too_new, f"symbols need GLIBC {too_new}"
    # Every symbol version the binary asks for, for the record.
    print("glibc versions needed:", sorted(versions)[-3:])


def test_binary_is_x86_64_elf_shared_object(so):
    header = tool("readelf", "-h", str(so))
    assert "DYN" in header and "X86-64" in header

"""The binaries of every platform in fmu/ASST.fmu, fmu/DrillString.fmu and fmu/BitRock.fmu beside
linux64 (built by scripts/build-fmu.sh --all-platforms): win64 and aarch64-linux run the same
experiment as linux64 through one C host (tests/host/run_host.c), under wine and qemu-aarch64, and
give the same outputs; darwin64, which nothing here can run, is checked from the file: the universal
binary's two slices, their exports, load commands, minimum macOS, install name and the arm64 code
signature. Skipped, with the reason, for an FMU that does not carry the platform's binary (the
default build ships linux64 alone)."""

import hashlib
import math
import os
import pathlib
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest
from conftest import unpacked
from test_binary import ALLOWED_NEEDED, EXPORTED, check_glibc_library, tool

ROOT = pathlib.Path(__file__).resolve().parents[2]
HOST_C = ROOT / "tests" / "host" / "run_host.c"
STAND_IN_C = ROOT / "tests" / "host" / "bcryptprimitives.c"
FMUS = ["ASST", "DrillString", "BitRock"]
# The outputs of a run on another platform equal those of linux64 to this fraction of each output's
# range over the run: the platforms' libm differ in the last bit of sin, cos and exp, and an event
# located a few ulps apart moves what follows it by as little.
RELATIVE_TO_RANGE = 1e-12

TWO_PI = 2 * math.pi
# One experiment per FMU: parameters, inputs u(t) = a + c t + b sin(w t + p) as (name, a, c, b, w, p),
# the order of the derivatives set with them (0: none), and the span (None: the model's DefaultExperiment).
EXPERIMENTS = {
    # Figure 7 of the paper: Table 2, Phi_t = pi t, W_b = 1e4 (8 + sin 2 pi t), T_b = 1e3 (8 + sin 2 pi t).
    "ASST": dict(
        reals={"omega_t_start": math.pi},
        ints={},
        inputs=[("Phi_t", 0, math.pi, 0, 0, 0), ("U_t", 0, 0, 0, 0, 0),
                ("W_b", 8e4, 0, 1e4, TWO_PI, 0), ("T_b", 8e3, 0, 1e3, TWO_PI, 0)],
        derivatives=2, span=(5.0, 1e-3)),
    # The 2-DOF string driven at a varying speed, loaded below by a varying torque and force.
    "DrillString": dict(
        reals={}, ints={},
        inputs=[("omega_td", 5, 0, 2, 0.5, 0), ("T_top0", 5e3, 0, 3e3, TWO_PI, 0),
                ("F_top0", 5e4, 0, 1e4, TWO_PI, 0)],
        derivatives=1, span=None),
    # The cutting and wear-flat law (law 1, with its rock surface), under a bit turning at
    # 2 + 1.5 sin(2 pi t) rad/s and advancing at 2 mm/s with an axial vibration.
    "BitRock": dict(
        reals={}, ints={"law": 1},
        inputs=[("Phi_bit", 1.5 / TWO_PI, 2, 1.5 / TWO_PI, TWO_PI, -math.pi / 2),
                ("omega_bit", 2, 0, 1.5, TWO_PI, 0),
                ("U_bit", 0, 2e-3, 4e-4, TWO_PI, 0), ("v_bit", 2e-3, 0, 8e-4 * math.pi, TWO_PI, math.pi / 2)],
        derivatives=0, span=None),
}  # fmt: skip

EXTENSION = {"linux64": "so", "win64": "dll", "darwin64": "dylib", "aarch64-linux": "so"}
# The DLLs a Windows 10 system has that the win64 binaries may import (Rust's std and mingw-w64's
# C runtime, msvcrt).
ALLOWED_DLLS = {
    "kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll",
    "api-ms-win-core-synch-l1-2-0.dll", "bcryptprimitives.dll",
}  # fmt: skip
LIB_SYSTEM = "/usr/lib/libSystem.B.dylib"
# Mach-O: the CPU types of the universal binary's slices and the minimum macOS of each.
CPU_X86_64, CPU_ARM64 = 0x01000007, 0x0100000C
MIN_MACOS = {CPU_X86_64: (10, 12), CPU_ARM64: (11, 0)}
AARCH64_SYSROOT = pathlib.Path("/usr/aarch64-linux-gnu")


@pytest.fixture(scope="module", params=FMUS)
def fmu(request, tmp_path_factory):
    """(modelIdentifier, unzipped directory, model description) of a packaged FMU."""
    from fmpy import read_model_description

    path, unzip = unpacked(request.param, tmp_path_factory)
    return request.param, unzip, read_model_description(str(path))


def binary(fmu, platform) -> pathlib.Path:
    """The FMU's library for the platform; the test skips without it, or fails under
    ASST_ALL_PLATFORMS=1 (scripts/platforms.sh test)."""
    name, unzip, _ = fmu
    path = unzip / "binaries" / platform / f"{name}.{EXTENSION[platform]}"
    if not path.is_file():
        why = f"{name}.fmu carries no binaries/{platform} (scripts/build-fmu.sh --all-platforms builds it)"
        if os.environ.get("ASST_ALL_PLATFORMS") == "1":
            pytest.fail(why)
        pytest.skip(why)
    return path


# Module-scoped, so that a test without its platform's binary skips before the linux64 run.
@pytest.fixture(scope="module")
def win64_dll(fmu):
    return binary(fmu, "win64")


@pytest.fixture(scope="module")
def aarch64_so(fmu):
    return binary(fmu, "aarch64-linux")


def need(*commands):
    for c in commands:
        if shutil.which(c) is None and not pathlib.Path(c).is_file():
            pytest.fail(f"{c} is not installed, though the FMU ships the binary: run scripts/setup-system.sh --cross")


# --- the runs ---------------------------------------------------------------------------------


def host_arguments(md, library) -> tuple[list[str], list[str]]:
    """The host's arguments for the FMU's experiment, and the names of the columns it prints."""
    name = md.coSimulation.modelIdentifier
    exp = EXPERIMENTS[name]
    by_name = {v.name: v for v in md.modelVariables}
    if exp["span"]:
        t_end, h = exp["span"]
    else:
        t_end, h = float(md.defaultExperiment.stopTime), float(md.defaultExperiment.stepSize)
    args = [str(library), md.guid, repr(t_end), repr(h)]
    if exp["derivatives"]:
        args += ["--derivatives", str(exp["derivatives"])]
    for n, value in exp["reals"].items():
        args += ["--real", f"{by_name[n].valueReference}={value!r}"]
    for n, value in exp["ints"].items():
        args += ["--int", f"{by_name[n].valueReference}={value}"]
    for n, *coefficients in exp["inputs"]:
        args += ["--input", f"{by_name[n].valueReference}=" + ",".join(repr(float(x)) for x in coefficients)]
    reals = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    ints = [v for v in md.modelVariables if v.causality == "output" and v.type == "Integer"]
    args += ["--get-real", ",".join(str(v.valueReference) for v in reals)]
    if ints:
        args += ["--get-int", ",".join(str(v.valueReference) for v in ints)]
    return args, ["time"] + [v.name for v in reals] + [v.name for v in ints]


def run(command: list[str], cwd=None, env=None) -> np.ndarray:
    r = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=cwd, env=env)
    assert r.returncode == 0, f"{command[0]} failed ({r.returncode}): {r.stderr[-2000:]}"
    rows = [[float(x) for x in line.split()] for line in r.stdout.splitlines()]
    assert rows, "the host printed nothing"
    return np.array(rows)


@pytest.fixture(scope="module")
def linux64_run(fmu, tmp_path_factory):
    """The experiment through binaries/linux64, natively: the reference of the other platforms."""
    _, unzip, md = fmu
    host = tmp_path_factory.mktemp("host-linux64") / "run_host"
    subprocess.run(["gcc", "-O1", "-Wall", "-Werror", "-o", str(host), str(HOST_C), "-ldl", "-lm"], check=True, timeout=120)
    args, columns = host_arguments(md, binary(fmu, "linux64"))
    return run([str(host)] + args), columns


def compare(platform, name, got, want, columns):
    """Asserts that a platform's run equals linux64's within RELATIVE_TO_RANGE of each column's
    range (exactly for a column that does not vary), and prints the largest difference."""
    assert got.shape == want.shape, f"{platform} printed {got.shape}, linux64 {want.shape}"
    assert np.array_equal(got[:, 0], want[:, 0]), "the communication points differ"
    worst, worst_column = 0.0, "every output equal"
    for j in range(1, want.shape[1]):
        scale = np.ptp(want[:, j])
        diff = np.max(np.abs(got[:, j] - want[:, j]))
        relative = diff / scale if scale > 0 else (0.0 if diff == 0 else math.inf)
        if relative > worst:
            worst, worst_column = relative, columns[j]
    print(f"{platform} {name}: {want.shape[0]} points x {want.shape[1] - 1} outputs, "
          f"max |difference| / range = {worst:.3g} ({worst_column})")  # fmt: skip
    assert worst <= RELATIVE_TO_RANGE, f"{platform} differs from linux64 in {worst_column}: {worst:.3g} of its range"


def test_win64_under_wine_equals_linux64(fmu, win64_dll, linux64_run, tmp_path):
    name, _, md = fmu
    dll = win64_dll
    wine = "/usr/lib/wine/wine64"
    need("x86_64-w64-mingw32-gcc", wine)
    # The host, the stand-in for the bcryptprimitives.dll wine lacks, and the FMU's DLL side by side.
    for source, out, extra in [(HOST_C, "run_host.exe", []), (STAND_IN_C, "bcryptprimitives.dll", ["-shared", "-ladvapi32"])]:
        cmd = ["x86_64-w64-mingw32-gcc", "-O1", "-Wall", "-Werror", "-o", str(tmp_path / out), str(source)]
        subprocess.run(cmd + extra, check=True, timeout=120)
    shutil.copy(dll, tmp_path / dll.name)
    args, columns = host_arguments(md, dll.name)
    env = dict(os.environ, WINEPREFIX=str(tmp_path / "wineprefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    got = run([wine, "run_host.exe"] + args, cwd=tmp_path, env=env)
    want, _ = linux64_run
    compare("win64", name, got, want, columns)


def test_aarch64_linux_under_qemu_equals_linux64(fmu, aarch64_so, linux64_run, tmp_path):
    name, _, md = fmu
    so = aarch64_so
    need("qemu-aarch64", str(AARCH64_SYSROOT / "lib" / "ld-linux-aarch64.so.1"))
    host = tmp_path / "run_host"
    # The host built for aarch64 and glibc 2.17 by the zig of the venv; qemu finds its loader and
    # glibc under the Debian cross sysroot.
    zig = [sys.executable, "-m", "ziglang", "cc", "-target", "aarch64-linux-gnu.2.17"]
    subprocess.run(zig + ["-O1", "-Wall", "-Werror", "-o", str(host), str(HOST_C), "-ldl", "-lm"], check=True, timeout=600)
    args, columns = host_arguments(md, so)
    got = run(["qemu-aarch64", "-L", str(AARCH64_SYSROOT), str(host)] + args)
    want, _ = linux64_run
    compare("aarch64-linux", name, got, want, columns)


# --- what the files say -------------------------------------------------------------------------


def test_win64_dll_exports_the_fmi2_and_fmi3_functions_and_imports_only_system_dlls(win64_dll):
    import lief

    pe = lief.PE.parse(str(win64_dll))
    assert pe.header.machine == lief.PE.Header.MACHINE_TYPES.AMD64
    assert pe.header.has_characteristic(lief.PE.Header.CHARACTERISTICS.DLL)
    exported = {e.name for e in pe.get_export().entries}
    assert exported == EXPORTED, (sorted(EXPORTED - exported), sorted(exported - EXPORTED))
    imported = {i.name.lower() for i in pe.imports}
    assert imported and imported <= ALLOWED_DLLS, sorted(imported - ALLOWED_DLLS)


def test_aarch64_linux_exports_the_fmi2_and_fmi3_functions_and_needs_only_glibc_2_17(aarch64_so):
    so = aarch64_so
    assert "AArch64" in tool("readelf", "-h", str(so))
    check_glibc_library(so, (ALLOWED_NEEDED - {"ld-linux-x86-64.so.2"}) | {"ld-linux-aarch64.so.1"})


def fat_slices(data: bytes) -> dict[int, bytes]:
    """The slices of a universal Mach-O by CPU type, read from its fat header (big-endian)."""
    magic, n = struct.unpack_from(">II", data, 0)
    assert magic == 0xCAFEBABE, "not a universal binary"
    slices = {}
    for i in range(n):
        cpu, _, offset, size, _ = struct.unpack_from(">iiIII", data, 8 + 20 * i)
        slices[cpu] = data[offset : offset + size]
    return slices


def code_signature_problem(image: bytes, offset: int) -> str | None:
    """Checks the embedded signature of a Mach-O image (the format of Apple's cs_blobs.h): a
    SuperBlob whose CodeDirectory is ad hoc, SHA-256, covers the image up to the signature, and
    holds the hash of each of its pages. None if it is valid, else what is wrong."""
    magic, _, count = struct.unpack_from(">III", image, offset)
    if magic != 0xFADE0CC0:
        return f"no embedded signature SuperBlob (magic {magic:#x})"
    slots = dict(struct.unpack_from(">II", image, offset + 12 + 8 * i) for i in range(count))
    if 0 not in slots:
        return "no CodeDirectory"
    cd = offset + slots[0]
    magic, _, _, flags, hash_offset, _, _, n_code, code_limit, hash_size, hash_type, _, page_log2 = (
        struct.unpack_from(">9I4B", image, cd))
    if magic != 0xFADE0C02:
        return f"CodeDirectory magic {magic:#x}"
    if not flags & 0x2:
        return "not an ad-hoc signature"
    if (hash_type, hash_size) != (2, 32):
        return f"hash type {hash_type}, not SHA-256"
    if code_limit != offset:
        return f"the signature covers {code_limit} bytes, not the {offset} before it"
    page = 1 << page_log2
    if n_code != -(-code_limit // page):
        return f"{n_code} page hashes for {code_limit} bytes"
    for i in range(n_code):
        want = image[cd + hash_offset + 32 * i : cd + hash_offset + 32 * (i + 1)]
        if hashlib.sha256(image[i * page : min((i + 1) * page, code_limit)]).digest() != want:
            return f"page {i} does not match its hash"
    return None


@pytest.fixture(scope="module")
def darwin(fmu):
    """(modelIdentifier, the universal binary's bytes, its slices by CPU type, LIEF's parse)."""
    import lief

    path = binary(fmu, "darwin64")
    data = path.read_bytes()
    fat = lief.MachO.parse(str(path))
    return fmu[0], data, fat_slices(data), fat


def test_darwin64_is_one_universal_binary_for_x86_64_and_arm64(darwin):
    _, _, slices, fat = darwin
    assert sorted(slices) == sorted(MIN_MACOS)
    assert sorted(int(b.header.cpu_type.value) for b in fat) == sorted(MIN_MACOS)


def test_darwin64_slices_export_the_fmi2_and_fmi3_functions_and_load_only_libsystem(darwin):
    import lief

    name, _, _, fat = darwin
    for b in fat:
        arch = b.header.cpu_type
        assert b.header.file_type == lief.MachO.Header.FILE_TYPE.DYLIB, arch
        # What dyld can find in the image: its export trie.
        exported = {e.symbol.name for e in b.dyld_exports_trie.exports} if b.has_dyld_exports_trie else {
            e.symbol.name for e in b.dyld_info.exports}
        assert exported == {"_" + f for f in EXPORTED}, (arch, sorted(exported ^ {"_" + f for f in EXPORTED}))
        loads = {lib.name for lib in b.libraries if lib.command != lief.MachO.LoadCommand.TYPE.ID_DYLIB}
        assert loads == {LIB_SYSTEM}, (arch, loads)
        assert not b.has_rpath, f"{arch}: an LC_RPATH"
        ids = [lib.name for lib in b.libraries if lib.command == lief.MachO.LoadCommand.TYPE.ID_DYLIB]
        assert ids == [f"@rpath/{name}.dylib"], (arch, ids)


def test_darwin64_minimum_macos_is_10_12_for_x86_64_and_11_for_arm64(darwin):
    _, _, _, fat = darwin
    for b in fat:
        cpu = int(b.header.cpu_type.value)
        if b.has_build_version:
            minos = tuple(b.build_version.minos[:2])
        else:
            assert b.has_version_min, f"{cpu:#x}: neither LC_BUILD_VERSION nor LC_VERSION_MIN_MACOSX"
            minos = tuple(b.version_min.version[:2])
        assert minos == MIN_MACOS[cpu], (hex(cpu), minos)


def test_darwin64_arm64_slice_carries_a_valid_ad_hoc_signature(darwin):
    _, _, slices, fat = darwin
    for b in fat:
        cpu = int(b.header.cpu_type.value)
        if not b.has_code_signature:
            assert cpu != CPU_ARM64, "the arm64 slice is not signed: macOS would refuse to load it"
            continue
        sig = b.code_signature
        problem = code_signature_problem(slices[cpu], sig.data_offset)
        assert problem is None, f"{cpu:#x}: {problem}"
        # The check can fail: one changed byte of the code breaks the hash of its page.
        broken = bytearray(slices[cpu])
        broken[0x4000] ^= 1
        assert "does not match" in (code_signature_problem(bytes(broken), sig.data_offset) or "")

#!/usr/bin/env bash
# Cross-builds the release cdylibs of the three FMUs (ASST, DrillString, BitRock) for the platforms
# named on the command line, and puts each where scripts/build-fmu.sh --all-platforms packages it:
# target/cross/fmu/<platform>/<modelIdentifier>.<ext>.
#
#   scripts/cross-build.sh win64 darwin64 aarch64-linux
#
# win64          x86_64-pc-windows-gnu, linked by mingw-w64's gcc; needs Windows 10 (Rust's std).
# darwin64       one universal dylib: x86_64-apple-darwin (macOS 10.12) and aarch64-apple-darwin
#                (macOS 11), each linked by LLVM's ld64.lld against the libSystem stubs of the zig
#                of .venv, merged by llvm-lipo; install name @rpath/<modelIdentifier>.dylib; lld
#                signs the arm64 slice ad hoc (macOS runs no unsigned arm64 code).
# aarch64-linux  aarch64-unknown-linux-gnu for glibc 2.17, linked by cargo-zigbuild.
#
# The targets' standard libraries are not installed by rustup here: Debian's Rust (rustc-web,
# cargo-web, rust-web-src: scripts/setup-system.sh --cross) builds std from its source for each
# target (-Zbuild-std, with RUSTC_BOOTSTRAP=1 on its stable compiler). Debian installs its rustc
# and cargo in /usr/bin, behind rustup's on PATH, so they are called by their full paths. Nothing
# is fetched but std's own dependencies, from crates.io. The build directory is target/cross.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
rustc=/usr/bin/rustc
cargo=/usr/bin/cargo
src=$("$rustc" --print sysroot 2>/dev/null)/lib/rustlib/src/rust/library
if [[ ! -x $cargo || ! -f $src/Cargo.lock ]]; then
    echo "Debian's Rust with the std source is missing: run scripts/setup-system.sh --cross" >&2
    exit 1
fi
scripts/setup-venv.sh
export RUSTC=$rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=$root/target/cross
build_std=(-Zbuild-std=std,panic_abort)
out=target/cross/fmu
# package, file stem of its cdylib, modelIdentifier
fmus=("asst asst ASST" "drillstring drillstring DrillString" "bitrock bitrock BitRock")
packages=(-p asst -p drillstring -p bitrock)

# Copies the three cdylibs of a target, target/cross/TARGET/release/PREFIX<stem>.EXT, to
# $out/PLATFORM/<modelIdentifier>.EXT.
collect() {
    local platform=$1 target=$2 prefix=$3 ext=$4 f stem id
    mkdir -p "$out/$platform"
    for f in "${fmus[@]}"; do
        read -r _ stem id <<<"$f"
        cp "target/cross/$target/release/$prefix$stem.$ext" "$out/$platform/$id.$ext"
    done
}

win64() {
    # No link time in the PE header, so that the same sources give the same DLL.
    CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUSTFLAGS="-C link-arg=-Wl,--no-insert-timestamp" \
        CARGO_PROFILE_RELEASE_STRIP=symbols \
        "$cargo" build --release --locked --target x86_64-pc-windows-gnu "${packages[@]}" --lib "${build_std[@]}"
    collect win64 x86_64-pc-windows-gnu "" dll
}

aarch64_linux() {
    PATH="$root/.venv/bin:$PATH" CARGO=$cargo \
        cargo-zigbuild build --release --locked --target aarch64-unknown-linux-gnu.2.17 "${packages[@]}" --lib \
        "${build_std[@]}"
    collect aarch64-linux aarch64-unknown-linux-gnu lib so
}

# A minimal macOS SDK for ld64.lld: the libSystem stubs that zig ships, with the architecture names
# LLVM 14's TAPI reader knows (zig lists arm64 under arm64e and adds arm64e.x1, which LLVM 14
# rejects); libc and libm are libSystem, as in Apple's SDK.
darwin_sdk() {
    local sdk=target/cross/macos-sdk zig_lib
    zig_lib=$(.venv/bin/python -c 'import os, ziglang; print(os.path.dirname(ziglang.__file__))')/lib/libc/darwin
    mkdir -p "$sdk/usr/lib"
    sed -E 's/,? *arm64e\.x1-(macos|maccatalyst)//g; s/arm64e-(macos|maccatalyst)/arm64-\1/g' \
        "$zig_lib/libSystem.tbd" >"$sdk/usr/lib/libSystem.tbd"
    ln -sf libSystem.tbd "$sdk/usr/lib/libc.tbd"
    ln -sf libSystem.tbd "$sdk/usr/lib/libm.tbd"
    # The libc crate links libiconv on Apple targets (`#[link(name = "iconv")]` on its deprecated
    # iconv functions), which no code of ours calls: a stub of Apple's libiconv.2.dylib lets the
    # linker resolve the name, and -dead_strip_dylibs (below) drops the unused load command.
    cat >"$sdk/usr/lib/libiconv.tbd" <<'TBD'
--- !tapi-tbd
tbd-version:     4
targets:         [ x86_64-macos, arm64-macos ]
install-name:    '/usr/lib/libiconv.2.dylib'
current-version: 7
compatibility-version: 7
exports:
  - targets:         [ x86_64-macos, arm64-macos ]
    symbols:         [ _iconv, _iconv_close, _iconv_open ]
...
TBD
    cp "$zig_lib/SDKSettings.json" "$sdk/"
    # rustc strips a Mach-O with rust-objcopy, which is llvm-objcopy.
    mkdir -p target/cross/tools
    ln -sf "$(command -v llvm-objcopy-14)" target/cross/tools/rust-objcopy
    echo "$root/$sdk"
}

darwin64() {
    local sdk target
    sdk=$(darwin_sdk)
    mkdir -p "$out/darwin64"
    for f in "${fmus[@]}"; do
        read -r package stem id <<<"$f"
        local slices=()
        for target in x86_64-apple-darwin:10.12 aarch64-apple-darwin:11.0; do
            # One package per cargo call: the install name is the package's own (the linker
            # arguments after -- reach the cdylib alone, so std is built once per target).
            PATH="$root/target/cross/tools:$PATH" SDKROOT=$sdk MACOSX_DEPLOYMENT_TARGET=${target#*:} \
                "$cargo" rustc --release --locked --target "${target%:*}" -p "$package" --lib --crate-type cdylib \
                "${build_std[@]}" -- -C linker=ld64.lld-14 -C linker-flavor=darwin-lld \
                -C link-arg=-install_name -C link-arg="@rpath/$id.dylib" -C link-arg=-dead_strip_dylibs
            slices+=("target/cross/${target%:*}/release/lib$stem.dylib")
        done
        llvm-lipo-14 -create -output "$out/darwin64/$id.dylib" "${slices[@]}"
    done
}

for platform in "$@"; do
    start=$SECONDS
    case $platform in
        win64) win64 ;;
        darwin64) darwin64 ;;
        aarch64-linux) aarch64_linux ;;
        *)
            echo "unknown platform $platform (win64, darwin64, aarch64-linux)" >&2
            exit 1
            ;;
    esac
    echo "cross-build: $platform in $((SECONDS - start)) s"
done

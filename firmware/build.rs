//! Puts the memory layout of the target's QEMU machine on the linker path as `memory.x`, and
//! names the core for the result line.
use std::{env, fs, path::PathBuf};

fn main() {
    let target = env::var("TARGET").expect("cargo sets TARGET");
    let (layout, core) = if target.starts_with("thumbv7em") {
        ("memory/mps2_an386.x", "cortex-m4f")
    } else if target.starts_with("thumbv6m") {
        ("memory/nrf51822.x", "cortex-m0")
    } else if target.starts_with("riscv32") {
        ("memory/riscv_virt.x", "rv32imc")
    } else {
        panic!("mothnav-firmware: no memory layout for target {target}");
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::copy(layout, out.join("memory.x")).expect("copy memory layout");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-env=MOTHNAV_CORE={core}");
    println!("cargo:rustc-check-cfg=cfg(mothnav_m0)");
    if core == "cortex-m0" {
        println!("cargo:rustc-cfg=mothnav_m0");
    }
    println!("cargo:rerun-if-changed={layout}");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=../tests/golden");
}

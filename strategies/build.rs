//! With the `ipopt` feature: link IPOPT's shared library (Debian's
//! `coinor-libipopt-dev`), found through pkg-config. Without it: nothing, so the
//! default build needs no IPOPT.

use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    if std::env::var_os("CARGO_FEATURE_IPOPT").is_none() {
        return;
    }
    let out = Command::new("pkg-config")
        .args(["--variable=libdir", "ipopt"])
        .output();
    match out {
        Ok(o) if o.status.success() => {
            let dir = String::from_utf8_lossy(&o.stdout).trim().to_string();
            if !dir.is_empty() {
                println!("cargo:rustc-link-search=native={dir}");
            }
        }
        _ => panic!(
            "feature `ipopt`: pkg-config cannot find `ipopt`; install it with \
             `apt-get install -y coinor-libipopt-dev pkg-config` (or build without the feature)"
        ),
    }
    println!("cargo:rustc-link-lib=dylib=ipopt");
}

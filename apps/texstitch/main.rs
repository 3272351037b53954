//! `texstitch`: multi-view texture stitching with uniform overlapping patches and a screened
//! Poisson blend (paper §6.1). A thin binary: argument parsing, progress, file I/O; every
//! computation is a call into `meshpatch::texture` (see `docs/stitching.md`).
//!
//! - `texstitch MESH CAMERAS -o OUTDIR`: stitch the views onto the mesh.
//! - `texstitch` (no arguments): the built-in synthetic scene, error per method.
//! - `texstitch render-views MESH --texture IMG -o DIR`: perturbed views of a textured mesh
//!   with a `cameras.json` that `texstitch` reads back.
//! - `texstitch evaluate MESH CAMERAS --held-out a,b`: leave-one-view-out PSNR per method.

mod args;
#[path = "../common/mod.rs"]
mod common;
mod evaluate;
mod render;
mod stitch;

use args::{Cli, Command};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match common::console::parse_args::<Cli>("texstitch") {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    let result = match cli.command {
        Some(Command::RenderViews(a)) => render::render_views(a),
        Some(Command::Evaluate(a)) => evaluate::evaluate(a),
        None => match (&cli.stitch.mesh, &cli.stitch.cameras) {
            (None, None) if cli.stitch.output.is_some() => Err(anyhow::anyhow!(
                "-o needs MESH and CAMERAS: the built-in scene prints its scores and writes \
                 nothing (`texstitch render-views` makes views to stitch)"
            )),
            (None, None) => stitch::builtin(&cli.stitch.common),
            (Some(_), Some(_)) => stitch::stitch_files(cli.stitch),
            _ => Err(anyhow::anyhow!(
                "give both MESH and CAMERAS, or neither for the built-in scene"
            )),
        },
    };
    common::console::exit_code("texstitch", result)
}

//! `texstitch`: multi-view texture stitching with uniform overlapping patches and a screened
//! Poisson blend (paper §6.1). A thin binary: argument parsing, progress, file I/O; every
//! computation is a call into `meshpatch::texture` (see `docs/stitching.md`).
//!
//! - `texstitch MESH CAMERAS -o OUTDIR`: stitch the views onto the mesh.
//! - `texstitch` (no arguments): the built-in synthetic scene, error per method.
//! - `texstitch render-views MESH --texture IMG -o DIR`: perturbed views of a textured mesh
//!   with a `cameras.json` that `texstitch` reads back.
//! - `texstitch evaluate MESH CAMERAS --held-out a,b`: leave-one-view-out PSNR per method.

#[path = "../common/mod.rs"]
mod common;
mod outputs;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use meshpatch::mesh::io::read_mesh;
use meshpatch::texture::cameras::{check_in_front, encode_json};
use meshpatch::texture::metrics::{mean_color_error, seam_energy};
use meshpatch::texture::synthetic::{builtin_scene, synthetic_scene, SurfaceTexture};
use meshpatch::texture::{
    prepare, read_views, GradientRule, Method, PipelineOptions, Prepared, SampleOptions,
    StitchOptions, ViewImage, ViewSpec,
};
use meshpatch::timings::Timings;
use rayon::prelude::*;
use std::path::PathBuf;
use std::process::ExitCode;

/// Multi-view texture stitching with uniform overlapping patches (paper §6.1).
#[derive(Parser)]
#[command(name = "texstitch", version, about = "Stitch one seamless texture on a mesh from calibrated views, by uniform overlapping patches and a screened Poisson blend", long_about = None, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    stitch: StitchArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Render perturbed views of a textured mesh (UVs + image) and write a cameras.json.
    RenderViews(RenderArgs),
    /// Leave-one-view-out evaluation: PSNR per method on held-out views.
    Evaluate(EvaluateArgs),
}

/// Options shared by stitching and evaluation.
#[derive(Args, Clone)]
struct Common {
    /// Number of patches M.
    #[arg(short = 'M', long = "patches", default_value_t = 100)]
    patches: usize,
    /// Patch overlap σ.
    #[arg(long, default_value_t = 0.5)]
    overlap: f64,
    /// Screening weight λ (relative to the mesh area).
    #[arg(long, default_value_t = 1e-6)]
    lambda: f64,
    /// Face gradients of patch-poisson: mean (of the patch textures) or least-angle (paper).
    #[arg(long, default_value = "mean", value_parser = parse_rule)]
    gradients: GradientRule,
    /// CG relative-residual tolerance.
    #[arg(long, default_value_t = 1e-3)]
    tolerance: f64,
    /// CG iteration cap per channel.
    #[arg(long, default_value_t = 2000)]
    max_iterations: usize,
    /// Colour key of a dark backdrop: pixels with every channel ≤ this (0..1) are ignored.
    #[arg(long)]
    color_key: Option<f32>,
    /// Ignore samples within this fraction of the image size of a silhouette, depth jump or
    /// ignored pixel.
    #[arg(long, default_value_t = 0.0)]
    edge_margin: f64,
    /// Fit and apply per-view exposure gains before selection (off by default).
    #[arg(long)]
    exposure: bool,
    /// Views to leave out, by name, comma-separated.
    #[arg(long, value_delimiter = ',')]
    exclude: Vec<String>,
    /// Print time per stage (JSON on stderr).
    #[arg(long)]
    timings: bool,
}

#[derive(Args)]
struct StitchArgs {
    /// Input mesh (OBJ, OFF, PLY, STL). Without arguments: the built-in synthetic scene.
    mesh: Option<PathBuf>,
    /// Cameras: a Middlebury *_par.txt, a folder of images with .cam files, or a JSON list.
    cameras: Option<PathBuf>,
    /// Output folder.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Stitching method.
    #[arg(long, default_value = "patch-poisson", value_parser = parse_method)]
    method: Method,
    /// Texture atlas format when the mesh has UVs: png (8-bit) or exr (32-bit float).
    #[arg(long, default_value = "png", value_parser = ["png", "exr"])]
    atlas_format: String,
    /// Render the result into this view's camera as OUTDIR/render_NAME.png (repeatable).
    #[arg(long)]
    render_view: Vec<String>,
    #[command(flatten)]
    common: Common,
}

#[derive(Args)]
struct RenderArgs {
    /// Textured mesh with UVs (e.g. OBJ).
    mesh: PathBuf,
    /// Texture image.
    #[arg(long)]
    texture: PathBuf,
    /// Output folder.
    #[arg(short, long)]
    output: PathBuf,
    /// Number of views.
    #[arg(long, default_value_t = 8)]
    views: usize,
    /// Image width and height in pixels.
    #[arg(long, default_value_t = 512)]
    size: u32,
    /// Random seed of the perturbations.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

#[derive(Args)]
struct EvaluateArgs {
    /// Input mesh.
    mesh: PathBuf,
    /// Cameras (as for stitching).
    cameras: PathBuf,
    /// Held-out view names, comma-separated.
    #[arg(long, value_delimiter = ',', required = true)]
    held_out: Vec<String>,
    #[command(flatten)]
    common: Common,
}

fn parse_rule(s: &str) -> Result<GradientRule, String> {
    GradientRule::from_name(s)
        .ok_or_else(|| format!("unknown gradient rule '{s}', expected mean or least-angle"))
}

fn parse_method(s: &str) -> Result<Method, String> {
    Method::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
        format!("unknown method '{s}', expected one of {}", names.join(", "))
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::RenderViews(a)) => render_views(a),
        Some(Command::Evaluate(a)) => evaluate(a),
        None => match (&cli.stitch.mesh, &cli.stitch.cameras) {
            (None, None) => builtin(&cli.stitch.common),
            (Some(_), Some(_)) => stitch_files(cli.stitch),
            _ => Err(anyhow::anyhow!(
                "give both MESH and CAMERAS, or neither for the built-in scene"
            )),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("texstitch: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn options(c: &Common) -> (PipelineOptions, StitchOptions) {
    let pipeline = PipelineOptions {
        n_patches: c.patches,
        overlap: c.overlap,
        exposure: c.exposure,
        sample: SampleOptions {
            color_key: c.color_key,
            edge_margin: c.edge_margin,
            ..SampleOptions::default()
        },
        ..PipelineOptions::default()
    };
    let mut stitch = StitchOptions {
        lambda: c.lambda,
        gradients: c.gradients,
        ..StitchOptions::default()
    };
    stitch.cg.tolerance = c.tolerance;
    stitch.cg.max_iterations = c.max_iterations;
    (pipeline, stitch)
}

/// Reads the views and their images, leaving out `exclude`; returns all views (for
/// `--render-view`) and the indices of those kept.
fn load_views(
    path: &std::path::Path,
    exclude: &[String],
    timings: &mut Timings,
) -> Result<(Vec<ViewSpec>, Vec<ViewImage>, Vec<usize>)> {
    let views = timings.time("cameras", || read_views(path))?;
    for name in exclude {
        if !views.iter().any(|v| &v.name == name) {
            bail!("--exclude: no view named '{name}' in {}", path.display());
        }
    }
    let images = timings.time("images", || {
        views
            .par_iter()
            .map(ViewImage::load)
            .collect::<Result<Vec<_>, _>>()
    })?;
    let kept = (0..views.len())
        .filter(|&k| !exclude.contains(&views[k].name))
        .collect();
    Ok((views, images, kept))
}

fn run_prepare(
    mesh: &meshpatch::TriMesh,
    views: &[ViewSpec],
    images: &[ViewImage],
    kept: &[usize],
    opts: &PipelineOptions,
) -> Result<Prepared> {
    let cams: Vec<_> = kept.iter().map(|&k| views[k].camera).collect();
    let imgs: Vec<_> = kept.iter().map(|&k| images[k].clone()).collect();
    let bar = common::segment_progress_bar(0);
    let prepared = prepare(mesh, &cams, &imgs, opts, &|p| {
        common::show_segment_progress(&bar, p)
    });
    bar.finish_and_clear();
    Ok(prepared?)
}

fn stitch_files(args: StitchArgs) -> Result<()> {
    let (Some(mesh_path), Some(cam_path)) = (&args.mesh, &args.cameras) else {
        bail!("give both MESH and CAMERAS");
    };
    let out_dir = args
        .output
        .clone()
        .context("-o OUTDIR is required when stitching files")?;
    let mut timings = Timings::new();
    let loaded = timings.time("load", || read_mesh(mesh_path))?;
    common::print_warnings(&mesh_path.display().to_string(), &loaded);
    let mesh = &loaded.mesh;
    let (views, images, kept) = load_views(cam_path, &args.common.exclude, &mut timings)?;
    if kept.is_empty() {
        bail!("every view is excluded");
    }
    let (lo, hi) = mesh.bounding_box();
    check_in_front(&views, lo, hi)?;
    for name in &args.render_view {
        if !views.iter().any(|v| &v.name == name) {
            bail!("--render-view: no view named '{name}'");
        }
    }
    let (popts, sopts) = options(&args.common);
    let prepared = run_prepare(mesh, &views, &images, &kept, &popts)?;
    for (stage, s) in prepared.timings.stages() {
        timings.add(stage, *s);
    }
    let result = timings.time("stitch", || prepared.stitch(mesh, args.method, &sopts));
    if let Some(solves) = &result.solves {
        for (ch, r) in ["R", "G", "B"].iter().zip(solves) {
            eprintln!(
                "texstitch: CG {ch}: {} iterations, relative residual {:.2e}{}",
                r.iterations,
                r.relative_residual,
                if r.converged { "" } else { " (not converged)" }
            );
        }
    }
    let files = timings.time("outputs", || {
        outputs::collect(&outputs::Context {
            loaded: &loaded,
            views: &views,
            images: &images,
            kept: &kept,
            prepared: &prepared,
            result: &result,
            render_views: &args.render_view,
            atlas_exr: args.atlas_format == "exr",
        })
    })?;
    let (files, psnrs) = files;
    for (name, p) in &psnrs {
        eprintln!(
            "texstitch: render into {name}: PSNR {p:.2} dB inside the silhouette (and valid pixels)"
        );
    }
    let total: f64 = timings.stages().iter().map(|(_, s)| s).sum();
    timings.add("total", total);
    let report = outputs::report_json(
        &views,
        &kept,
        &prepared,
        &result,
        args.method,
        &timings,
        &psnrs,
    );
    std::fs::create_dir_all(&out_dir)
        .with_context(|| format!("cannot create {}", out_dir.display()))?;
    for (name, bytes) in files
        .iter()
        .chain(std::iter::once(&("report.json".to_string(), report)))
    {
        common::write_output(&out_dir.join(name), bytes)?;
    }
    print_stages(&timings);
    common::report_timings(args.common.timings, &timings);
    Ok(())
}

fn print_stages(t: &Timings) {
    let parts: Vec<String> = t
        .stages()
        .iter()
        .map(|(s, v)| format!("{s} {v:.3} s"))
        .collect();
    eprintln!("texstitch: {}", parts.join(", "));
}

fn builtin(c: &Common) -> Result<()> {
    eprintln!(
        "texstitch: no input given, running the built-in synthetic scene (creature, 8 views)"
    );
    let mut timings = Timings::new();
    let scene = timings.time("render", builtin_scene)?;
    let (popts, sopts) = options(c);
    let bar = common::segment_progress_bar(0);
    let prepared = prepare(&scene.mesh, &scene.cameras, &scene.images, &popts, &|p| {
        common::show_segment_progress(&bar, p)
    });
    bar.finish_and_clear();
    let prepared = prepared?;
    for (stage, s) in prepared.timings.stages() {
        timings.add(stage, *s);
    }
    let labels = &prepared.segmentation.sampling.labels;
    println!(
        "{:<16} {:>18} {:>12} {:>10}",
        "method", "mean colour error", "seam energy", "CG iters"
    );
    for method in Method::ALL {
        let r = timings.time(method.name(), || {
            prepared.stitch(&scene.mesh, method, &sopts)
        });
        let iters = r.solves.map_or("-".to_string(), |s| {
            s.iter()
                .map(|x| x.iterations)
                .max()
                .unwrap_or(0)
                .to_string()
        });
        println!(
            "{:<16} {:>18.4} {:>12.4} {:>10}",
            method.name(),
            mean_color_error(&r.colors, &scene.truth),
            seam_energy(&scene.mesh, labels, &r.colors, &scene.truth),
            iters
        );
    }
    print_stages(&timings);
    common::report_timings(c.timings, &timings);
    Ok(())
}

fn render_views(a: RenderArgs) -> Result<()> {
    let loaded = read_mesh(&a.mesh)?;
    let corner_uvs = match (&loaded.attributes.corner_uvs, &loaded.attributes.vertex_uvs) {
        (Some(c), _) => c.clone(),
        (None, Some(v)) => loaded
            .mesh
            .triangles()
            .iter()
            .flatten()
            .map(|&i| v[i as usize])
            .collect(),
        _ => bail!("{}: the mesh has no texture coordinates", a.mesh.display()),
    };
    let image =
        image::open(&a.texture).with_context(|| format!("cannot read {}", a.texture.display()))?;
    let texture = SurfaceTexture::Image {
        image: ViewImage::from_rgb8(&image.to_rgb8()),
        corner_uvs,
    };
    let scene = synthetic_scene(loaded.mesh, &texture, a.views, a.size, a.size, a.seed)?;
    let mut files = Vec::new();
    let mut specs = Vec::new();
    for (k, (cam, img)) in scene.cameras.iter().zip(&scene.images).enumerate() {
        let name = format!("view{k:02}.png");
        files.push((name.clone(), outputs::png_bytes(&img.to_rgb8())?));
        specs.push(ViewSpec {
            name: name.clone(),
            image_path: a.output.join(&name),
            camera: *cam,
        });
    }
    files.push((
        "cameras.json".into(),
        encode_json(&specs, &a.output).into_bytes(),
    ));
    std::fs::create_dir_all(&a.output)
        .with_context(|| format!("cannot create {}", a.output.display()))?;
    for (name, bytes) in &files {
        common::write_output(&a.output.join(name), bytes)?;
    }
    eprintln!(
        "texstitch: wrote {} views and cameras.json to {}",
        scene.images.len(),
        a.output.display()
    );
    Ok(())
}

fn evaluate(a: EvaluateArgs) -> Result<()> {
    let mut timings = Timings::new();
    let loaded = timings.time("load", || read_mesh(&a.mesh))?;
    let mesh = &loaded.mesh;
    let (views, images, kept) = load_views(&a.cameras, &a.common.exclude, &mut timings)?;
    let (lo, hi) = mesh.bounding_box();
    check_in_front(&views, lo, hi)?;
    let mut held = Vec::new();
    for name in &a.held_out {
        match kept.iter().position(|&k| &views[k].name == name) {
            Some(i) => held.push(i),
            None => bail!("--held-out: no (kept) view named '{name}'"),
        }
    }
    let (popts, sopts) = options(&a.common);
    let prepared = run_prepare(mesh, &views, &images, &kept, &popts)?;
    let cams: Vec<_> = kept.iter().map(|&k| views[k].camera).collect();
    let imgs: Vec<_> = kept.iter().map(|&k| images[k].clone()).collect();
    let scores = timings.time("evaluate", || {
        prepared.leave_one_out(mesh, &cams, &imgs, &held, &Method::ALL, &sopts)
    });
    print!("{:<16}", "view");
    for m in Method::ALL {
        print!(" {:>14}", m.name());
    }
    println!();
    let mut mean = [0.0; 5];
    for &h in &held {
        print!("{:<16}", views[kept[h]].name);
        for (j, m) in Method::ALL.iter().enumerate() {
            let p = scores
                .iter()
                .find(|s| s.view == h && s.method == *m)
                .map_or(f64::NAN, |s| s.psnr);
            mean[j] += p / held.len() as f64;
            print!(" {p:>14.2}");
        }
        println!();
    }
    print!("{:<16}", "mean");
    for m in mean {
        print!(" {m:>14.2}");
    }
    println!();
    common::report_timings(a.common.timings, &timings);
    Ok(())
}

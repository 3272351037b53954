//! `texsynth`: symmetric texture synthesis from a patch database with Poisson blending (paper
//! §6.2). A thin binary: argument parsing, progress, file I/O; the computation is
//! `meshpatch::synthesis`.
//!
//! `texsynth make-database [--mesh MESH]... [-n 12] [--seed S] -o DBDIR` writes N procedural
//! subjects; `texsynth DBDIR [--target MESH | --random --seed S] ... -o OUTDIR` synthesizes;
//! without arguments it does both on the built-in creature, in memory. Outputs: the
//! synthesized, target and identity-map PLYs (with the database's UVs when it has them),
//! `synthesized_atlas.png` or one `synthesized_atlas.<UDIM>.png` per UV tile when it has UVs,
//! `preview.png`, `symmetry.txt`, `patch_labels.txt`, `subject_labels.txt`, `report.json`.

#[path = "../common/mod.rs"]
mod common;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};
use meshpatch::mesh::io::{encode_ply, parse_mesh};
use meshpatch::mesh::{Attributes, NONE};
use meshpatch::poisson::{CgOptions, ScreenedPoisson};
use meshpatch::render::{render_shaded, Camera, ShadeOptions};
use meshpatch::symmetry::{
    derive_auto, derive_from_plane, read_symmetry_for, Axis, DeriveOptions, Plane, SymmetryMap,
};
use meshpatch::synthesis::atlas::atlas_tiles;
use meshpatch::synthesis::database::{
    check_connectivity, corner_uvs, database_files_with_uvs, mean_shape,
};
use meshpatch::synthesis::metrics::low_pass_texture;
use meshpatch::synthesis::{
    evaluate, load_database, procedural_textures, synthesize, CompatibilityOptions, Database,
    PcaModel, ProceduralOptions, SynthOptions, Synthesis, Texture,
};
use meshpatch::timings::Timings;
use meshpatch::TriMesh;
use rayon::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Symmetric texture synthesis from a patch database with Poisson blending (paper §6.2).
#[derive(Parser)]
#[command(name = "texsynth", version, about = "Synthesize a detailed symmetric texture from a patch database with Poisson blending", long_about = None)]
#[command(args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    synth: SynthArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Generate a database of procedural subject textures on a mesh.
    MakeDatabase(MakeArgs),
}

/// Arguments of `texsynth make-database`.
#[derive(Args)]
struct MakeArgs {
    /// Subject geometry (repeat for several meshes of one connectivity, used in turn); the
    /// built-in creature when omitted.
    #[arg(long)]
    mesh: Vec<PathBuf>,
    /// Number of subjects.
    #[arg(short = 'n', default_value_t = 12)]
    n: usize,
    /// Random seed of the textures.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Mirror plane for the database's `symmetry.txt`: `x`, `y`, `z` or `auto` (default).
    #[arg(long, default_value = "auto")]
    mirror: String,
    /// Output database directory.
    #[arg(short, long)]
    output: PathBuf,
    /// Print stage wall times as one JSON line on stderr.
    #[arg(long)]
    timings: bool,
}

/// Arguments of a synthesis.
#[derive(Args)]
struct SynthArgs {
    /// Database directory or manifest (a demo database on the built-in creature when omitted).
    database: Option<PathBuf>,
    /// Target texture: a mesh with vertex colours and the database's connectivity.
    #[arg(long, conflicts_with = "random")]
    target: Option<PathBuf>,
    /// Random target from the database's PCA model (the default without --target).
    #[arg(long)]
    random: bool,
    /// Random seed of the target.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Principal components of the random target (few: a smooth, morphable-model-like face).
    #[arg(long, default_value_t = 1)]
    components: usize,
    /// Low-pass the random target at this many patch radii (0: none). A PCA realisation of a
    /// small database still carries much of its subjects' detail; 1 makes it smooth, like a
    /// morphable-model face built from many people.
    #[arg(long, default_value_t = 0.0)]
    smooth_target: f64,
    /// Symmetry map file (0-based partner per line); default DBDIR/symmetry.txt.
    #[arg(long, conflicts_with = "mirror")]
    sym: Option<PathBuf>,
    /// Derive the symmetry of the mean shape from a mirror plane: `x`, `y`, `z` or `auto`.
    #[arg(long)]
    mirror: Option<String>,
    /// Keypoint seeds of the segmentation (0-based vertices), e.g. the eye centres.
    #[arg(long, value_delimiter = ',')]
    seeds: Vec<u32>,
    /// Number of patches M.
    #[arg(short = 'M', long = "patches", default_value_t = 200)]
    patches: usize,
    /// Overlap ratio σ.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    overlap: f64,
    /// Ablation: asymmetric segmentation and independent choices.
    #[arg(long)]
    asymmetric: bool,
    /// Ablation: choose subjects by the plain Euclidean colour error (the paper's) instead of
    /// the error after removing each patch's mean colour difference.
    #[arg(long)]
    euclidean_error: bool,
    /// Choose subjects jointly over the patch graph (iterated conditional modes).
    #[arg(long)]
    compatibility: bool,
    /// Weight of the overlap disagreement in --compatibility.
    #[arg(long, default_value_t = 1.0)]
    compatibility_weight: f64,
    /// Screening length of the blending in patch radii.
    #[arg(long, default_value_t = 4.0)]
    screening: f64,
    /// Width and height in pixels of the atlas images, written when the database has UVs:
    /// `synthesized_atlas.png`, or `synthesized_atlas.<UDIM>.png` per tile (e.g. 1001, 1002)
    /// when the UVs leave [0, 1]². 0: no atlas.
    #[arg(long, default_value_t = 1024)]
    atlas_size: u32,
    /// Output directory.
    #[arg(short, long, default_value = "texsynth_out")]
    output: PathBuf,
    /// Print stage wall times as one JSON line on stderr.
    #[arg(long)]
    timings: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::MakeDatabase(args)) => make_database(&args),
        None => run(&cli.synth),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("texsynth: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// A database in memory with its symmetry map.
struct Built {
    db: Database,
    symmetry: SymmetryMap,
    meshes: Vec<TriMesh>,
}

/// Procedural subjects on the given meshes (or the creature), cycling through the meshes.
fn build_database(paths: &[PathBuf], n: usize, seed: u64, mirror: &str) -> Result<Built> {
    let mut uvs = None;
    let (meshes, symmetry) = if paths.is_empty() {
        let shape = meshpatch::shapes::creature(common::DEFAULT_RESOLUTION);
        let map = SymmetryMap::from_vec(shape.symmetry)?;
        (vec![shape.mesh], Some(map))
    } else {
        let mut meshes = Vec::new();
        for p in paths {
            let bytes = std::fs::read(p).with_context(|| format!("cannot read {}", p.display()))?;
            let loaded = parse_mesh(&bytes, p)?;
            if uvs.is_none() {
                uvs = corner_uvs(&loaded.mesh, &loaded.attributes);
            }
            meshes.push(loaded.mesh);
        }
        for (p, m) in paths.iter().zip(&meshes).skip(1) {
            let name = p.display().to_string();
            check_connectivity(&name, m, &paths[0].display().to_string(), &meshes[0])?;
        }
        (meshes, None)
    };
    let mean = mean_shape(meshes.iter())?;
    let symmetry = match symmetry {
        Some(s) => s,
        None => derive(&mean, mirror)?,
    };
    let opts = ProceduralOptions {
        n_subjects: n,
        seed,
        ..ProceduralOptions::default()
    };
    let textures = procedural_textures(&mean, symmetry.as_slice(), &opts);
    let names = (0..n).map(|s| format!("subject_{s:03}.ply")).collect();
    Ok(Built {
        db: Database {
            mesh: mean,
            names,
            textures,
            uvs,
        },
        symmetry,
        meshes,
    })
}

fn derive(mesh: &TriMesh, mirror: &str) -> Result<SymmetryMap> {
    let opts = DeriveOptions::default();
    let d = if mirror.eq_ignore_ascii_case("auto") {
        derive_auto(mesh, &opts)
    } else {
        let axis: Axis = mirror.parse().map_err(anyhow::Error::msg)?;
        derive_from_plane(mesh, &Plane::axis(axis, mesh), &opts)
    };
    eprintln!(
        "texsynth: mirror {mirror}: median error {:.2e}, max {:.2e} of the diagonal, {} unmatched",
        d.median_error, d.max_error, d.n_unmatched
    );
    Ok(d.map)
}

fn make_database(args: &MakeArgs) -> Result<()> {
    if args.n < 2 {
        bail!("a database needs at least 2 subjects, got -n {}", args.n);
    }
    let mut timings = Timings::new();
    let built = timings.time("generate", || {
        build_database(&args.mesh, args.n, args.seed, &args.mirror)
    })?;
    let geometry: Vec<&TriMesh> = (0..args.n)
        .map(|s| &built.meshes[s % built.meshes.len()])
        .collect();
    let files = database_files_with_uvs(&geometry, &built.db.textures, built.db.uvs.as_deref())?;
    timings.time("write", || -> Result<()> {
        std::fs::create_dir_all(&args.output)
            .with_context(|| format!("cannot create {}", args.output.display()))?;
        for (name, bytes) in &files {
            common::write_output(&args.output.join(name), bytes)?;
        }
        common::write_output(
            &args.output.join("symmetry.txt"),
            symmetry_text(&built.symmetry).as_bytes(),
        )
    })?;
    eprintln!(
        "texsynth: wrote {} subjects ({} vertices) to {}",
        args.n,
        built.db.mesh.n_vertices(),
        args.output.display()
    );
    common::report_timings(args.timings, &timings);
    Ok(())
}

fn symmetry_text(map: &SymmetryMap) -> String {
    let mut s = String::with_capacity(8 * map.len());
    for j in map.as_slice() {
        s.push_str(&j.to_string());
        s.push('\n');
    }
    s
}

/// The symmetry map: --sym, --mirror, DBDIR/symmetry.txt, or the identity.
fn symmetry(args: &SynthArgs, mesh: &TriMesh) -> Result<SymmetryMap> {
    if let Some(p) = &args.sym {
        return Ok(read_symmetry_for(p, false, mesh)?);
    }
    if let Some(m) = &args.mirror {
        return derive(mesh, m);
    }
    if let Some(db) = &args.database {
        let dir = if db.is_dir() {
            db.clone()
        } else {
            db.parent().unwrap_or(Path::new(".")).to_path_buf()
        };
        let p = dir.join("symmetry.txt");
        if p.is_file() {
            return Ok(read_symmetry_for(&p, false, mesh)?);
        }
    }
    eprintln!("texsynth: no --sym, --mirror or symmetry.txt: synthesizing without symmetry");
    Ok(SymmetryMap::identity(mesh.n_vertices()))
}

fn run(args: &SynthArgs) -> Result<()> {
    let mut timings = Timings::new();
    let (db, symmetry) = match &args.database {
        Some(path) => {
            let db = timings.time("load", || load_database(path))?;
            let sym = symmetry(args, &db.mesh)?;
            (db, sym)
        }
        None => {
            eprintln!(
                "texsynth: no database given: 12 procedural subjects on the built-in creature"
            );
            let b = timings.time("generate", || build_database(&[], 12, 0, "auto"))?;
            let sym = match (&args.sym, &args.mirror) {
                (None, None) => b.symmetry,
                _ => symmetry(args, &b.db.mesh)?,
            };
            (b.db, sym)
        }
    };
    let target = timings.time("target", || target(args, &db))?;
    let opts = SynthOptions {
        n_patches: args.patches,
        overlap: args.overlap,
        seeds: args.seeds.clone(),
        seed: args.seed,
        symmetric: !args.asymmetric,
        centred_errors: !args.euclidean_error,
        compatibility: args.compatibility.then_some(CompatibilityOptions {
            weight: args.compatibility_weight,
            ..CompatibilityOptions::default()
        }),
        screening: args.screening,
        ..SynthOptions::default()
    };
    let bar = common::segment_progress_bar(args.patches);
    let synthesis = synthesize(&db, &target, symmetry.as_slice(), &opts, &|p| {
        common::show_segment_progress(&bar, p)
    })
    .context("synthesis failed")?;
    bar.finish_and_clear();
    for (stage, secs) in synthesis.timings.stages() {
        timings.add(stage, *secs);
    }
    let quality = timings.time("quality", || evaluate(&db, &target, &synthesis));
    eprintln!(
        "texsynth: {} patches from {} subjects; high-frequency energy target {:.3e}, result \
         {:.3e}, database {:.3e}; {} seam edges, disagreement {:.3e}; low-pass difference {:.4}",
        synthesis.subject.len(),
        db.textures.len(),
        quality.hf_target,
        quality.hf_result,
        quality.hf_database,
        quality.seams.seam_edges,
        quality.seams.disagreement,
        quality.low_pass_difference
    );
    let files = timings.time("encode", || {
        outputs(args, &db, &symmetry, &target, &synthesis, &quality, &opts)
    })?;
    timings.time("write", || -> Result<()> {
        std::fs::create_dir_all(&args.output)
            .with_context(|| format!("cannot create {}", args.output.display()))?;
        for (name, bytes) in &files {
            common::write_output(&args.output.join(name), bytes)?;
        }
        Ok(())
    })?;
    eprintln!("texsynth: wrote {}", args.output.display());
    common::report_timings(args.timings, &timings);
    Ok(())
}

fn target(args: &SynthArgs, db: &Database) -> Result<Texture> {
    if let Some(p) = &args.target {
        let bytes = std::fs::read(p).with_context(|| format!("cannot read {}", p.display()))?;
        let loaded = parse_mesh(&bytes, p)?;
        if loaded.mesh.n_vertices() != db.mesh.n_vertices() {
            bail!(
                "target {} has {} vertices, the database meshes have {}",
                p.display(),
                loaded.mesh.n_vertices(),
                db.mesh.n_vertices()
            );
        }
        let colors = loaded
            .attributes
            .vertex_colors
            .with_context(|| format!("target {} has no vertex colours", p.display()))?;
        return Ok(Texture::from_colors(&colors));
    }
    let model = PcaModel::fit(&db.textures)?;
    let raw = model.sample(args.components, args.seed).0;
    if !(args.smooth_target.is_finite() && args.smooth_target >= 0.0) {
        bail!(
            "--smooth-target must be a non-negative number of patch radii, got {}",
            args.smooth_target
        );
    }
    if args.smooth_target == 0.0 {
        return Ok(raw);
    }
    let area: f64 = db.mesh.face_areas().iter().sum();
    let radius = (area / (std::f64::consts::PI * args.patches.max(1) as f64)).sqrt();
    let op = ScreenedPoisson::new(&db.mesh);
    Ok(low_pass_texture(
        &op,
        args.smooth_target * radius,
        &raw,
        &CgOptions {
            tolerance: 1e-4,
            ..CgOptions::default()
        },
    ))
}

/// A distinct colour per subject (golden-ratio hues).
fn subject_color(s: u32) -> [f32; 3] {
    let h = (s as f32 * 0.618_034).fract() * 6.0;
    let x = 1.0 - ((h % 2.0) - 1.0).abs();
    let (r, g, b) = match h as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        3 => (0.0, x, 1.0),
        4 => (x, 0.0, 1.0),
        _ => (1.0, 0.0, x),
    };
    [0.2 + 0.75 * r, 0.2 + 0.75 * g, 0.2 + 0.75 * b]
}

fn labels_text(values: impl Iterator<Item = u32>) -> String {
    let mut s = String::new();
    for v in values {
        if v == NONE {
            s.push_str("-1\n");
        } else {
            s.push_str(&v.to_string());
            s.push('\n');
        }
    }
    s
}

fn ply(mesh: &TriMesh, colors: Vec<[f32; 3]>, uvs: Option<&[[f64; 2]]>) -> Result<Vec<u8>> {
    let attrs = Attributes {
        vertex_colors: Some(colors),
        corner_uvs: uvs.map(<[_]>::to_vec),
        ..Attributes::default()
    };
    Ok(encode_ply(mesh, &attrs)?)
}

fn png(image: &image::RgbImage) -> Result<Vec<u8>> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, image::ImageFormat::Png)?;
    Ok(bytes.into_inner())
}

/// PNG with fast compression (atlas tiles: several megapixels each).
fn png_fast(image: &image::RgbImage) -> Result<Vec<u8>> {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Sub).write_image(
        image.as_raw(),
        image.width(),
        image.height(),
        image::ExtendedColorType::Rgb8,
    )?;
    Ok(bytes)
}

/// Every output file in memory, as (name, bytes).
fn outputs(
    args: &SynthArgs,
    db: &Database,
    symmetry: &SymmetryMap,
    target: &Texture,
    s: &Synthesis,
    quality: &meshpatch::synthesis::Quality,
    opts: &SynthOptions,
) -> Result<Vec<(String, Vec<u8>)>> {
    let mesh = &db.mesh;
    let labels = &s.segmentation.sampling.labels;
    let subject_of = |l: u32| {
        if l == NONE {
            NONE
        } else {
            s.subject[l as usize]
        }
    };
    let identity: Vec<[f32; 3]> = labels
        .iter()
        .map(|&l| match subject_of(l) {
            NONE => [0.5, 0.5, 0.5],
            sub => subject_color(sub),
        })
        .collect();
    let panels = [target.to_colors(), s.texture.to_colors(), identity.clone()];
    let (w, h) = (400u32, 400u32);
    let (lo, hi) = mesh.bounding_box();
    let cam = Camera::frame_mesh(
        lo,
        hi,
        [-0.45, -0.3, -1.0],
        [0.0, 1.0, 0.0],
        0.7,
        1.05,
        w,
        h,
    )?;
    let mut preview = image::RgbImage::new(3 * w, h);
    for (k, colors) in panels.iter().enumerate() {
        let view = render_shaded(mesh, &cam, colors, &[], &ShadeOptions::default())?;
        image::imageops::replace(&mut preview, &view, (k as u32 * w) as i64, 0);
    }
    let patches: Vec<serde_json::Value> = (0..s.subject.len())
        .map(|m| {
            let sub = s.subject[m] as usize;
            json!({"subject": sub, "name": db.names[sub],
                   "pair": s.segmentation.patches.pair_of[m],
                   "centre": s.segmentation.patches.centres[m],
                   "error": s.errors.get(m, sub) / s.errors.areas[m].max(f64::MIN_POSITIVE),
                   "greedy_subject": s.greedy[m]})
        })
        .collect();
    let report = json!({
        "database": args.database.as_ref().map_or("<built-in creature demo>".into(), |p| p.display().to_string()),
        "subjects": db.names,
        "vertices": mesh.n_vertices(),
        "faces": mesh.n_faces(),
        "target": args.target.as_ref().map_or(format!("random PCA realisation, seed {}, {} components, low-passed at {} patch radii", args.seed, args.components, args.smooth_target), |p| p.display().to_string()),
        "parameters": {"patches": opts.n_patches, "overlap": opts.overlap, "seeds": opts.seeds,
            "symmetric": opts.symmetric, "centred_errors": opts.centred_errors, "compatibility": opts.compatibility,
            "screening_patch_radii": opts.screening, "lambda": s.lambda, "patch_radius": s.patch_radius},
        "symmetry_self_symmetric": symmetry.n_self_symmetric(),
        "segmentation": {"su_grown": s.segmentation.su_grown, "ss_grown": s.segmentation.ss_grown},
        "patches": patches,
        "compatibility": s.compatibility,
        "solver": s.reports,
        "quality": quality,
        "timings": s.timings.stages().iter().map(|(k, v)| json!({k.clone(): v})).collect::<Vec<_>>(),
    });
    let uvs = db.uvs.as_deref();
    let mut files = vec![
        ("symmetry.txt".into(), symmetry_text(symmetry).into_bytes()),
        (
            "patch_labels.txt".into(),
            labels_text(labels.iter().copied()).into_bytes(),
        ),
        (
            "subject_labels.txt".into(),
            labels_text(labels.iter().map(|&l| subject_of(l))).into_bytes(),
        ),
        (
            "synthesized.ply".into(),
            ply(mesh, s.texture.to_colors(), uvs)?,
        ),
        ("target.ply".into(), ply(mesh, target.to_colors(), uvs)?),
        ("identity.ply".into(), ply(mesh, identity, uvs)?),
        ("preview.png".into(), png(&preview)?),
        ("report.json".into(), serde_json::to_vec_pretty(&report)?),
    ];
    if let Some(uvs) = uvs.filter(|_| args.atlas_size > 0) {
        let size = args.atlas_size;
        let tiles = atlas_tiles(mesh, uvs, &s.texture, size, 4, [0, 0, 0]).unwrap_or_default();
        let single = tiles.len() == 1 && tiles[0].0 == 1001;
        let encoded: Vec<Result<(String, Vec<u8>)>> = tiles
            .par_iter()
            .map(|(tile, img)| {
                let name = if single {
                    "synthesized_atlas.png".to_string()
                } else {
                    format!("synthesized_atlas.{tile}.png")
                };
                Ok((name, png_fast(img)?))
            })
            .collect();
        for e in encoded {
            files.push(e?);
        }
    }
    Ok(files)
}

//! Texture synthesis benchmark (paper §6.2): the ICT face (26,719 vertices, the neutral mesh and
//! identity000..004 in turn as subject geometry, mirror map from the x = 0 plane of the mean
//! shape), procedural databases of 5, 12 and 20 subjects written to disk, a one-component PCA
//! target, M = 200, σ = 0.5. Times the work of `texsynth DBDIR --random` (load, target,
//! segmentation, selection, blending, metrics; not the writing of the outputs) and prints a
//! Markdown table of stage times (median run of three) with the subjects chosen and the solver
//! iterations.
//!
//! Run with `cargo bench --bench texsynth`; `MESHPATCH_BENCH_RUNS=k` changes the run count.
//! Skips (printing why) when `../shared/data/ict_face` is missing.

use meshpatch::mesh::io::read_mesh;
use meshpatch::symmetry::{derive_from_plane, read_symmetry_for, Axis, DeriveOptions, Plane};
use meshpatch::synthesis::database::{database_files, mean_shape};
use meshpatch::synthesis::{
    evaluate, load_database, procedural_textures, synthesize, PcaModel, ProceduralOptions,
    SynthOptions,
};
use meshpatch::timings::Timings;
use meshpatch::TriMesh;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SUBJECTS: [usize; 3] = [5, 12, 20];
const MESHES: [&str; 6] = [
    "generic_neutral_mesh.obj",
    "identity000.obj",
    "identity001.obj",
    "identity002.obj",
    "identity003.obj",
    "identity004.obj",
];

/// One timed run: stage times, distinct subjects chosen, CG iterations per channel.
struct Run {
    timings: Timings,
    total: f64,
    distinct: usize,
    iterations: [usize; 3],
    hf_ratio: f64,
}

fn run_once(dir: &Path) -> Run {
    let mut timings = Timings::new();
    let start = Instant::now();
    let db = timings.time("load", || {
        load_database(dir).expect("database written above")
    });
    let sym = timings.time("load", || {
        read_symmetry_for(dir.join("symmetry.txt"), false, &db.mesh).expect("map written above")
    });
    let target = timings.time("target", || {
        PcaModel::fit(&db.textures)
            .expect("at least 2 subjects")
            .sample(1, 0)
            .0
    });
    let opts = SynthOptions::default();
    let s = synthesize(&db, &target, sym.as_slice(), &opts, &|_| {}).expect("valid input");
    for (stage, secs) in s.timings.stages() {
        timings.add(stage, *secs);
    }
    let q = timings.time("quality", || evaluate(&db, &target, &s));
    let total = start.elapsed().as_secs_f64();
    let mut used = s.subject.clone();
    used.sort_unstable();
    used.dedup();
    Run {
        timings,
        total,
        distinct: used.len(),
        iterations: s.reports.map(|r| r.iterations),
        hf_ratio: q.hf_result / q.hf_target,
    }
}

fn stage(t: &Timings, names: &[&str]) -> f64 {
    t.stages()
        .iter()
        .filter(|(s, _)| names.contains(&s.as_str()))
        .map(|(_, v)| v)
        .sum()
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data/ict_face");
    if !root.is_dir() {
        eprintln!("skipping: {} is missing", root.display());
        return;
    }
    let runs: usize = std::env::var("MESHPATCH_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
        .max(1);
    let meshes: Vec<TriMesh> = MESHES
        .iter()
        .map(|m| read_mesh(&root.join(m)).expect("ICT mesh readable").mesh)
        .collect();
    let mean = mean_shape(meshes.iter()).expect("same connectivity");
    let sym = derive_from_plane(
        &mean,
        &Plane::axis(Axis::X, &mean),
        &DeriveOptions::default(),
    )
    .map;
    println!(
        "ICT face, {} vertices, M = 200, σ = 0.5, median of {runs} runs (seconds)\n",
        mean.n_vertices()
    );
    println!("| subjects | load | target | segmentation | errors + select | operators | blend | quality metrics | total | subjects chosen | CG iterations (R, G, B) | HF result / target |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    for n in SUBJECTS {
        let tmp = tempfile::tempdir().expect("temporary directory");
        let opts = ProceduralOptions {
            n_subjects: n,
            ..ProceduralOptions::default()
        };
        let textures = procedural_textures(&mean, sym.as_slice(), &opts);
        let geometry: Vec<&TriMesh> = (0..n).map(|s| &meshes[s % meshes.len()]).collect();
        for (name, bytes) in database_files(&geometry, &textures).expect("equal lengths") {
            std::fs::write(tmp.path().join(name), bytes).expect("writable temporary directory");
        }
        let text: String = sym.as_slice().iter().map(|j| format!("{j}\n")).collect();
        std::fs::write(tmp.path().join("symmetry.txt"), text).expect("writable");
        let mut results: Vec<Run> = (0..runs).map(|_| run_once(tmp.path())).collect();
        results.sort_by(|a, b| a.total.total_cmp(&b.total));
        let r = &results[results.len() / 2];
        let t = &r.timings;
        println!(
            "| {n} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | **{:.2}** | {} | {}, {}, {} | {:.1} |",
            stage(t, &["load"]),
            stage(t, &["target"]),
            stage(t, &["geometry", "sampling", "patches", "growing"]),
            stage(t, &["errors", "select"]),
            stage(t, &["operators"]),
            stage(t, &["blend"]),
            stage(t, &["quality"]),
            r.total,
            r.distinct,
            r.iterations[0],
            r.iterations[1],
            r.iterations[2],
            r.hf_ratio,
        );
    }
}

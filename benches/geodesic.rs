//! Geodesic benchmark (paper §2.2): single-source full-mesh fast marching on the TOSCA horse0 and
//! cat0 meshes and a 40,962-vertex icosphere, against geometry-central's fast marching through
//! potpourri3d when a Python with it is available. Prints a Markdown table.
//!
//! Run with `cargo bench --bench geodesic`. Python is looked up as `$MESHPATCH_PYTHON`, then
//! `/tmp/peers/bin/python`, then `python3`; `MESHPATCH_BENCH_NO_PYTHON=1` skips it.

use meshpatch::geodesic::{fast_marching, FmmGeometry, FmmOptions, Source, Workspace};
use meshpatch::shapes::icosphere;
use meshpatch::TriMesh;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const RUNS: usize = 31;

/// Reads a shared mesh with the project's reader, `None` when it cannot be read.
fn load_off(path: &Path) -> Option<TriMesh> {
    meshpatch::mesh::io::read_mesh(path).ok().map(|l| l.mesh)
}

fn write_off(mesh: &TriMesh, path: &Path) -> std::io::Result<()> {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(f, "OFF\n{} {} 0", mesh.n_vertices(), mesh.n_faces())?;
    for p in mesh.positions() {
        writeln!(f, "{:.17} {:.17} {:.17}", p[0], p[1], p[2])?;
    }
    for t in mesh.triangles() {
        writeln!(f, "3 {} {} {}", t[0], t[1], t[2])?;
    }
    Ok(())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median and minimum wall time in ms of single-source (vertex 0) fast marching, and the
/// distances.
fn time_ours(mesh: &TriMesh) -> (f64, f64, Vec<f64>) {
    let geom = FmmGeometry::new(mesh);
    let mut ws = Workspace::new(mesh.n_vertices());
    let src = [Source::at(0)];
    let opts = FmmOptions::default();
    for _ in 0..5 {
        let _ = fast_marching(mesh, &geom, &src, &opts, &mut ws);
    }
    let times: Vec<f64> = (0..RUNS)
        .map(|_| {
            let t = Instant::now();
            let _ = fast_marching(mesh, &geom, &src, &opts, &mut ws);
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let min = times.iter().cloned().fold(f64::INFINITY, f64::min);
    (median(times), min, ws.distances().to_vec())
}

const PY_SCRIPT: &str = r#"
import sys, time
import numpy as np
import potpourri3d as pp3d
V, F = pp3d.read_mesh(sys.argv[1])
solver = pp3d.MeshFastMarchingDistanceSolver(V, F)
for _ in range(3):
    solver.compute_distance([[(0, [])]])
ts = []
for _ in range(int(sys.argv[2])):
    t = time.perf_counter()
    d = solver.compute_distance([[(0, [])]])
    ts.append((time.perf_counter() - t) * 1e3)
err = float('nan')
if len(sys.argv) > 3:
    r = np.array([float(l) for l in open(sys.argv[3]) if not l.startswith('#') and l.strip()])
    if len(r) == len(d):
        m = r > 0
        err = float(np.mean(np.abs(d[m] - r[m]) / r[m]))
print(float(np.median(ts)), float(np.min(ts)), err)
"#;

fn python() -> Option<String> {
    let mut candidates = Vec::new();
    if let Ok(p) = std::env::var("MESHPATCH_PYTHON") {
        candidates.push(p);
    }
    candidates.push("/tmp/peers/bin/python".into());
    candidates.push("python3".into());
    candidates.into_iter().find(|py| {
        Command::new(py)
            .args(["-c", "import potpourri3d"])
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// Median and minimum ms of geometry-central's fast marching from vertex 0 on the OFF file
/// `path`, and its mean relative error against `reference` (NaN without one).
fn time_gc(py: &str, path: &Path, reference: Option<&Path>) -> Option<(f64, f64, f64)> {
    let mut cmd = Command::new(py);
    cmd.env("OPENBLAS_NUM_THREADS", "1")
        .args(["-c", PY_SCRIPT])
        .arg(path)
        .arg(RUNS.to_string());
    if let Some(r) = reference {
        cmd.arg(r);
    }
    let out = cmd.output().ok()?;
    if !out.status.success() {
        eprintln!(
            "potpourri3d failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut it = text.split_whitespace().map(|s| s.parse::<f64>().ok());
    Some((it.next()??, it.next()??, it.next()??))
}

fn mean_relative_error(d: &[f64], reference: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(reference).ok()?;
    let r: Vec<f64> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| l.trim().parse().ok())
        .collect();
    if r.len() != d.len() {
        return None;
    }
    let pairs: Vec<(f64, f64)> = d
        .iter()
        .zip(&r)
        .filter(|p| *p.1 > 0.0)
        .map(|(&a, &b)| (a, b))
        .collect();
    Some(pairs.iter().map(|(a, b)| (a - b).abs() / b).sum::<f64>() / pairs.len() as f64)
}

/// Mean µs and mean frozen vertices of `count` small fronts (radius 2% of the bounding-box
/// diagonal) from evenly spread sources, reusing one workspace: the confined fronts of §3.2.
fn time_confined(mesh: &TriMesh, count: usize) -> (f64, f64) {
    let geom = FmmGeometry::new(mesh);
    let mut ws = Workspace::new(mesh.n_vertices());
    let opts = FmmOptions {
        max_distance: 0.02 * mesh.diagonal(),
        ..FmmOptions::default()
    };
    let step = (mesh.n_vertices() / count).max(1);
    let mut frozen = 0usize;
    let t = Instant::now();
    for i in 0..count {
        let src = [Source::at(((i * step) % mesh.n_vertices()) as u32)];
        if let Ok(stats) = fast_marching(mesh, &geom, &src, &opts, &mut ws) {
            frozen += stats.frozen;
        }
    }
    let us = t.elapsed().as_secs_f64() * 1e6 / count as f64;
    (us, frozen as f64 / count as f64)
}

fn main() {
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data");
    let tmp = tempfile::tempdir().ok();
    // MESHPATCH_BENCH_NO_PYTHON=1 times only meshpatch (for profiling).
    let py = if std::env::var_os("MESHPATCH_BENCH_NO_PYTHON").is_some() {
        None
    } else {
        python()
    };
    if py.is_none() {
        eprintln!("no Python with potpourri3d: geometry-central column left empty");
    }
    let mut cases: Vec<(String, TriMesh, PathBuf, Option<PathBuf>)> = Vec::new();
    for name in ["horse0", "cat0"] {
        let path = data.join(format!("tosca/{name}.off"));
        match load_off(&path) {
            Some(m) => {
                let reference = data.join(format!("geodesic_reference/{name}_src0.txt"));
                cases.push((format!("tosca/{name}"), m, path, Some(reference)));
            }
            None => eprintln!("skipping {}: not readable", path.display()),
        }
    }
    let sphere = icosphere(6, 1.0);
    if let Some(dir) = &tmp {
        let path = dir.path().join("icosphere6.off");
        if write_off(&sphere, &path).is_ok() {
            cases.push(("icosphere(6, 1.0)".into(), sphere, path, None));
        }
    }
    println!("| mesh | #V | ours median ms | geometry-central median ms | ratio | ours mean rel. error | geometry-central mean rel. error | ours min ms | geometry-central min ms |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, mesh, path, reference) in &cases {
        let (ours, ours_min, d) = time_ours(mesh);
        let reference = reference.as_deref().filter(|r| r.exists());
        let gc_all = py.as_deref().and_then(|py| time_gc(py, path, reference));
        let (gc, gc_min) = (gc_all.map(|g| g.0), gc_all.map(|g| g.1));
        let gc_err = gc_all.map(|g| g.2).filter(|e| e.is_finite());
        let err = reference.and_then(|r| mean_relative_error(&d, r));
        let fmt = |x: Option<f64>, s: &str| x.map_or("–".to_string(), |x| format!("{x:.2}{s}"));
        println!(
            "| {name} | {} | {ours:.2} | {} | {} | {} | {} | {ours_min:.2} | {} |",
            mesh.n_vertices(),
            fmt(gc, ""),
            fmt(gc.map(|g| g / ours), "×"),
            fmt(err.map(|e| 100.0 * e), "%"),
            fmt(gc_err.map(|e| 100.0 * e), "%"),
            fmt(gc_min, ""),
        );
    }
    for (name, mesh, _, _) in &cases {
        let (us, frozen) = time_confined(mesh, 2000);
        println!(
            "\nconfined fronts on {name}: {us:.1} µs per front, {frozen:.0} vertices frozen per front (radius 2% of the diagonal, one workspace)"
        );
    }
}

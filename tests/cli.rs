//! End-to-end tests of the `meshpatch` binary: exit codes, messages, outputs and `--timings`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn meshpatch(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_meshpatch"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("meshpatch-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Every mesh file under `dir`, recursively, sorted.
fn mesh_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).expect("readable dir").flatten() {
            let p = entry.path();
            let ext = p
                .extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_ascii_lowercase();
            if p.is_dir() {
                stack.push(p);
            } else if ["obj", "off", "ply", "stl"].contains(&ext.as_str()) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn info_reads_every_shared_mesh() {
    let Some(dir) = common::shared("") else {
        return;
    };
    let files = mesh_files(&dir);
    assert!(files.len() >= 40, "found {} mesh files", files.len());
    for f in &files {
        let out = meshpatch(&["info", f.to_str().expect("utf-8 path")]);
        assert!(
            out.status.success(),
            "{}: {}",
            f.display(),
            text(&out.stderr)
        );
        assert!(text(&out.stdout).contains("vertices: "), "{}", f.display());
    }
}

#[test]
fn info_reports_the_expected_warnings() {
    for (file, warning) in [
        (
            "meshes/degtri_sliding.off",
            "4 zero-area triangle(s), first is face 2",
        ),
        ("meshes/blobby_3cc.off", "3 connected components"),
        (
            "meshes/cube_poly.off",
            "5 polygon(s) with more than 3 vertices fan-triangulated",
        ),
    ] {
        let Some(path) = common::shared(file) else {
            return;
        };
        let out = meshpatch(&["info", path.to_str().expect("utf-8 path")]);
        assert!(out.status.success());
        let stdout = text(&out.stdout);
        assert!(
            stdout.contains(&format!("warning: {warning}")),
            "{file}: {stdout}"
        );
    }
    let Some(path) = common::shared("meshes/knot1.off") else {
        return;
    };
    let out = meshpatch(&["info", "--json", path.to_str().expect("utf-8 path")]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    assert_eq!(v["genus"], 1);
    assert_eq!(v["components"], 1);
}

#[test]
fn malformed_input_fails_cleanly_without_output() {
    let dir = temp_dir("malformed");
    let out_path = dir.join("never.ply");
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/malformed");
    for f in mesh_files(&corpus) {
        let out = meshpatch(&[
            "geodesic",
            f.to_str().expect("utf-8 path"),
            "-o",
            out_path.to_str().expect("utf-8 path"),
        ]);
        assert_eq!(out.status.code(), Some(1), "{}", f.display());
        let err = text(&out.stderr);
        let name = f.file_name().and_then(|n| n.to_str()).expect("name");
        assert!(err.contains("error") && err.contains(name), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!out_path.exists(), "{name} left an output file");
    }
    let out = meshpatch(&["info", "no/such/file.off"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no/such/file.off"));
}

#[test]
fn geodesic_writes_text_and_reports_timings() {
    let dir = temp_dir("geodesic");
    let txt = dir.join("d.txt");
    let out = meshpatch(&[
        "geodesic",
        "--source",
        "0,5",
        "--timings",
        "-o",
        txt.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("built-in"),
        "says it uses the built-in mesh"
    );
    let json = stderr
        .lines()
        .find(|l| l.starts_with('{'))
        .expect("timings line");
    let t: serde_json::Value = serde_json::from_str(json).expect("timings JSON");
    for stage in ["load", "geometry", "solve", "write"] {
        assert!(t[stage].as_f64().is_some_and(|s| s >= 0.0), "stage {stage}");
    }
    let values: Vec<f64> = std::fs::read_to_string(&txt)
        .expect("output written")
        .lines()
        .map(|l| l.parse().expect("a number per line"))
        .collect();
    assert_eq!(values.len(), 8194);
    assert_eq!((values[0], values[5]), (0.0, 0.0));
    assert!(values.iter().all(|v| v.is_finite() && *v >= 0.0));
    let bad = meshpatch(&[
        "geodesic",
        "--source",
        "9000",
        "-o",
        txt.to_str().expect("utf-8"),
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(text(&bad.stderr).contains("vertex 9000"));
}

#[test]
fn geodesic_ply_output_reads_back_with_the_distance_field() {
    let Some(mesh) = common::shared("tosca/horse0.off") else {
        return;
    };
    let Some(reference) = common::shared("geodesic_reference/horse0_src0.txt") else {
        return;
    };
    let dir = temp_dir("ply");
    let ply = dir.join("h.ply");
    let out = meshpatch(&[
        "geodesic",
        mesh.to_str().expect("utf-8"),
        "-o",
        ply.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let loaded = meshpatch::mesh::io::read_mesh(&ply).expect("PLY reads back");
    let (_, d) = loaded
        .attributes
        .scalars
        .iter()
        .find(|(n, _)| n == "distance")
        .expect("distance property");
    let exact: Vec<f64> = std::fs::read_to_string(reference)
        .expect("reference")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.trim().parse().expect("number"))
        .collect();
    assert_eq!(exact.len(), d.len());
    let (sum, count) = d
        .iter()
        .zip(&exact)
        .filter(|(_, e)| **e > 0.0)
        .fold((0.0, 0), |(s, c), (x, e)| (s + (x - e).abs() / e, c + 1));
    assert!(
        sum / (count as f64) < 0.01,
        "mean relative error {}",
        sum / count as f64
    );
    assert!(loaded.attributes.vertex_colors.is_some());
}

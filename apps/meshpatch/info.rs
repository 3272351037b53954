//! `meshpatch info`: counts, topology, area, bounding box and every validation warning.

use crate::common;
use anyhow::Result;
use meshpatch::mesh::summarize;
use meshpatch::timings::Timings;
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `meshpatch info`.
#[derive(clap::Args)]
pub struct Args {
    /// Mesh file (OBJ, OFF, PLY, STL); the built-in creature when omitted.
    mesh: Option<PathBuf>,
    /// Merge vertices with identical positions first (OBJ files split along UV seams).
    #[arg(long)]
    weld: bool,
    /// Print the summary as one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Print stage wall times as one JSON line on stderr.
    #[arg(long)]
    timings: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let mut timings = Timings::new();
    let name = common::input_name(args.mesh.as_deref());
    let loaded = common::load_mesh(args.mesh.as_deref(), args.weld, &mut timings)?;
    let s = timings.time("summary", || summarize(&loaded.mesh));
    let warnings: Vec<String> = loaded.warnings.iter().map(|w| w.to_string()).collect();
    let mut text = String::new();
    if args.json {
        let mut v = serde_json::to_value(&s)?;
        v["mesh"] = name.clone().into();
        v["warnings"] = warnings.clone().into();
        let materials = loaded.attributes.face_materials.as_ref();
        v["materials"] = materials.map_or(serde_json::Value::Null, |m| m.names.clone().into());
        writeln!(text, "{v}")?;
    } else {
        let genus = s
            .genus
            .map_or("undefined (non-manifold)".to_string(), |g| g.to_string());
        writeln!(text, "mesh: {name}")?;
        writeln!(text, "vertices: {}", s.vertices)?;
        writeln!(text, "faces: {}", s.faces)?;
        writeln!(text, "edges: {}", s.edges)?;
        writeln!(
            text,
            "boundary: {} edges in {} loops",
            s.boundary_edges, s.boundary_loops
        )?;
        writeln!(text, "components: {}", s.components)?;
        writeln!(
            text,
            "euler characteristic: {}, genus: {genus}",
            s.euler_characteristic
        )?;
        writeln!(text, "area: {}", meshpatch::options::number(s.area))?;
        writeln!(
            text,
            "bounding box: {:?} .. {:?} (diagonal {})",
            s.bbox_min,
            s.bbox_max,
            meshpatch::options::number(s.diagonal)
        )?;
        let a = &loaded.attributes;
        writeln!(
            text,
            "attributes: colours {}, vertex UVs {}, corner UVs {}",
            yes(a.vertex_colors.is_some()),
            yes(a.vertex_uvs.is_some()),
            yes(a.corner_uvs.is_some())
        )?;
        if let Some(m) = &a.face_materials {
            let mut names = m
                .names
                .iter()
                .take(10)
                .cloned()
                .collect::<Vec<_>>()
                .join(", ");
            if m.names.len() > 10 {
                names.push_str(&format!(", ... ({} more)", m.names.len() - 10));
            }
            writeln!(text, "materials: {} ({names})", m.names.len())?;
        }
        writeln!(text, "warnings: {}", warnings.len())?;
        for w in &warnings {
            writeln!(text, "  warning: {w}")?;
        }
    }
    common::console::print_out(&text)?;
    common::report_timings(args.timings, &timings);
    Ok(())
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

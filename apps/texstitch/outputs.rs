//! The files `texstitch` writes, encoded in memory so that nothing is written before every
//! stage has succeeded: `texture.ply`, previews, renders into chosen views, the OBJ + MTL +
//! atlas (PNG, or EXR with `--atlas-format exr`) when the mesh has UVs, and `report.json`.

use anyhow::{Context as _, Result};
use meshpatch::mesh::io::{encode_obj, encode_ply};
use meshpatch::mesh::{Attributes, LoadedMesh};
use meshpatch::render::render_preview;
use meshpatch::texture::atlas::bake_atlas;
use meshpatch::texture::metrics::{psnr, render_colors};
use meshpatch::texture::{Method, Prepared, Stitched, ViewImage, ViewSpec};
use meshpatch::timings::Timings;
use serde_json::json;

/// What the outputs are made from.
pub struct Context<'a> {
    pub loaded: &'a LoadedMesh,
    pub views: &'a [ViewSpec],
    pub images: &'a [ViewImage],
    pub kept: &'a [usize],
    pub prepared: &'a Prepared,
    pub result: &'a Stitched,
    pub render_views: &'a [String],
    /// Atlas image format: `png` (8-bit) or `exr` (32-bit float).
    pub atlas_exr: bool,
}

/// PNG encoding of `image`.
pub fn png_bytes(image: &image::RgbImage) -> Result<Vec<u8>> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .context("cannot encode PNG")?;
    Ok(bytes.into_inner())
}

/// Every output file but the report, as (file name, bytes), and the PSNR of each
/// `--render-view` against its photo.
#[allow(clippy::type_complexity)]
pub fn collect(c: &Context) -> Result<(Vec<(String, Vec<u8>)>, Vec<(String, f64)>)> {
    let mesh = &c.loaded.mesh;
    let colors = &c.result.colors;
    let mut files = Vec::new();
    let attrs = Attributes {
        vertex_colors: Some(colors.clone()),
        ..Attributes::default()
    };
    files.push(("texture.ply".to_string(), encode_ply(mesh, &attrs)?));
    files.push((
        "preview.png".to_string(),
        png_bytes(&render_preview(mesh, colors, &[], 800, 400)?)?,
    ));
    // The preview from the chosen input camera of the first patch, unshaded.
    if let Some(k) = c.prepared.selection.chosen(0) {
        let view = &c.views[c.kept[k as usize]];
        let (img, _) = render_colors(mesh, &view.camera, colors, [0.8; 3]);
        files.push(("preview_view.png".to_string(), png_bytes(&img.to_rgb8())?));
    }
    let mut psnrs = Vec::new();
    for name in c.render_views {
        let Some(k) = c.views.iter().position(|v| &v.name == name) else {
            continue;
        };
        let (img, mut mask) = render_colors(mesh, &c.views[k].camera, colors, [0.0; 3]);
        for (m, v) in mask
            .iter_mut()
            .zip(c.images[k].valid_mask(c.prepared.color_key))
        {
            *m &= v;
        }
        if let Some(p) = psnr(&img, &c.images[k], &mask) {
            psnrs.push((name.clone(), p));
        }
        let stem = std::path::Path::new(name)
            .file_stem()
            .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
        files.push((format!("render_{stem}.png"), png_bytes(&img.to_rgb8())?));
    }
    let corner_uvs = match (
        &c.loaded.attributes.corner_uvs,
        &c.loaded.attributes.vertex_uvs,
    ) {
        (Some(u), _) => Some(u.clone()),
        (None, Some(v)) => Some(
            mesh.triangles()
                .iter()
                .flatten()
                .map(|&i| v[i as usize])
                .collect(),
        ),
        _ => None,
    };
    if let Some(uvs) = corner_uvs {
        let (atlas, _) = bake_atlas(mesh, &uvs, colors, 1024, 8)?;
        let atlas_name = if c.atlas_exr {
            "texture_atlas.exr"
        } else {
            "texture_atlas.png"
        };
        let bytes = if c.atlas_exr {
            atlas.encode_exr().context("cannot encode EXR")?
        } else {
            png_bytes(&atlas.to_rgb8())?
        };
        files.push((atlas_name.to_string(), bytes));
        let obj_attrs = Attributes {
            corner_uvs: Some(uvs),
            ..Attributes::default()
        };
        let obj = encode_obj(mesh, &obj_attrs)?;
        let obj = format!("mtllib texture.mtl\nusemtl stitched\n{obj}");
        files.push(("texture.obj".to_string(), obj.into_bytes()));
        let mtl = format!("# written by texstitch\nnewmtl stitched\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd {atlas_name}\n");
        files.push(("texture.mtl".to_string(), mtl.into_bytes()));
    }
    Ok((files, psnrs))
}

/// `report.json`: per-view coverage, the view chosen per patch, the solver reports, timings.
pub fn report_json(
    views: &[ViewSpec],
    kept: &[usize],
    prepared: &Prepared,
    result: &Stitched,
    method: Method,
    timings: &Timings,
    psnrs: &[(String, f64)],
) -> Vec<u8> {
    let per_view: Vec<_> = kept
        .iter()
        .zip(&prepared.samples)
        .zip(&prepared.gains)
        .map(|((&k, s), g)| json!({"name": views[k].name, "coverage": s.coverage(), "gain": g}))
        .collect();
    let sel = &prepared.selection;
    let chosen: Vec<_> = (0..sel.n_patches())
        .map(|m| sel.chosen(m).map(|k| views[kept[k as usize]].name.clone()))
        .collect();
    let observed = result.observed.iter().filter(|&&o| o).count();
    let stages: serde_json::Map<String, serde_json::Value> = timings
        .stages()
        .iter()
        .map(|(s, v)| (s.clone(), json!(v)))
        .collect();
    let report = json!({
        "method": method,
        "n_vertices": result.colors.len(),
        "observed_vertices": observed,
        "views": per_view,
        "excluded": views.iter().enumerate().filter(|(k, _)| !kept.contains(k)).map(|(_, v)| v.name.clone()).collect::<Vec<_>>(),
        "n_patches": sel.n_patches(),
        "view_per_patch": chosen,
        "solver": result.solves.map(|s| json!({"R": s[0], "G": s[1], "B": s[2]})),
        "render_psnr_db": psnrs.iter().map(|(n, p)| json!({"view": n, "psnr": p})).collect::<Vec<_>>(),
        "timings_s": stages,
    });
    // Serialising a json! value cannot fail.
    serde_json::to_vec_pretty(&report).unwrap_or_default()
}

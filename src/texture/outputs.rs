//! The output files of a stitch (paper §6.1, Fig. 7's results as files), assembled in memory so
//! that a caller can write them only once every stage has succeeded: the per-vertex colour
//! PLY, previews, renders into chosen views with their PSNR, the OBJ + MTL + atlas (PNG, or
//! 32-bit float EXR) when the mesh has UVs, and the perturbed views of a synthetic scene with
//! their `cameras.json`. No file I/O, no printing: names and bytes go back to the caller.
//! `report.json` is [`super::report`].

use super::atlas::{bake_atlas, bake_atlas_tiles};
use super::cameras::{encode_json, ViewSpec};
use super::error::TextureError;
use super::metrics::{psnr, render_colors};
use super::pipeline::Prepared;
use super::stitch::Stitched;
use super::synthetic::SyntheticScene;
use super::views::ViewImage;
use crate::mesh::io::{encode_obj_with_materials, encode_ply, ObjMaterials};
use crate::mesh::udim::face_tile;
use crate::mesh::Attributes;
use crate::render::render_preview;
use crate::TriMesh;
use std::path::Path;

/// An output file: its name inside the output folder and its content.
pub type OutputFile = (String, Vec<u8>);

/// Image format of the texture atlas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtlasFormat {
    /// 8-bit RGB PNG (`texture_atlas.png`).
    Png,
    /// 32-bit float RGBA OpenEXR (`texture_atlas.exr`).
    Exr,
}

impl AtlasFormat {
    /// The atlas file name when the UVs use the unit square only.
    pub fn file_name(self) -> &'static str {
        match self {
            AtlasFormat::Png => "texture_atlas.png",
            AtlasFormat::Exr => "texture_atlas.exr",
        }
    }

    /// The file name of UDIM tile `tile`'s atlas, e.g. `texture_atlas.1002.png`.
    pub fn tile_file_name(self, tile: u32) -> String {
        let ext = match self {
            AtlasFormat::Png => "png",
            AtlasFormat::Exr => "exr",
        };
        format!("texture_atlas.{tile}.{ext}")
    }

    fn encode(self, atlas: &ViewImage) -> Result<Vec<u8>, TextureError> {
        match self {
            AtlasFormat::Exr => atlas
                .encode_exr()
                .map_err(|e| TextureError::Invalid(format!("cannot encode EXR: {e}"))),
            AtlasFormat::Png => png_bytes(&atlas.to_rgb8()),
        }
    }
}

/// Side of the texture atlas (of each UDIM tile), in pixels.
pub const ATLAS_SIZE: u32 = 1024;

/// Dilation passes around the charts of the atlas, in pixels.
pub const ATLAS_GUTTER: u32 = 8;

/// What the output files of a stitch are made from.
#[derive(Debug, Clone, Copy)]
pub struct OutputInputs<'a> {
    /// The mesh that was stitched.
    pub mesh: &'a TriMesh,
    /// Its per-corner UVs (3·#F) when it has UVs: then the atlas, OBJ and MTL are written.
    pub corner_uvs: Option<&'a [[f64; 2]]>,
    /// Every view of the camera file (also those left out).
    pub views: &'a [ViewSpec],
    /// Their images (same order as `views`).
    pub images: &'a [ViewImage],
    /// Indices into `views` of the views stitched (the order of `prepared`'s samples).
    pub kept: &'a [usize],
    /// The pipeline's result ([`super::prepare`] on the kept views).
    pub prepared: &'a Prepared,
    /// The stitched texture.
    pub result: &'a Stitched,
    /// Names of the views to render the result into (`render_STEM.png`); unknown ones are
    /// skipped.
    pub render_views: &'a [String],
    /// Atlas image format.
    pub atlas: AtlasFormat,
}

/// The output files of a stitch but `report.json`, and the PSNR of each render into a view.
#[derive(Debug, Clone, PartialEq)]
pub struct StitchFiles {
    /// `texture.ply`, `preview.png`, `preview_view.png`, `render_*.png`, and with UVs the atlas,
    /// `texture.obj`, `texture.mtl`, in this order.
    pub files: Vec<OutputFile>,
    /// (view name, PSNR in dB) of each render inside the silhouette and the photo's valid
    /// pixels ([`ViewImage::valid_mask`] with the pipeline's colour key).
    pub render_psnr: Vec<(String, f64)>,
    /// Warnings about the outputs (faces in no atlas, [`uv_outside_warning`]).
    pub warnings: Vec<String>,
}

/// PNG encoding of `image`. Errors: the encoder's. Cost: O(pixels).
pub fn png_bytes(image: &image::RgbImage) -> Result<Vec<u8>, TextureError> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| TextureError::Invalid(format!("cannot encode PNG: {e}")))?;
    Ok(bytes.into_inner())
}

/// Every output file of a stitch but the report (see [`StitchFiles`]): the PLY with per-vertex
/// colours in the input vertex order, an 800 × 400 shaded preview, the unshaded render from
/// the chosen camera of patch 0, renders into `render_views`, and with UVs a 1024² atlas with
/// an 8 px gutter (one per UDIM tile when the UVs leave the unit square) plus OBJ + MTL.
/// Errors: encoding failures. Cost: one render per preview or view, O(#F + 1024²) per atlas.
pub fn stitch_files(o: &OutputInputs) -> Result<StitchFiles, TextureError> {
    let mesh = o.mesh;
    let colors = &o.result.colors;
    let attrs = Attributes {
        vertex_colors: Some(colors.clone()),
        ..Attributes::default()
    };
    let mut files = vec![("texture.ply".to_string(), encode_ply(mesh, &attrs)?)];
    files.push((
        "preview.png".to_string(),
        png_bytes(&render_preview(mesh, colors, &[], 800, 400)?)?,
    ));
    // The preview from the chosen input camera of the first patch, unshaded.
    if let Some(k) = o.prepared.selection.chosen(0) {
        let view = &o.views[o.kept[k as usize]];
        let (img, _) = render_colors(mesh, &view.camera, colors, [0.8; 3]);
        files.push(("preview_view.png".to_string(), png_bytes(&img.to_rgb8())?));
    }
    let mut render_psnr = Vec::new();
    for name in o.render_views {
        let Some(k) = o.views.iter().position(|v| &v.name == name) else {
            continue;
        };
        let (img, mut mask) = render_colors(mesh, &o.views[k].camera, colors, [0.0; 3]);
        for (m, v) in mask
            .iter_mut()
            .zip(o.images[k].valid_mask(o.prepared.color_key))
        {
            *m &= v;
        }
        if let Some(p) = psnr(&img, &o.images[k], &mask) {
            render_psnr.push((name.clone(), p));
        }
        let stem = Path::new(name)
            .file_stem()
            .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned());
        files.push((format!("render_{stem}.png"), png_bytes(&img.to_rgb8())?));
    }
    let mut warnings = Vec::new();
    if let Some(uvs) = o.corner_uvs {
        files.extend(textured_files(mesh, uvs, colors, o.atlas)?);
        warnings.extend(uv_outside_warning(uvs));
    }
    Ok(StitchFiles {
        files,
        render_psnr,
        warnings,
    })
}

/// The warning when some faces have no UDIM tile ([`face_tile`]: their UV corners lie in more
/// than one tile, or outside tiles 1001–1100, or are not finite): no atlas image holds them
/// whole. `None` when every face has a tile. Cost: O(#F).
pub fn uv_outside_warning(uvs: &[[f64; 2]]) -> Option<String> {
    let n_faces = uvs.len() / 3;
    let missing = (0..n_faces)
        .filter(|&f| face_tile(uvs, f).is_none())
        .count();
    (missing > 0).then(|| {
        format!(
            "{missing} of {n_faces} faces have UV corners in more than one UDIM tile or outside \
             tiles 1001-1100: they are missing from the atlas, in part or whole (the vertex \
             colours in texture.ply are complete)"
        )
    })
}

/// The atlas, `texture.obj` with `uvs` and `texture.mtl` naming the atlas. UVs in the unit
/// square only (UDIM tile 1001): one atlas, `texture_atlas.png` (or `.exr`), and one material.
/// UVs in other tiles: one atlas per tile, `texture_atlas.<tile>.png`, and one material per
/// tile (`tile1002` …, plus `untextured` for faces of no tile); the OBJ keeps the mesh's UVs,
/// so each tile's image is read with the usual repeat wrap.
fn textured_files(
    mesh: &TriMesh,
    uvs: &[[f64; 2]],
    colors: &[[f32; 3]],
    format: AtlasFormat,
) -> Result<Vec<OutputFile>, TextureError> {
    let face_tiles: Vec<Option<u32>> = (0..mesh.n_faces()).map(|f| face_tile(uvs, f)).collect();
    if face_tiles.iter().flatten().all(|&t| t == 1001) {
        let (atlas, _) = bake_atlas(mesh, uvs, colors, ATLAS_SIZE, ATLAS_GUTTER)?;
        let name = format.file_name().to_string();
        let mtl = material("stitched", Some(&name));
        let obj = encode_obj_with_materials(
            mesh,
            &uv_attributes(uvs),
            ObjMaterials {
                library: "texture.mtl",
                names: &["stitched".to_string()],
                of_face: &vec![0; mesh.n_faces()],
            },
        )?;
        return Ok(obj_files(vec![(name, format.encode(&atlas)?)], obj, mtl));
    }
    let tiles = bake_atlas_tiles(mesh, uvs, colors, ATLAS_SIZE, ATLAS_GUTTER)?;
    let mut names: Vec<String> = tiles.iter().map(|t| format!("tile{}", t.0)).collect();
    let mut mtl = String::new();
    let mut atlases = Vec::new();
    for ((tile, atlas, _), name) in tiles.iter().zip(&names) {
        let file = format.tile_file_name(*tile);
        mtl.push_str(&material(name, Some(&file)));
        atlases.push((file, format.encode(atlas)?));
    }
    let untextured = names.len() as u32;
    if face_tiles.iter().any(Option::is_none) {
        names.push("untextured".to_string());
        mtl.push_str(&material("untextured", None));
    }
    let of_face: Vec<u32> = face_tiles
        .iter()
        .map(|t| t.and_then(|t| tiles.iter().position(|x| x.0 == t)))
        .map(|k| k.map_or(untextured, |k| k as u32))
        .collect();
    let materials = ObjMaterials {
        library: "texture.mtl",
        names: &names,
        of_face: &of_face,
    };
    let obj = encode_obj_with_materials(mesh, &uv_attributes(uvs), materials)?;
    Ok(obj_files(atlases, obj, mtl))
}

fn uv_attributes(uvs: &[[f64; 2]]) -> Attributes {
    Attributes {
        corner_uvs: Some(uvs.to_vec()),
        ..Attributes::default()
    }
}

/// One `newmtl` block of `texture.mtl`: white, unlit, with `map` as its diffuse texture.
fn material(name: &str, map: Option<&str>) -> String {
    let map = map.map_or(String::new(), |m| format!("map_Kd {m}\n"));
    format!("newmtl {name}\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n{map}")
}

/// The atlas files, then `texture.obj` and `texture.mtl`.
fn obj_files(mut atlases: Vec<OutputFile>, obj: String, mtl: String) -> Vec<OutputFile> {
    atlases.push(("texture.obj".to_string(), obj.into_bytes()));
    let mtl = format!("# written by texstitch\n{mtl}");
    atlases.push(("texture.mtl".to_string(), mtl.into_bytes()));
    atlases
}

/// The views of a synthetic scene as files for folder `dir`: `viewKK.png` per view and a
/// `cameras.json` ([`encode_json`]) naming them relative to `dir`, which
/// [`super::read_views`] reads back. Errors: PNG encoding. Cost: O(pixels).
pub fn scene_view_files(
    scene: &SyntheticScene,
    dir: &Path,
) -> Result<Vec<OutputFile>, TextureError> {
    let mut files = Vec::new();
    let mut specs = Vec::new();
    for (k, (cam, img)) in scene.cameras.iter().zip(&scene.images).enumerate() {
        let name = format!("view{k:02}.png");
        files.push((name.clone(), png_bytes(&img.to_rgb8())?));
        specs.push(ViewSpec {
            name: name.clone(),
            image_path: dir.join(&name),
            camera: *cam,
        });
    }
    files.push(("cameras.json".into(), encode_json(&specs, dir).into_bytes()));
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bug: UVs outside [0, 1]² left their faces out of the atlas without a word. Now
    /// faces of other UDIM tiles get their own atlas, and the warning counts the faces no
    /// tile holds whole.
    #[test]
    fn faces_of_no_uv_tile_are_reported() {
        let inside = [[0.0, 0.0], [1.0, 0.5], [0.5, 1.0]];
        let tile_1002 = [[1.5, 0.0], [1.2, 0.5], [1.0001, 1.0]];
        assert_eq!(uv_outside_warning(&[inside, tile_1002].concat()), None);
        let across = [[0.5, 0.0], [1.2, 0.5], [0.9, 1.0]];
        assert_eq!(
            uv_outside_warning(&[inside, across].concat()).as_deref(),
            Some(
                "1 of 2 faces have UV corners in more than one UDIM tile or outside tiles \
                 1001-1100: they are missing from the atlas, in part or whole (the vertex \
                 colours in texture.ply are complete)"
            )
        );
        let nan = [[f64::NAN, 0.0], [0.0, 0.0], [0.0, 1.0]];
        assert!(uv_outside_warning(&nan).is_some());
    }

    /// Two unit squares, one in tile 1001 and one in tile 1002, and a face across both.
    fn two_tile_square() -> (TriMesh, Vec<[f64; 2]>) {
        let mesh = TriMesh::new(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2], [0, 2, 3], [0, 1, 3]],
        )
        .expect("valid mesh");
        let uvs = [
            [[0.1, 0.1], [0.9, 0.1], [0.9, 0.9]],
            [[1.1, 0.1], [1.9, 0.9], [1.1, 0.9]],
            [[0.5, 0.1], [1.5, 0.1], [0.5, 0.9]],
        ]
        .concat();
        (mesh, uvs)
    }

    #[test]
    fn uvs_in_two_udim_tiles_get_an_atlas_and_a_material_each() {
        let (mesh, uvs) = two_tile_square();
        let colors = [[0.25, 0.5, 0.75]; 4];
        let files = textured_files(&mesh, &uvs, &colors, AtlasFormat::Png).expect("encodes");
        let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "texture_atlas.1001.png",
                "texture_atlas.1002.png",
                "texture.obj",
                "texture.mtl"
            ]
        );
        let text = |k: usize| String::from_utf8(files[k].1.clone()).expect("utf-8");
        let (obj, mtl) = (text(2), text(3));
        assert!(mtl.contains("newmtl tile1001\n"), "{mtl}");
        assert!(mtl.contains("map_Kd texture_atlas.1001.png\n"), "{mtl}");
        assert!(mtl.contains("newmtl tile1002\n"), "{mtl}");
        assert!(mtl.contains("map_Kd texture_atlas.1002.png\n"), "{mtl}");
        assert!(mtl.ends_with("newmtl untextured\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n"));
        let uses: Vec<&str> = obj.lines().filter(|l| l.starts_with("usemtl")).collect();
        assert_eq!(
            uses,
            ["usemtl tile1001", "usemtl tile1002", "usemtl untextured"]
        );
        assert!(obj.contains("mtllib texture.mtl\n"));
        // Each tile's image holds its square's colour at its centre.
        // Each tile's image holds its triangle's colour inside it and black far from it.
        for (k, inside, outside) in [(0, [0.75, 0.3], [0.25, 0.7]), (1, [0.25, 0.7], [0.75, 0.3])] {
            let img = image::load_from_memory(&files[k].1).expect("PNG").to_rgb8();
            assert_eq!(img.dimensions(), (ATLAS_SIZE, ATLAS_SIZE));
            let at = |uv: [f64; 2]| {
                let s = ATLAS_SIZE as f64;
                img.get_pixel((uv[0] * s) as u32, ((1.0 - uv[1]) * s) as u32)
                    .0
            };
            assert_eq!(at(inside), [64, 128, 191], "tile {k}");
            assert_eq!(at(outside), [0, 0, 0], "tile {k}");
        }
        // The OBJ reads back with the mesh's UVs.
        let back =
            crate::mesh::io::parse_obj(obj.as_bytes(), Path::new("texture.obj")).expect("reads");
        assert_eq!(back.mesh.n_faces(), 3);
        assert_eq!(back.attributes.corner_uvs.as_deref(), Some(&uvs[..]));
    }

    #[test]
    fn uvs_in_the_unit_square_keep_one_atlas() {
        let (mesh, mut uvs) = two_tile_square();
        uvs.iter_mut().for_each(|uv| uv[0] /= 2.0);
        let colors = [[0.25, 0.5, 0.75]; 4];
        let files = textured_files(&mesh, &uvs, &colors, AtlasFormat::Exr).expect("encodes");
        let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(names, ["texture_atlas.exr", "texture.obj", "texture.mtl"]);
        let mtl = String::from_utf8(files[2].1.clone()).expect("utf-8");
        assert_eq!(
            mtl,
            "# written by texstitch\nnewmtl stitched\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n\
             map_Kd texture_atlas.exr\n"
        );
    }
}

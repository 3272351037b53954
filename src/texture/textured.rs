//! The textured mesh a stitch writes when the mesh has UVs (paper §6.1's result as a texture
//! map): atlas images baked from the stitched vertex colours ([`super::atlas`]), `texture.obj`
//! with the mesh's UVs and `texture.mtl` naming the images.
//!
//! One image serves a mesh whose UVs lie in the unit square. Two layouts need more, and both
//! keep the mesh's UVs as they are, so the result drops in where the input's textures were:
//!
//! - **texture pages**: an OBJ whose faces use several materials (`usemtl`), as
//!   photogrammetry and texturing tools write one page per material, each in the unit square,
//!   gets one image per material, `texture_atlas.m0.png`, `texture_atlas.m1.png` …, under the
//!   materials' own names;
//! - **UDIM tiles** ([`crate::mesh::udim`]): UVs in other unit squares get one image per tile,
//!   `texture_atlas.1002.png` … (per material and tile with pages: `texture_atlas.m0.1002.png`),
//!   and one material per tile (`tile1002`, or `NAME_1002`), read with the usual repeat wrap.
//!
//! Faces no image shows (in no tile, or, with the unit square only, all their UVs outside it)
//! get the material `untextured`, which has no texture.

use super::atlas::{bake_atlas_pages, AtlasPage};
use super::error::TextureError;
use super::outputs::{png_bytes, OutputFile};
use super::views::ViewImage;
use crate::mesh::io::{encode_obj_with_materials, ObjMaterials};
use crate::mesh::udim::{face_tile, meets_unit_square, tile_faces_by_class, tile_origin};
use crate::mesh::{Attributes, FaceMaterials};
use crate::TriMesh;
use rayon::prelude::*;
use std::collections::HashSet;

/// Image format of the texture atlas.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AtlasFormat {
    /// 8-bit RGB PNG (`texture_atlas.png`).
    Png,
    /// 32-bit float RGBA OpenEXR (`texture_atlas.exr`).
    Exr,
}

impl AtlasFormat {
    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            AtlasFormat::Png => "png",
            AtlasFormat::Exr => "exr",
        }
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

/// Side of the texture atlas (of each page or tile), in pixels.
pub const ATLAS_SIZE: u32 = 1024;

/// Dilation passes around the charts of the atlas, in pixels.
pub const ATLAS_GUTTER: u32 = 8;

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

/// Most atlas images a stitch writes (texture pages × UDIM tiles): each is a
/// [`ATLAS_SIZE`]² file, and an OBJ with thousands of materials would otherwise write
/// thousands of them.
pub const MAX_ATLAS_IMAGES: usize = 1000;

/// The textured outputs of a stitch: the files, and warnings about faces they leave out.
#[derive(Debug, Clone, PartialEq)]
pub struct TexturedFiles {
    /// The atlas images, then `texture.obj` and `texture.mtl`; empty when more than
    /// [`MAX_ATLAS_IMAGES`] images would be needed.
    pub files: Vec<OutputFile>,
    /// Faces in no atlas ([`uv_outside_warning`]), or too many images.
    pub warnings: Vec<String>,
}

/// The atlas images, then `texture.obj` (with `uvs`, 3 · #F, and `usemtl` per face) and
/// `texture.mtl`, for the stitched `colors` (#V) of `mesh` (see the module doc for the
/// layouts). `materials`: the faces' materials when the input has several. More than
/// [`MAX_ATLAS_IMAGES`] images: no files, and a warning. Errors: lengths that do not match
/// the mesh, encoding failures. Cost: O(#F) plus one [`ATLAS_SIZE`]² bake and encoding per
/// image, images in parallel (each image is encoded as soon as it is baked).
pub fn textured_files(
    mesh: &TriMesh,
    uvs: &[[f64; 2]],
    materials: Option<&FaceMaterials>,
    colors: &[[f32; 3]],
    format: AtlasFormat,
) -> Result<TexturedFiles, TextureError> {
    let layout = Layout::new(mesh, uvs, materials.filter(|m| m.names.len() > 1))?;
    if layout.pages.len() > MAX_ATLAS_IMAGES {
        let warning = format!(
            "no texture.obj or atlas written: the mesh needs {} atlas images (materials × UDIM \
             tiles), more than {MAX_ATLAS_IMAGES} (texture.ply holds the colours)",
            layout.pages.len()
        );
        return Ok(TexturedFiles {
            files: Vec::new(),
            warnings: vec![warning],
        });
    }
    let encoded: Vec<Result<OutputFile, TextureError>> = layout
        .pages
        .par_iter()
        .map(|p| {
            let page = AtlasPage {
                faces: &p.faces,
                origin: p.tile.map_or([0.0, 0.0], tile_origin),
            };
            let baked = bake_atlas_pages(mesh, uvs, colors, ATLAS_SIZE, ATLAS_GUTTER, &[page])?;
            let file = format!("{}.{}", p.file_stem, format.extension());
            Ok((file, format.encode(&baked[0].0)?))
        })
        .collect();
    let mut files = Vec::with_capacity(layout.pages.len() + 2);
    let mut mtl = String::from("# written by texstitch\n");
    for (page, file) in layout.pages.iter().zip(encoded) {
        let file = file?;
        mtl.push_str(&material(&page.material, Some(&file.0)));
        files.push(file);
    }
    if let Some(name) = &layout.untextured {
        mtl.push_str(&material(name, None));
    }
    let obj_materials = ObjMaterials {
        library: "texture.mtl",
        names: &layout.material_names(),
        of_face: &layout.of_face,
    };
    let attrs = Attributes {
        corner_uvs: Some(uvs.to_vec()),
        ..Attributes::default()
    };
    let obj = encode_obj_with_materials(mesh, &attrs, obj_materials)?;
    files.push(("texture.obj".to_string(), obj.into_bytes()));
    files.push(("texture.mtl".to_string(), mtl.into_bytes()));
    Ok(TexturedFiles {
        files,
        warnings: uv_outside_warning(uvs).into_iter().collect(),
    })
}

/// One atlas image: its faces, its UDIM tile (`None`: the unit square, no tile split), its
/// file name without extension and its material's name.
struct Page {
    faces: Vec<usize>,
    tile: Option<u32>,
    file_stem: String,
    material: String,
}

/// The atlas images of a mesh and the material of each face.
struct Layout {
    pages: Vec<Page>,
    /// The material of faces in no image, when there are such faces.
    untextured: Option<String>,
    /// Each face's index into [`Layout::material_names`].
    of_face: Vec<u32>,
}

impl Layout {
    /// Pages per input material (one when `materials` is `None`), and per UDIM tile when
    /// any face lies in a tile other than 1001.
    fn new(
        mesh: &TriMesh,
        uvs: &[[f64; 2]],
        materials: Option<&FaceMaterials>,
    ) -> Result<Layout, TextureError> {
        let n_faces = mesh.n_faces();
        if uvs.len() != 3 * n_faces {
            return Err(TextureError::Invalid(format!(
                "{} UVs for {n_faces} faces (3 per face needed)",
                uvs.len()
            )));
        }
        if let Some(m) = materials {
            let attrs = Attributes {
                face_materials: Some(m.clone()),
                ..Attributes::default()
            };
            attrs.check(mesh.n_vertices(), n_faces)?;
        }
        let class: Vec<u32> = match materials {
            Some(m) => m.of_face.clone(),
            None => vec![0; n_faces],
        };
        let mut names = Names::default();
        let tiled = (0..n_faces).any(|f| face_tile(uvs, f).is_some_and(|t| t != 1001));
        let pages = if tiled {
            tiled_pages(mesh, uvs, materials, &class, &mut names)
        } else {
            unit_square_pages(uvs, materials, &class, &mut names)
        };
        let mut of_face = vec![u32::MAX; n_faces];
        for (p, page) in pages.iter().enumerate() {
            page.faces.iter().for_each(|&f| of_face[f] = p as u32);
        }
        let missing = of_face.contains(&u32::MAX);
        let untextured = missing.then(|| names.unique("untextured".to_string()));
        let untextured_index = pages.len() as u32;
        of_face
            .iter_mut()
            .filter(|p| **p == u32::MAX)
            .for_each(|p| *p = untextured_index);
        Ok(Layout {
            pages,
            untextured,
            of_face,
        })
    }

    /// The pages' materials, then `untextured` when some faces are in no page.
    fn material_names(&self) -> Vec<String> {
        let pages = self.pages.iter().map(|p| p.material.clone());
        pages.chain(self.untextured.clone()).collect()
    }
}

/// One page per material (one in all without materials) of the faces that the unit square's
/// atlas shows at least in part; the others (all their UVs outside it) are left out.
fn unit_square_pages(
    uvs: &[[f64; 2]],
    materials: Option<&FaceMaterials>,
    class: &[u32],
    names: &mut Names,
) -> Vec<Page> {
    let mut by_material = vec![Vec::new(); materials.map_or(1, |m| m.names.len())];
    for (f, &k) in class.iter().enumerate() {
        if meets_unit_square(uvs, f) {
            by_material[k as usize].push(f);
        }
    }
    let mut pages = Vec::new();
    for (k, faces) in by_material.into_iter().enumerate() {
        if faces.is_empty() {
            continue;
        }
        let (file_stem, material) = match materials {
            None => ("texture_atlas".to_string(), "stitched".to_string()),
            Some(m) => (format!("texture_atlas.m{k}"), m.names[k].clone()),
        };
        pages.push(Page {
            faces,
            tile: None,
            file_stem,
            material: names.unique(material),
        });
    }
    pages
}

/// One page per material and UDIM tile; faces of no tile are left out.
fn tiled_pages(
    mesh: &TriMesh,
    uvs: &[[f64; 2]],
    materials: Option<&FaceMaterials>,
    class: &[u32],
    names: &mut Names,
) -> Vec<Page> {
    tile_faces_by_class(mesh, uvs, class)
        .into_iter()
        .map(|(k, t)| {
            let (file_stem, material) = match materials {
                None => (
                    format!("texture_atlas.{}", t.tile),
                    format!("tile{}", t.tile),
                ),
                Some(m) => (
                    format!("texture_atlas.m{k}.{}", t.tile),
                    format!("{}_{}", m.names[k as usize], t.tile),
                ),
            };
            Page {
                faces: t.faces,
                tile: Some(t.tile),
                file_stem,
                material: names.unique(material),
            }
        })
        .collect()
}

/// Material names handed out so far, kept distinct.
#[derive(Default)]
struct Names(HashSet<String>);

impl Names {
    /// `name`, or `name_2`, `name_3` … when taken.
    fn unique(&mut self, name: String) -> String {
        let mut candidate = name.clone();
        let mut k = 2;
        while self.0.contains(&candidate) {
            candidate = format!("{name}_{k}");
            k += 1;
        }
        self.0.insert(candidate.clone());
        candidate
    }
}

/// One `newmtl` block of `texture.mtl`: white, unlit, with `map` as its diffuse texture.
fn material(name: &str, map: Option<&str>) -> String {
    let map = map.map_or(String::new(), |m| format!("map_Kd {m}\n"));
    format!("newmtl {name}\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n{map}")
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
        let files = textured_files(&mesh, &uvs, None, &colors, AtlasFormat::Png)
            .expect("encodes")
            .files;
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
        let back = crate::mesh::io::parse_obj(obj.as_bytes(), std::path::Path::new("texture.obj"))
            .expect("reads");
        assert_eq!(back.mesh.n_faces(), 3);
        assert_eq!(back.attributes.corner_uvs.as_deref(), Some(&uvs[..]));
    }

    #[test]
    fn uvs_in_the_unit_square_keep_one_atlas() {
        let (mesh, mut uvs) = two_tile_square();
        uvs.iter_mut().for_each(|uv| uv[0] /= 2.0);
        let colors = [[0.25, 0.5, 0.75]; 4];
        let files = textured_files(&mesh, &uvs, None, &colors, AtlasFormat::Exr)
            .expect("encodes")
            .files;
        let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(names, ["texture_atlas.exr", "texture.obj", "texture.mtl"]);
        let mtl = String::from_utf8(files[2].1.clone()).expect("utf-8");
        assert_eq!(
            mtl,
            "# written by texstitch\nnewmtl stitched\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n\
             map_Kd texture_atlas.exr\n"
        );
    }

    fn names(files: &[OutputFile]) -> Vec<&str> {
        files.iter().map(|f| f.0.as_str()).collect()
    }

    fn text(files: &[OutputFile], name: &str) -> String {
        let f = files.iter().find(|f| f.0 == name).expect("file written");
        String::from_utf8(f.1.clone()).expect("utf-8")
    }

    /// Texture pages: two materials whose faces both use the unit square, as photogrammetry
    /// tools write them. One image each, each holding only its own faces.
    #[test]
    fn each_material_gets_its_own_page() {
        let (mesh, mut uvs) = two_tile_square();
        uvs[3..6].iter_mut().for_each(|uv| uv[0] -= 1.0);
        uvs.copy_within(0..3, 6);
        let materials = FaceMaterials {
            names: vec!["page_a".into(), "page_b".into()],
            of_face: vec![0, 1, 0],
        };
        let colors = [[0.25, 0.5, 0.75]; 4];
        let files = textured_files(&mesh, &uvs, Some(&materials), &colors, AtlasFormat::Png)
            .expect("encodes")
            .files;
        assert_eq!(
            names(&files),
            [
                "texture_atlas.m0.png",
                "texture_atlas.m1.png",
                "texture.obj",
                "texture.mtl"
            ]
        );
        let mtl = text(&files, "texture.mtl");
        assert!(mtl.contains(
            "newmtl page_a\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd texture_atlas.m0.png\n"
        ));
        assert!(mtl.contains(
            "newmtl page_b\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd texture_atlas.m1.png\n"
        ));
        let obj = text(&files, "texture.obj");
        let uses: Vec<&str> = obj.lines().filter(|l| l.starts_with("usemtl")).collect();
        assert_eq!(uses, ["usemtl page_a", "usemtl page_b", "usemtl page_a"]);
        // Page a has the lower-right triangle, page b the upper-left one.
        for (k, inside, outside) in [(0, [0.75, 0.3], [0.25, 0.7]), (1, [0.25, 0.7], [0.75, 0.3])] {
            let img = image::load_from_memory(&files[k].1).expect("PNG").to_rgb8();
            let at = |uv: [f64; 2]| {
                let s = ATLAS_SIZE as f64;
                img.get_pixel((uv[0] * s) as u32, ((1.0 - uv[1]) * s) as u32)
                    .0
            };
            assert_eq!(at(inside), [64, 128, 191], "page {k}");
            assert_eq!(at(outside), [0, 0, 0], "page {k}");
        }
    }

    /// Pages and tiles together: one image per material and tile, and distinct material
    /// names even when an input material is called `untextured`.
    #[test]
    fn pages_split_by_tile_and_names_stay_distinct() {
        let (mesh, uvs) = two_tile_square();
        let materials = FaceMaterials {
            names: vec!["untextured".into(), "skin".into()],
            of_face: vec![1, 1, 0],
        };
        let colors = [[0.25, 0.5, 0.75]; 4];
        let files = textured_files(&mesh, &uvs, Some(&materials), &colors, AtlasFormat::Exr)
            .expect("encodes")
            .files;
        assert_eq!(
            names(&files),
            [
                "texture_atlas.m1.1001.exr",
                "texture_atlas.m1.1002.exr",
                "texture.obj",
                "texture.mtl"
            ]
        );
        let mtl = text(&files, "texture.mtl");
        let defined: Vec<&str> = mtl.lines().filter(|l| l.starts_with("newmtl")).collect();
        assert_eq!(
            defined,
            ["newmtl skin_1001", "newmtl skin_1002", "newmtl untextured"]
        );
        // Face 2 (material "untextured", across two tiles) is in no image.
        let obj = text(&files, "texture.obj");
        let uses: Vec<&str> = obj.lines().filter(|l| l.starts_with("usemtl")).collect();
        assert_eq!(
            uses,
            ["usemtl skin_1001", "usemtl skin_1002", "usemtl untextured"]
        );
        let taken = FaceMaterials {
            names: vec!["tile1001".into(), "b".into()],
            of_face: vec![0, 0, 1],
        };
        let files = textured_files(&mesh, &uvs, Some(&taken), &colors, AtlasFormat::Png)
            .expect("encodes")
            .files;
        let mtl = text(&files, "texture.mtl");
        let defined: Vec<&str> = mtl.lines().filter(|l| l.starts_with("newmtl")).collect();
        assert_eq!(
            defined,
            [
                "newmtl tile1001_1001",
                "newmtl tile1001_1002",
                "newmtl untextured"
            ]
        );
        let bad = FaceMaterials {
            names: vec!["a".into(), "b".into()],
            of_face: vec![0, 2, 1],
        };
        let err = textured_files(&mesh, &uvs, Some(&bad), &colors, AtlasFormat::Png);
        assert!(err
            .expect_err("refused")
            .to_string()
            .contains("face 1 has material 2 of 2"));
    }

    #[test]
    fn too_many_pages_write_no_atlas_and_say_why() {
        let mesh = crate::shapes::icosphere(3, 1.0);
        let n = mesh.n_faces();
        assert!(n > MAX_ATLAS_IMAGES);
        let uvs = [[0.25, 0.25], [0.75, 0.25], [0.25, 0.75]].repeat(n);
        let materials = FaceMaterials {
            names: (0..n).map(|k| format!("m{k}")).collect(),
            of_face: (0..n as u32).collect(),
        };
        let colors = vec![[0.5; 3]; mesh.n_vertices()];
        let t = textured_files(&mesh, &uvs, Some(&materials), &colors, AtlasFormat::Png)
            .expect("not an error");
        assert!(t.files.is_empty());
        assert_eq!(
            t.warnings,
            [format!(
                "no texture.obj or atlas written: the mesh needs {n} atlas images (materials × \
                 UDIM tiles), more than 1000 (texture.ply holds the colours)"
            )]
        );
    }

    /// Faces whose UVs all lie outside the unit square (here at u < 0, in no UDIM tile) used
    /// to point at a black atlas; they now get `untextured`, and an atlas no face uses is not
    /// written.
    #[test]
    fn faces_outside_every_tile_are_untextured() {
        let (mesh, mut uvs) = two_tile_square();
        uvs[3..9].iter_mut().for_each(|uv| uv[0] -= 3.0);
        let colors = [[0.25, 0.5, 0.75]; 4];
        let files = textured_files(&mesh, &uvs, None, &colors, AtlasFormat::Png)
            .expect("encodes")
            .files;
        assert_eq!(
            names(&files),
            ["texture_atlas.png", "texture.obj", "texture.mtl"]
        );
        let obj = text(&files, "texture.obj");
        let uses: Vec<&str> = obj.lines().filter(|l| l.starts_with("usemtl")).collect();
        assert_eq!(uses, ["usemtl stitched", "usemtl untextured"]);
        uvs[0..3].iter_mut().for_each(|uv| uv[1] = -uv[1] - 1e300);
        let t = textured_files(&mesh, &uvs, None, &colors, AtlasFormat::Png).expect("encodes");
        assert_eq!(names(&t.files), ["texture.obj", "texture.mtl"]);
        let mtl = text(&t.files, "texture.mtl");
        assert_eq!(
            mtl,
            "# written by texstitch\nnewmtl untextured\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\n"
        );
        assert_eq!(t.warnings.len(), 1);
        assert!(
            t.warnings[0].starts_with("3 of 3 faces"),
            "{:?}",
            t.warnings
        );
    }
}
